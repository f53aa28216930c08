#pragma once
// Reading and writing the scenario's `render` section (synth/render.h).

#include <nlohmann/json.hpp>
#include <optional>

#include "core/io/json_reader.h"
#include "core/io/scenario_io.h"
#include "synth/render.h"

namespace octoarm::synth {

using io::JsonObject;

// Validates a `render` object; `arm_length_m` bounds the marker arc lengths.
RenderParameters ParseRender(JsonObject render, double arm_length_m);
// Every field; meters_per_pixel and base_px only when set, obstacles_above_arm only when true.
nlohmann::json RenderToJson(const RenderParameters& render);

// The `render` section of a scenario file; nullopt when it is absent or null.
std::optional<RenderParameters> ParseRenderSection(const io::ScenarioDocument& scenario, double arm_length_m);

}  // namespace octoarm::synth
