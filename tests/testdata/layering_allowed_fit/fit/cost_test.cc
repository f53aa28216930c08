// Fixture for the layering check: the fit's test may read files (no violation).
#include "core/io/trajectory_io.h"
#include "fit/cost.h"
#include "tests/testing/temp_dir.h"
