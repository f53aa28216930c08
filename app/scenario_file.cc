#include "app/scenario_file.h"

#include "core/io/scenario_io.h"
#include "synth/render_io.h"

namespace octoarm::app {

ScenarioFile LoadScenarioFile(const std::string& path, const std::vector<io::Override>& overrides) {
  const io::ScenarioDocument document = io::ReadScenarioDocument(path, overrides);
  ScenarioFile file;
  file.scenario = io::ParseScenario(document.document, document.source);
  file.render = synth::ParseRenderSection(document, file.scenario.rod.length_m);
  return file;
}

nlohmann::json ScenarioFileToJson(const ScenarioFile& file) {
  nlohmann::json out = io::ScenarioToJson(file.scenario);
  if (file.render) out["render"] = synth::RenderToJson(*file.render);
  return out;
}

}  // namespace octoarm::app
