#pragma once
// The `stage` object of output files: a StageSummary as JSON, so a report
// made later (another process) is built from the stages' own summaries.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "core/stage_summary.h"

namespace octoarm::io {

nlohmann::json StageToJson(const StageSummary& stage);

// The `stage` object of an output file; nullopt when the file has none.
// Throws InputError naming the file and JSON path when it is malformed.
std::optional<StageSummary> LoadStage(const std::string& path);

}  // namespace octoarm::io
