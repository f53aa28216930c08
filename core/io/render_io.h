#pragma once
// Reading and writing the scenario's `render` section (core/render.h).

#include <nlohmann/json.hpp>

#include "core/io/json_reader.h"
#include "core/render.h"

namespace octoarm::io {

// Validates a `render` object; `arm_length_m` bounds the marker arc lengths.
RenderParameters ParseRender(JsonObject render, double arm_length_m);
nlohmann::json RenderToJson(const RenderParameters& render);

}  // namespace octoarm::io
