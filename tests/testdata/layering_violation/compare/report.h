// Fixture for the layering check: a stage that reaches up into the fit.
#include "compare/compare.h"
#include "fit/fit.h"
