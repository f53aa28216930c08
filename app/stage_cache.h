#pragma once
// When an output already in --out can stand for a rerun of its stage: it
// records the same octoarm_version, the same SHA-256 of every input and
// (when asked) the same `stage_options` as the run would use. `run` skips a
// current stage and leaves its files untouched; every command that reads an
// upstream output (reconstruct reads tracking.json, compare reads
// reconstruction.json and simulation.json) remakes it when it is stale.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

#include "app/stage_body.h"
#include "core/io/output_writer.h"

namespace octoarm::app {

struct StageKey {
  std::vector<io::InputRecord> inputs;
  nlohmann::json options = nlohmann::json::object();
};

// How a stage treats its output when one is already there.
enum class Reuse {
  kNever,            // redo (the stage's own command, `run --force`).
  kIfCurrent,        // keep it when it records the same version, inputs and options (`run`).
  kIfInputsCurrent,  // keep it when its version and inputs are the same, whatever options made it
                     // (an upstream output another command reads).
};

// Whether `output` exists and, read without its bulk (only its top-level
// `octoarm_version`, `inputs` and `stage_options`), matches `key` under `reuse`;
// false for kNever and for a file that does not parse.
bool IsCurrent(const std::filesystem::path& output, const StageKey& key, Reuse reuse);

// `body` with key.options as `stage_options`.
StageBody WithStageOptions(StageBody body, const StageKey& key);

}  // namespace octoarm::app
