#include "core/io/stage_io.h"

#include "core/io/json_reader.h"

namespace octoarm::io {

nlohmann::json StageToJson(const StageSummary& stage) {
  nlohmann::json figures = nlohmann::json::array();
  for (const auto& [name, value] : stage.figures) figures.push_back({{"name", name}, {"value", value}});
  return {{"stage", stage.stage},
          {"usable", stage.usable},
          {"brief", stage.brief},
          {"wall_seconds", stage.wall_seconds},
          {"figures", std::move(figures)}};
}

std::optional<StageSummary> LoadStage(const std::string& path) {
  const nlohmann::json document = ReadJsonFile(path, path);
  if (!document.is_object() || !document.contains("stage")) return std::nullopt;
  const JsonSource source{path, {}};
  JsonObject object(JsonValue(document.at("stage"), source, "stage"));
  StageSummary stage;
  stage.stage = object.Required("stage").String();
  stage.usable = object.Required("usable").Boolean();
  stage.brief = object.Required("brief").String();
  stage.wall_seconds = object.Required("wall_seconds").Number();
  for (const JsonValue& figure : object.Required("figures").Array()) {
    JsonObject f(figure);
    stage.figures.emplace_back(f.Required("name").String(), f.Required("value").Number());
    f.Finish();
  }
  object.Finish();
  return stage;
}

}  // namespace octoarm::io
