// Fixture for the layering check: the fit uses compare and the log (no violation).
#include "compare/compare.h"
#include "core/analysis/bend.h"
#include "core/log/logging.h"
#include "fit/cost.h"
