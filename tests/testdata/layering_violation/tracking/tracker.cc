// Fixture for the layering check: a stage that reaches into another stage.
#include "core/units.h"
#include "simulation/simulation.h"
