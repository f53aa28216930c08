#include "core/io/scenario_io.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/error.h"
#include "core/io/json_reader.h"
#include "core/limits.h"

namespace octoarm::io {
namespace {

constexpr int kMaxElements = 10000;
// A plausible arm: the longest octopus arms are some metres; 1e3 m is a slip.
constexpr double kMaxRodLengthM = 1e3;

RodParameters ParseRod(JsonObject rod) {
  RodParameters p;
  auto positive = [&](const char* key, double fallback) {
    const std::optional<JsonValue> value = rod.Optional(key);
    if (!value) return fallback;
    const double number = value->Number();
    CheckPositive(*value, number);
    return number;
  };
  p.length_m = positive("length", p.length_m);
  if (p.length_m > kMaxRodLengthM) {
    rod.Optional("length")->Fail("must be <= " + FormatNumber(kMaxRodLengthM) + " m, got " + FormatNumber(p.length_m));
  }
  p.base_radius_m = positive("base_radius", p.base_radius_m);
  p.tip_radius_m = positive("tip_radius", p.tip_radius_m);
  p.density_kg_per_m3 = positive("density", p.density_kg_per_m3);
  p.youngs_modulus_pa = positive("youngs_modulus", p.youngs_modulus_pa);
  if (const auto value = rod.Optional("damping")) {
    p.damping = value->Number();
    CheckNonNegative(*value, p.damping);
  }
  if (const auto value = rod.Optional("damping_model")) {
    const std::string name = value->String();
    if (name == "paper") {
      p.damping_model = DampingModel::kPaper;
    } else if (name == "inertia_scaled") {
      p.damping_model = DampingModel::kInertiaScaled;
    } else {
      value->Fail("unknown damping model \"" + name + "\" (expected \"paper\" or \"inertia_scaled\")");
    }
  }
  if (const auto value = rod.Optional("elements")) {
    p.elements = value->Integer();
    if (p.elements < 2 || p.elements > kMaxElements) {
      value->Fail("must be between 2 and " + std::to_string(kMaxElements) + ", got " + std::to_string(p.elements));
    }
  }
  rod.Finish();
  for (const char* key : {"base_radius", "tip_radius"}) {
    const double radius = std::string(key) == "base_radius" ? p.base_radius_m : p.tip_radius_m;
    if (radius >= p.length_m / 2) {
      JsonValue where = rod.Has(key) ? *rod.Optional(key) : rod.value();
      where.Fail(std::string(key) + " " + FormatNumber(radius) + " m is not small against the length " +
                 FormatNumber(p.length_m) + " m: a rod model needs a slender arm");
    }
  }
  return p;
}

FluidParameters ParseFluid(JsonObject fluid) {
  FluidParameters p;
  auto non_negative = [&](const char* key, double fallback) {
    const std::optional<JsonValue> value = fluid.Optional(key);
    if (!value) return fallback;
    const double number = value->Number();
    CheckNonNegative(*value, number);
    return number;
  };
  p.density_kg_per_m3 = non_negative("density", p.density_kg_per_m3);
  p.c_tan = non_negative("c_tan", p.c_tan);
  p.c_per = non_negative("c_per", p.c_per);
  fluid.Finish();
  return p;
}

ControlParameters ParseControl(JsonObject control) {
  ControlParameters p;
  if (const auto value = control.Optional("mu_tilde")) {
    p.mu_tilde_per_m = value->Number();
    CheckNonNegative(*value, p.mu_tilde_per_m);
  }
  if (const auto value = control.Optional("indicator_width")) {
    p.indicator_width_m = value->Number();
    CheckPositive(*value, p.indicator_width_m);
  }
  control.Finish();
  return p;
}

TargetParameters ParseTarget(JsonObject target) {
  TargetParameters p;
  const auto position = target.Optional("position");
  const auto velocity = target.Optional("velocity");
  const auto at_infinity = target.Optional("at_infinity");
  if (position && at_infinity) target.value().Fail("give either position or at_infinity, not both");
  if (!position && !at_infinity) target.value().Fail("needs position or at_infinity");
  if (at_infinity) {
    if (velocity) velocity->Fail("a target at infinity has no velocity");
    JsonObject infinity(*at_infinity);
    p.at_infinity_slope = infinity.Required("slope").Number();
    infinity.Finish();
  } else {
    p.position_m = position->Vector2();
    if (velocity) p.velocity_m_per_s = velocity->Vector2();
  }
  target.Finish();
  return p;
}

InitialState ParseInitial(JsonObject initial, double length_m) {
  InitialState p;
  if (const auto curvature = initial.Optional("curvature")) {
    for (const JsonValue& pair : curvature->Array()) {
      if (!pair.raw().is_array() || pair.raw().size() != 2) pair.Fail("expected a pair [s, kappa]");
      const std::vector<JsonValue> items = pair.Array();
      const double s = items[0].Number();
      const double kappa = items[1].Number();
      if (s < 0 || s > length_m) {
        items[0].Fail("arc length must lie in [0, " + FormatNumber(length_m) + "], got " + FormatNumber(s));
      }
      if (!p.curvature.empty() && s <= p.curvature.back().x()) {
        items[0].Fail("arc lengths must increase, got " + FormatNumber(s) + " after " +
                      FormatNumber(p.curvature.back().x()));
      }
      p.curvature.emplace_back(s, kappa);
    }
  }
  p.base_angle_rad = initial.Number("base_angle", 0.0);
  initial.Finish();
  return p;
}

// One table of base_motion: entries [t, values...] of `Rows` numbers, t >= 0
// and strictly increasing. `layout` names an entry in messages ("[t, angle]").
template <int Rows>
std::vector<Eigen::Matrix<double, Rows, 1>> ParseMotionTable(const JsonValue& table, const std::string& layout) {
  std::vector<Eigen::Matrix<double, Rows, 1>> rows;
  const std::vector<JsonValue> entries = table.Array();
  if (entries.empty()) table.Fail("expected at least one entry " + layout + ", got an empty array");
  for (std::size_t k = 0; k < entries.size(); ++k) {
    const JsonValue& entry = entries[k];
    const std::vector<JsonValue> items = entry.Array();
    if (items.size() != Rows) entry.Fail("expected " + layout + ", got an array of " + std::to_string(items.size()));
    Eigen::Matrix<double, Rows, 1> row;
    for (int i = 0; i < Rows; ++i) row[i] = items[i].Number();
    if (row[0] < 0) entry.Fail("time must be >= 0, got " + FormatNumber(row[0]));
    if (!rows.empty() && !(row[0] > rows.back()[0])) {
      entry.Fail("time must be > " + FormatNumber(rows.back()[0]) + ", the time of entry " + std::to_string(k - 1) +
                 ", got " + FormatNumber(row[0]));
    }
    rows.push_back(row);
  }
  return rows;
}

// base_motion; the start is checked against `initial` (the lab origin is the
// base at t = 0, SPEC.md "Lab frame").
BaseMotion ParseBaseMotion(JsonObject motion, const InitialState& initial) {
  BaseMotion p;
  const std::optional<JsonValue> angle = motion.Optional("angle");
  const std::optional<JsonValue> position = motion.Optional("position");
  motion.Finish();
  if (angle) {
    p.angle = ParseMotionTable<2>(*angle, "[t, angle]");
    const double start = p.AngleAt(0.0);
    if (start != initial.base_angle_rad) {
      angle->Fail("must start at initial.base_angle (" + FormatNumber(initial.base_angle_rad) + "), got " +
                  FormatNumber(start) + " at t = 0");
    }
  }
  if (position) {
    p.position = ParseMotionTable<3>(*position, "[t, x, y]");
    const Eigen::Vector2d start = p.PositionAt(0.0);
    if (start.x() != 0.0 || start.y() != 0.0) {
      position->Fail("must start at [0, 0], the lab origin being the base at t = 0, got [" + FormatNumber(start.x()) +
                     ", " + FormatNumber(start.y()) + "] at t = 0");
    }
  }
  return p;
}

Obstacle ParseObstacle(JsonObject obstacle) {
  Obstacle p;
  p.center_m = obstacle.Required("center").Vector2();
  const JsonValue radius = obstacle.Required("radius");
  p.radius_m = radius.Number();
  CheckPositive(radius, p.radius_m);
  obstacle.Finish();
  return p;
}

TimeParameters ParseTime(JsonObject time) {
  TimeParameters p;
  auto positive = [&](const char* key, double fallback) {
    const std::optional<JsonValue> value = time.Optional(key);
    if (!value) return fallback;
    const double number = value->Number();
    CheckPositive(*value, number);
    return number;
  };
  p.duration_s = positive("duration", p.duration_s);
  p.output_interval_s = positive("output_interval", p.output_interval_s);
  if (const auto dt = time.Optional("dt"); dt && !dt->IsNull()) {
    p.dt_s = dt->Number();
    CheckPositive(*dt, *p.dt_s);
  }
  p.tolerance = positive("tolerance", p.tolerance);
  time.Finish();
  if (p.output_interval_s > p.duration_s) {
    JsonValue where = *time.Optional("output_interval");
    where.Fail("must not exceed time.duration " + FormatNumber(p.duration_s) + ", got " +
               FormatNumber(p.output_interval_s));
  }
  return p;
}

// The trajectory a run keeps and writes grows with frames x nodes; a
// request beyond what the machine can hold is refused before anything is
// allocated, naming the field to change.
void CheckOutputSize(const Scenario& scenario, JsonObject& root) {
  const double frames = std::floor(scenario.time.duration_s / scenario.time.output_interval_s) + 1;
  const double bytes = frames * (scenario.rod.elements + 1) * kOutputBytesPerNodeAndFrame;
  // Beyond a double's range (1e308 s at 0.01 s) the count is "more than 1e308".
  const std::string count = std::isfinite(frames) ? FormatNumber(frames) : "more than 1e308";
  const std::optional<std::string> excess =
      MemoryExcess(bytes, count + " output frames of " + std::to_string(scenario.rod.elements + 1) + " nodes",
                   "raise time.output_interval or shorten time.duration");
  if (!excess) return;
  // Named where the user set it: a --set of either field, else the one
  // written farthest from its default (by ratio), else the document.
  const std::optional<JsonValue> time = root.Optional("time");
  std::optional<JsonValue> where;
  double farthest = -1;
  const TimeParameters defaults;
  for (const bool only_overridden : {true, false}) {
    for (const char* key : {"output_interval", "duration"}) {
      const std::string path = ChildPath("time", key);
      if ((only_overridden && where) || !time || !time->raw().contains(key)) continue;
      if (only_overridden && !time->source().overridden_paths.count(path)) continue;
      const double value = std::string(key) == "duration" ? scenario.time.duration_s : scenario.time.output_interval_s;
      const double fallback = std::string(key) == "duration" ? defaults.duration_s : defaults.output_interval_s;
      const double distance = std::abs(std::log(value / fallback));
      if (only_overridden || distance > farthest) {
        farthest = distance;
        where = JsonValue(time->raw().at(key), time->source(), path);
      }
    }
    if (where) break;
  }
  (where ? *where : root.value()).Fail(*excess);
}

}  // namespace

const char* DampingModelName(DampingModel model) {
  switch (model) {
    case DampingModel::kPaper:
      return "paper";
    case DampingModel::kInertiaScaled:
      return "inertia_scaled";
  }
  return "unknown";
}

Scenario ParseScenario(const nlohmann::json& document, const JsonSource& source) {
  JsonObject root(JsonValue(document, source, ""));
  Scenario scenario;
  const JsonValue schema = root.Required("schema");
  if (schema.String() != kScenarioSchema) {
    schema.Fail("expected \"" + std::string(kScenarioSchema) + "\", got \"" + schema.String() + "\"");
  }
  scenario.name = root.String("name", std::filesystem::path(source.file).stem().string());
  scenario.comment = root.String("comment", "");
  if (const auto rod = root.Optional("rod")) scenario.rod = ParseRod(JsonObject(*rod));
  if (const auto fluid = root.Optional("fluid")) {
    scenario.fluid = fluid->IsNull() ? std::nullopt : std::optional(ParseFluid(JsonObject(*fluid)));
  }
  if (const auto control = root.Optional("control")) {
    scenario.control = control->IsNull() ? std::nullopt : std::optional(ParseControl(JsonObject(*control)));
  }
  const auto target = root.Optional("target");
  if (target && !target->IsNull()) scenario.target = ParseTarget(JsonObject(*target));
  if (scenario.control && !scenario.target) {
    JsonValue(nlohmann::json(), source, "target").Fail("required field is missing (the control law needs a target)");
  }
  if (const auto initial = root.Optional("initial")) {
    scenario.initial = ParseInitial(JsonObject(*initial), scenario.rod.length_m);
  }
  if (const auto motion = root.Optional("base_motion"); motion && !motion->IsNull()) {
    scenario.base_motion = ParseBaseMotion(JsonObject(*motion), scenario.initial);
  }
  std::vector<JsonValue> obstacle_values;
  if (const auto obstacles = root.Optional("obstacles")) {
    obstacle_values = obstacles->Array();
    for (const JsonValue& obstacle : obstacle_values) scenario.obstacles.push_back(ParseObstacle(JsonObject(obstacle)));
  }
  if (const auto time = root.Optional("time")) scenario.time = ParseTime(JsonObject(*time));
  root.Optional("render");  // synth's section, read by synth/render_io.h.
  root.Finish();

  // Cross-field checks.
  CheckOutputSize(scenario, root);
  for (std::size_t i = 0; i < scenario.obstacles.size(); ++i) {
    const Obstacle& obstacle = scenario.obstacles[i];
    if (obstacle.center_m.norm() <= obstacle.radius_m + scenario.rod.base_radius_m) {
      obstacle_values[i].Fail("the obstacle covers the arm's base at the origin");
    }
    if (scenario.target && !scenario.target->AtInfinity() &&
        (scenario.target->position_m - obstacle.center_m).norm() <= obstacle.radius_m) {
      JsonValue(document.at("target").at("position"), source, "target.position")
          .Fail("the target lies inside obstacles[" + std::to_string(i) + "]");
    }
  }
  return scenario;
}

ScenarioDocument ReadScenarioDocument(const std::string& path, const std::vector<Override>& overrides) {
  ScenarioDocument read{ReadJsonFile(path, path), JsonSource{path, {}}};
  ApplyOverrides(overrides, read.document, read.source);
  return read;
}

Scenario LoadScenario(const std::string& path, const std::vector<Override>& overrides) {
  const ScenarioDocument read = ReadScenarioDocument(path, overrides);
  return ParseScenario(read.document, read.source);
}

nlohmann::json ScenarioToJson(const Scenario& scenario) {
  using nlohmann::json;
  auto vec = [](const Eigen::Vector2d& v) { return json::array({v.x(), v.y()}); };
  json out;
  out["schema"] = kScenarioSchema;
  out["name"] = scenario.name;
  if (!scenario.comment.empty()) out["comment"] = scenario.comment;
  const RodParameters& rod = scenario.rod;
  out["rod"] = {{"length", rod.length_m},
                {"base_radius", rod.base_radius_m},
                {"tip_radius", rod.tip_radius_m},
                {"density", rod.density_kg_per_m3},
                {"youngs_modulus", rod.youngs_modulus_pa},
                {"damping", rod.damping},
                {"damping_model", DampingModelName(rod.damping_model)},
                {"elements", rod.elements}};
  out["fluid"] = scenario.fluid ? json{{"density", scenario.fluid->density_kg_per_m3},
                                       {"c_tan", scenario.fluid->c_tan},
                                       {"c_per", scenario.fluid->c_per}}
                                : json(nullptr);
  out["control"] = scenario.control ? json{{"mu_tilde", scenario.control->mu_tilde_per_m},
                                           {"indicator_width", scenario.control->indicator_width_m}}
                                    : json(nullptr);
  if (scenario.target) {
    if (scenario.target->AtInfinity()) {
      out["target"] = {{"at_infinity", {{"slope", *scenario.target->at_infinity_slope}}}};
    } else {
      out["target"] = {{"position", vec(scenario.target->position_m)},
                       {"velocity", vec(scenario.target->velocity_m_per_s)}};
    }
  } else {
    out["target"] = nullptr;
  }
  json curvature = json::array();
  for (const Eigen::Vector2d& pair : scenario.initial.curvature) curvature.push_back(vec(pair));
  out["initial"] = {{"curvature", curvature}, {"base_angle", scenario.initial.base_angle_rad}};
  if (scenario.base_motion) {
    json motion = json::object();
    if (!scenario.base_motion->angle.empty()) {
      json& angle = motion["angle"] = json::array();
      for (const Eigen::Vector2d& row : scenario.base_motion->angle) angle.push_back(json::array({row[0], row[1]}));
    }
    if (!scenario.base_motion->position.empty()) {
      json& position = motion["position"] = json::array();
      for (const Eigen::Vector3d& row : scenario.base_motion->position)
        position.push_back(json::array({row[0], row[1], row[2]}));
    }
    out["base_motion"] = motion;
  }
  json obstacles = json::array();
  for (const Obstacle& obstacle : scenario.obstacles) {
    obstacles.push_back({{"center", vec(obstacle.center_m)}, {"radius", obstacle.radius_m}});
  }
  out["obstacles"] = obstacles;
  out["time"] = {{"duration", scenario.time.duration_s},
                 {"output_interval", scenario.time.output_interval_s},
                 {"dt", scenario.time.dt_s ? json(*scenario.time.dt_s) : json(nullptr)},
                 {"tolerance", scenario.time.tolerance}};
  return out;
}

}  // namespace octoarm::io
