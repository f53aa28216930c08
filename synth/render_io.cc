#include "synth/render_io.h"

#include <algorithm>
#include <span>
#include <string>

namespace octoarm::synth {

using io::CheckNonNegative;
using io::CheckPositive;
using io::JsonValue;

namespace {

int PositiveInteger(JsonObject& object, const char* key, int fallback) {
  const auto value = object.Optional(key);
  if (!value) return fallback;
  const int number = value->Integer();
  if (number <= 0) value->Fail("must be > 0, got " + std::to_string(number));
  return number;
}

double NonNegative(JsonObject& object, const char* key, double fallback) {
  const auto value = object.Optional(key);
  if (!value) return fallback;
  const double number = value->Number();
  CheckNonNegative(*value, number);
  return number;
}

bool Flag(JsonObject& object, const char* key, bool fallback) {
  const auto value = object.Optional(key);
  return value ? value->Boolean() : fallback;
}

// The value at `key`, one of `allowed` (JsonValue::OneOf), else `fallback`.
std::string OneOf(JsonObject& object, const char* key, const std::string& fallback,
                  std::span<const char* const> allowed) {
  const auto value = object.Optional(key);
  return value ? value->OneOf(std::vector<std::string>(allowed.begin(), allowed.end())) : fallback;
}

constexpr const char* kFormats[] = {"mp4", "png"};
constexpr const char* kLayouts[] = {"simple", "deeplabcut"};

// The mantle's semi-axes: the first > 0, the second wider than the arm's
// base. Checked when given, and for "body" (which uses them) when defaulted:
// `radii` is the field when given, the default is named by its path.
void CheckBodyRadii(const RenderParameters& p, const std::optional<JsonValue>& radii, const JsonObject& render,
                    double base_radius_m) {
  if (p.base_end != "body" && !radii) return;
  const Eigen::Vector2d& r = p.body_radii_m;
  if (r.x() > 0 && r.y() > base_radius_m) return;
  const std::string message = "must be [a > 0, b > rod.base_radius = " + FormatNumber(base_radius_m) +
                              "] (the mantle wider than the arm), got [" + FormatNumber(r.x()) + ", " +
                              FormatNumber(r.y()) + "]";
  if (radii) radii->Fail(message);
  const nlohmann::json absent;
  JsonValue(absent, render.value().source(), io::ChildPath(render.value().path(), "body_radii_m"))
      .Fail(message + " (the default)");
}

// The rod's base radius as the scenario document gives it (io::ParseScenario
// validates it), else the default rod's.
double DocumentBaseRadius(const nlohmann::json& document) {
  const auto rod = document.find("rod");
  if (rod == document.end() || !rod->is_object()) return RodParameters{}.base_radius_m;
  const auto radius = rod->find("base_radius");
  return radius != rod->end() && radius->is_number() ? radius->get<double>() : RodParameters{}.base_radius_m;
}

MarkingParameters ParseMarks(JsonObject marks, double arm_length_m) {
  MarkingParameters p;
  if (const auto arclengths = marks.Optional("arclengths")) {
    for (const JsonValue& value : arclengths->Array()) {
      const double s = value.Number();
      if (s < 0 || s > arm_length_m) {
        value.Fail("must lie in [0, rod.length = " + FormatNumber(arm_length_m) + "], got " + FormatNumber(s));
      }
      if (!p.arclengths_m.empty() && s <= p.arclengths_m.back()) {
        value.Fail("arc lengths must increase from base to tip, got " + FormatNumber(s) + " after " +
                   FormatNumber(p.arclengths_m.back()));
      }
      p.arclengths_m.push_back(s);
    }
  }
  p.first_marker_m = NonNegative(marks, "first", p.first_marker_m);
  if (const auto spacing = marks.Optional("spacing")) {
    p.marker_spacing_m = spacing->Number();
    CheckPositive(*spacing, p.marker_spacing_m);
  }
  p.noise_px = NonNegative(marks, "noise_px", p.noise_px);
  if (const auto drop = marks.Optional("drop_probability")) {
    p.drop_probability = drop->Number();
    if (p.drop_probability < 0 || p.drop_probability >= 1) {
      drop->Fail("must lie in [0, 1), got " + FormatNumber(p.drop_probability));
    }
  }
  p.layout = OneOf(marks, "layout", p.layout, kLayouts);
  marks.Finish();
  return p;
}

}  // namespace

RenderParameters ParseRender(JsonObject render, double arm_length_m, double base_radius_m) {
  RenderParameters p;
  p.width_px = PositiveInteger(render, "width", p.width_px);
  p.height_px = PositiveInteger(render, "height", p.height_px);
  if (const auto fps = render.Optional("fps")) {
    p.fps = fps->Number();
    CheckPositive(*fps, p.fps);
  }
  if (const auto scale = render.Optional("meters_per_pixel")) {
    const double value = scale->Number();
    CheckPositive(*scale, value);
    p.meters_per_pixel = value;
  }
  if (const auto base = render.Optional("base_px")) p.base_px = base->Vector2();
  if (const auto direction = render.Optional("base_direction_px")) {
    p.base_direction_px = direction->Vector2();
    if (p.base_direction_px.norm() == 0) direction->Fail("must not be the zero vector");
  }
  if (const auto seed = render.Optional("seed")) {
    const int value = seed->Integer();
    if (value < 0) seed->Fail("must be >= 0, got " + std::to_string(value));
    p.seed = static_cast<std::uint64_t>(value);
  }
  p.format = OneOf(render, "format", p.format, kFormats);
  if (const auto supersample = render.Optional("supersample")) {
    p.supersample = supersample->Integer();
    // 16 x 16 samples per pixel already resolve coverage to 1/256.
    if (p.supersample < 1 || p.supersample > 16) {
      supersample->Fail("must lie in [1, 16], got " + std::to_string(p.supersample));
    }
  }
  p.textured_background = Flag(render, "textured_background", p.textured_background);
  if (const auto stones = render.Optional("stones")) {
    p.stones = stones->Integer();
    if (p.stones < 0) stones->Fail("must be >= 0, got " + std::to_string(p.stones));
  }
  p.skin_texture = Flag(render, "skin_texture", p.skin_texture);
  if (const auto suckers = render.Optional("suckers")) {
    p.suckers = suckers->Integer();
    if (p.suckers < 0) suckers->Fail("must be >= 0, got " + std::to_string(p.suckers));
  }
  p.sensor_noise_sigma = NonNegative(render, "sensor_noise", p.sensor_noise_sigma);
  p.flicker_amplitude = NonNegative(render, "flicker_amplitude", p.flicker_amplitude);
  p.flicker_frequency_hz = NonNegative(render, "flicker_frequency", p.flicker_frequency_hz);
  p.motion_blur_samples = PositiveInteger(render, "motion_blur_samples", p.motion_blur_samples);
  if (const auto exposure = render.Optional("motion_blur_exposure")) {
    p.motion_blur_exposure = exposure->Number();
    if (p.motion_blur_exposure < 0 || p.motion_blur_exposure > 1) {
      exposure->Fail("must lie in [0, 1] (a fraction of the frame interval), got " +
                     FormatNumber(p.motion_blur_exposure));
    }
  }
  p.distractor = Flag(render, "distractor", p.distractor);
  if (const auto radius = render.Optional("distractor_radius_px")) {
    p.distractor_radius_px = radius->Number();
    CheckPositive(*radius, p.distractor_radius_px);
  }
  p.distractor_clearance_px = NonNegative(render, "distractor_clearance_px", p.distractor_clearance_px);
  p.write_background = Flag(render, "write_background", p.write_background);
  p.obstacles_above_arm = Flag(render, "obstacles_above_arm", p.obstacles_above_arm);
  p.base_end = OneOf(render, "base_end", p.base_end, kBaseEnds);
  const auto radii = render.Optional("body_radii_m");
  if (radii) p.body_radii_m = radii->Vector2();
  if (const auto offset = render.Optional("body_offset_m")) p.body_offset_m = offset->Vector2();
  CheckBodyRadii(p, radii, render, base_radius_m);
  if (const auto marks = render.Optional("marks")) p.marks = ParseMarks(JsonObject(*marks), arm_length_m);
  render.Finish();
  return p;
}

nlohmann::json RenderToJson(const RenderParameters& p) {
  const MarkingParameters& m = p.marks;
  nlohmann::json out = {{"width", p.width_px},
                        {"height", p.height_px},
                        {"fps", p.fps},
                        {"base_direction_px", {p.base_direction_px.x(), p.base_direction_px.y()}},
                        {"seed", p.seed},
                        {"format", p.format},
                        {"supersample", p.supersample},
                        {"textured_background", p.textured_background},
                        {"stones", p.stones},
                        {"skin_texture", p.skin_texture},
                        {"suckers", p.suckers},
                        {"sensor_noise", p.sensor_noise_sigma},
                        {"flicker_amplitude", p.flicker_amplitude},
                        {"flicker_frequency", p.flicker_frequency_hz},
                        {"motion_blur_samples", p.motion_blur_samples},
                        {"motion_blur_exposure", p.motion_blur_exposure},
                        {"distractor", p.distractor},
                        {"distractor_radius_px", p.distractor_radius_px},
                        {"distractor_clearance_px", p.distractor_clearance_px},
                        {"write_background", p.write_background},
                        {"marks",
                         {{"arclengths", m.arclengths_m},
                          {"first", m.first_marker_m},
                          {"spacing", m.marker_spacing_m},
                          {"noise_px", m.noise_px},
                          {"drop_probability", m.drop_probability},
                          {"layout", m.layout}}}};
  // Unset, the camera is chosen from the motion: leaving them out keeps it so when read back.
  if (p.meters_per_pixel) out["meters_per_pixel"] = *p.meters_per_pixel;
  if (p.base_px) out["base_px"] = {p.base_px->x(), p.base_px->y()};
  if (p.obstacles_above_arm) out["obstacles_above_arm"] = true;
  // The base end's fields only when not their defaults: the echo of a "cut" arm holds none of them.
  const RenderParameters defaults;
  if (p.base_end != defaults.base_end) out["base_end"] = p.base_end;
  if (p.body_radii_m != defaults.body_radii_m) out["body_radii_m"] = {p.body_radii_m.x(), p.body_radii_m.y()};
  if (p.body_offset_m) out["body_offset_m"] = {p.body_offset_m->x(), p.body_offset_m->y()};
  return out;
}

std::optional<RenderParameters> ParseRenderSection(const io::ScenarioDocument& scenario, double arm_length_m) {
  const auto render = scenario.document.find("render");
  if (render == scenario.document.end() || render->is_null()) return std::nullopt;
  return ParseRender(JsonObject(JsonValue(*render, scenario.source, "render")), arm_length_m,
                     DocumentBaseRadius(scenario.document));
}

}  // namespace octoarm::synth
