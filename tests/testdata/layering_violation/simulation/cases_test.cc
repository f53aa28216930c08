// Fixture for the layering check: a stage's test reaching into another stage.
#include "core/io/scenario_io.h"
#include "tracking/tracking.h"
