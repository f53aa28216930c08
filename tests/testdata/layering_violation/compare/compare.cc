// Fixture for the layering check: a stage that writes files itself.
#include "core/analysis/bend.h"
#include "core/io/output_writer.h"
