#pragma once
// Strict reading of JSON input files: every value is fetched through a
// reader that knows its file and JSON path, so each error names both
// ("scenario.json: rod.length: must be > 0, got -0.2"), and every object
// rejects keys nobody asked for (a typo must not pass silently).

#include <Eigen/Core>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/check.h"

namespace octoarm::io {

// Where values come from: the file's display name, plus the JSON paths that
// a command-line `--set` replaced (errors there name the option instead).
struct JsonSource {
  std::string file;
  std::set<std::string> overridden_paths;

  // "file: path", or "--set path" when the path (or a parent) was overridden.
  std::string Where(const std::string& path) const;
};

// Reads and parses a JSON file; throws InputError naming the file.
nlohmann::json ReadJsonFile(const std::string& path, const std::string& display_name);

// Reads a JSON file whose top-level object holds a long array under
// `array_key` (a stage output's frames): each element is handed to
// `element(value, index)` as soon as it is parsed and then dropped, so the
// file is never held whole, as text or as a tree. Returns the rest of the
// document, with `array_key` an empty array. Errors as ReadJsonFile.
nlohmann::json ReadJsonFileStreaming(const std::string& path, const std::string& display_name,
                                     const std::string& array_key,
                                     const std::function<void(const nlohmann::json&, std::size_t)>& element);

// Joins JSON paths: Child("rod", "length") = "rod.length", Index("a", 2) = "a[2]".
std::string ChildPath(const std::string& parent, const std::string& key);
std::string IndexPath(const std::string& parent, std::size_t index);

// A JSON value at a path, with typed accessors that throw InputError.
class JsonValue {
 public:
  JsonValue(const nlohmann::json& value, const JsonSource& source, std::string path)
      : value_(&value), source_(&source), path_(std::move(path)) {}

  const nlohmann::json& raw() const { return *value_; }
  const std::string& path() const { return path_; }
  const JsonSource& source() const { return *source_; }
  bool IsNull() const { return value_->is_null(); }

  double Number() const;  // finite number
  int Integer() const;
  bool Boolean() const;
  std::string String() const;
  Eigen::Vector2d Vector2() const;  // [x, y]
  std::vector<JsonValue> Array() const;
  // A string that must be one of `choices`; anything else fails with
  // 'expected "a", "b" or "c", got "d"' (a non-string: 'got a number').
  std::string OneOf(const std::vector<std::string>& choices) const;

  // Throws InputError("where: message").
  [[noreturn]] void Fail(const std::string& message) const;

 private:
  const nlohmann::json* value_;
  const JsonSource* source_;
  std::string path_;
};

// A JSON object whose keys are consumed one by one; Finish() rejects the rest.
class JsonObject {
 public:
  explicit JsonObject(const JsonValue& value);

  bool Has(const std::string& key) const;
  // The value at key (marked as read); nullopt when absent.
  std::optional<JsonValue> Optional(const std::string& key);
  // The value at key; throws "required field is missing" when absent.
  JsonValue Required(const std::string& key);

  double Number(const std::string& key, double fallback);
  int Integer(const std::string& key, int fallback);
  std::string String(const std::string& key, const std::string& fallback);

  const JsonValue& value() const { return value_; }
  // Throws for the first key that was never asked for, listing the known keys.
  void Finish() const;

 private:
  JsonValue value_;
  std::vector<std::string> asked_keys_;  // every key asked for, present or not, in order.
};

// Range checks in the Ceres style: "must be > 0, got -0.2".
void CheckPositive(const JsonValue& value, double number);
void CheckNonNegative(const JsonValue& value, double number);

}  // namespace octoarm::io
