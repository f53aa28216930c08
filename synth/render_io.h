#pragma once
// Reading and writing the scenario's `render` section (synth/render.h).

#include <nlohmann/json.hpp>
#include <optional>

#include "core/io/json_reader.h"
#include "core/io/scenario_io.h"
#include "synth/render.h"

namespace octoarm::synth {

using io::JsonObject;

// Validates a `render` object; `arm_length_m` bounds the marker arc lengths,
// `base_radius_m` (the rod's r(0)) the mantle's width for base_end "body".
RenderParameters ParseRender(JsonObject render, double arm_length_m,
                             double base_radius_m = RodParameters{}.base_radius_m);
// Every field; meters_per_pixel, base_px and body_offset_m only when set,
// obstacles_above_arm only when true, base_end and body_radii_m only when not
// their defaults.
nlohmann::json RenderToJson(const RenderParameters& render);

// The `render` section of a scenario file; nullopt when it is absent or null.
// The mantle's width is checked against the document's rod.base_radius.
std::optional<RenderParameters> ParseRenderSection(const io::ScenarioDocument& scenario, double arm_length_m);

}  // namespace octoarm::synth
