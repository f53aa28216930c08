// Fixture for the layering check: a stage's test may read files (no violation).
#include "compare/compare.h"
#include "core/io/output_writer.h"
#include "tests/testing/temp_dir.h"
