#include "app/stage_cache.h"

#include <fstream>

#include "core/version.h"

namespace octoarm::app {

bool IsCurrent(const std::filesystem::path& output, const StageKey& key, Reuse reuse) {
  if (reuse == Reuse::kNever) return false;
  std::ifstream in(output, std::ios::binary);
  if (!in) return false;
  // Frames are the bulk of an output: drop every top-level member but the three read.
  const nlohmann::json::parser_callback_t keep = [](int depth, nlohmann::json::parse_event_t event,
                                                    nlohmann::json& parsed) {
    if (depth == 1 && event == nlohmann::json::parse_event_t::key) {
      const std::string& name = parsed.get_ref<const std::string&>();
      return name == "octoarm_version" || name == "inputs" || name == "stage_options";
    }
    return true;
  };
  const nlohmann::json document = nlohmann::json::parse(in, keep, /*allow_exceptions=*/false);
  if (document.is_discarded() || !document.is_object()) return false;
  if (document.value("octoarm_version", std::string()) != Version()) return false;
  const nlohmann::json inputs = document.value("inputs", nlohmann::json::array());
  if (!inputs.is_array() || inputs.size() != key.inputs.size()) return false;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    if (!inputs[i].is_object() || inputs[i].value("sha256", std::string()) != key.inputs[i].sha256) return false;
  }
  if (reuse == Reuse::kIfCurrent && document.value("stage_options", nlohmann::json()) != key.options) return false;
  return true;
}

StageBody WithStageOptions(StageBody body, const StageKey& key) {
  body.fields["stage_options"] = key.options;
  return body;
}

}  // namespace octoarm::app
