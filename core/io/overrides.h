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

// The normalised form of a field path ("obstacles.0.radius" and
// "obstacles[0].radius" are the same); `option` names the option in errors.
std::string NormalisePath(const std::string& path, const std::string& option);

// The value at a normalised path of `document`, or nullptr when absent.
const nlohmann::json* FindPath(const nlohmann::json& document, const std::string& path);

// Writes each override into `document`, creating missing objects on the way,
// and records the paths in `source` so errors name the option.
void ApplyOverrides(const std::vector<Override>& overrides, nlohmann::json& document, JsonSource& source);

}  // namespace octoarm::io
