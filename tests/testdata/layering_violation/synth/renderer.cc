// Fixture for the layering check: the renderer (ground truth) reaching into the stage it tests.
#include "core/io/json_reader.h"
#include "tracking/tracking.h"
