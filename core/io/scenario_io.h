#pragma once
// Scenario files (`"schema": "octoarm.scenario/1"`, SPEC.md): defaults for
// omitted fields, strict validation, `--set` overrides, and the resolved
// scenario written back as JSON for provenance.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/io/overrides.h"
#include "core/scenario.h"

namespace octoarm::io {

inline constexpr char kScenarioSchema[] = "octoarm.scenario/1";

// A scenario file read and overridden, not yet validated: the scenario and
// synth's `render` section (synth/render_io.h) are both parsed from it.
struct ScenarioDocument {
  nlohmann::json document;
  JsonSource source;
};
ScenarioDocument ReadScenarioDocument(const std::string& path, const std::vector<Override>& overrides = {});

// Reads, overrides and validates a scenario file. Throws InputError whose
// message names the file (or the `--set` option) and the JSON path.
Scenario LoadScenario(const std::string& path, const std::vector<Override>& overrides = {});

// Validates an in-memory document; `source.file` names it in errors.
Scenario ParseScenario(const nlohmann::json& document, const JsonSource& source);

// Every field, defaults included, in the file layout (no `render` section).
nlohmann::json ScenarioToJson(const Scenario& scenario);

const char* DampingModelName(DampingModel model);

// A scenario whose frames x nodes would need more than MemoryLimitBytes()
// (core/limits.h) is refused when read (about kOutputBytesPerNodeAndFrame
// each: seven arrays in memory, their JSON values and text).
inline constexpr double kOutputBytesPerNodeAndFrame = 320;

}  // namespace octoarm::io
