#pragma once
// What two equal runs may differ in: provenance (input paths) and timing.

#include <nlohmann/json.hpp>

namespace octoarm::testing {

inline nlohmann::json WithoutTiming(nlohmann::json value) {
  if (value.is_object()) {
    for (const char* key : {"stage", "inputs", "wall_seconds", "frames_per_second", "real_time_factor"})
      value.erase(key);
    for (auto& [key, item] : value.items()) item = WithoutTiming(item);
  } else if (value.is_array()) {
    for (auto& item : value) item = WithoutTiming(item);
  }
  return value;
}

}  // namespace octoarm::testing
