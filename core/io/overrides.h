#pragma once
// Command-line overrides `--set key.path=value` (SPEC.md): the value is read
// as JSON (a bare word that is not JSON is taken as a string, so
// `--set rod.damping_model=paper` works) and put into the document before it
// is validated like the file.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/io/json_reader.h"

namespace octoarm::io {

struct Override {
  std::string path;  // normalised JSON path: "obstacles[0].radius"
  nlohmann::json value;
};

// Parses "key.path=value"; throws InputError naming the option when malformed.
Override ParseOverride(const std::string& text);

// Writes each override into `document`, creating missing objects on the way,
// and records the paths in `source` so errors name the option.
void ApplyOverrides(const std::vector<Override>& overrides, nlohmann::json& document, JsonSource& source);

}  // namespace octoarm::io
