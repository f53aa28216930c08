// Fixture for the layering check: the fit calling the simulation instead of the app's callback.
#include "compare/compare.h"
#include "simulation/simulation.h"
