#pragma once
// A scenario file as every command reads it: the physics (core/scenario.h)
// and synth's `render` section, both validated, so a typo in either fails
// whichever command reads the file.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/io/overrides.h"
#include "core/scenario.h"
#include "synth/render.h"

namespace octoarm::app {

struct ScenarioFile {
  Scenario scenario;
  std::optional<synth::RenderParameters> render;  // unset: the file has none.
};

ScenarioFile LoadScenarioFile(const std::string& path, const std::vector<io::Override>& overrides = {});

// The resolved file, defaults filled in: the scenario, then `render` when set.
nlohmann::json ScenarioFileToJson(const ScenarioFile& file);

}  // namespace octoarm::app
