// Fixture for the layering check: vocabulary that depends on a file format.
#include "core/units.h"
#include "core/io/json_reader.h"
