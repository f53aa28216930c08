#include "core/io/json_reader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "core/error.h"

namespace octoarm::io {
namespace {

std::string TypeName(const nlohmann::json& value) {
  if (value.is_number()) return "a number";
  if (value.is_string()) return "a string";
  if (value.is_boolean()) return "a boolean";
  if (value.is_array()) return "an array";
  if (value.is_object()) return "an object";
  return "null";
}

// A syntax error or a number out of range (1e999). nlohmann's message
// starts with "[json.exception.parse_error.101] "; keep the rest.
InputError NotValidJson(const std::string& display_name, const nlohmann::json::exception& e) {
  std::string what = e.what();
  const auto bracket = what.find("] ");
  if (bracket != std::string::npos) what = what.substr(bracket + 2);
  return InputError(display_name, "not valid JSON: " + what);
}

}  // namespace

std::string JsonSource::Where(const std::string& path) const {
  for (const std::string& overridden : overridden_paths) {
    const bool is_parent = path.size() > overridden.size() && path.compare(0, overridden.size(), overridden) == 0 &&
                           (path[overridden.size()] == '.' || path[overridden.size()] == '[');
    if (path == overridden || is_parent) return "--set " + path;
  }
  if (path.empty()) return file;
  return file + ": " + path;
}

nlohmann::json ReadJsonFile(const std::string& path, const std::string& display_name) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) throw InputError(display_name, "is a folder, not a JSON file");
  if (!std::filesystem::exists(path, error)) throw InputError(display_name, "file not found");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(display_name, "cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) throw InputError(display_name, "file is empty");
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw NotValidJson(display_name, e);
  }
}

nlohmann::json ReadJsonFileStreaming(const std::string& path, const std::string& display_name,
                                     const std::string& array_key,
                                     const std::function<void(const nlohmann::json&, std::size_t)>& element) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"), std::fclose);
  if (!file) throw InputError(display_name, "cannot open file");
  int c = 0;
  while ((c = std::fgetc(file.get())) != EOF && std::isspace(c)) {
  }
  if (c == EOF) throw InputError(display_name, "file is empty");
  std::ungetc(c, file.get());
  using Json = nlohmann::json;
  std::string top_key;  // the top-level member being parsed
  std::size_t index = 0;
  try {
    Json rest = Json::parse(file.get(), [&](int depth, Json::parse_event_t event, Json& parsed) {
      if (depth == 1 && event == Json::parse_event_t::key) top_key = parsed.get<std::string>();
      const bool element_done =
          depth == 2 && (event == Json::parse_event_t::object_end || event == Json::parse_event_t::array_end ||
                         event == Json::parse_event_t::value);
      if (element_done && top_key == array_key) {
        element(parsed, index++);
        return false;  // dropped: the next element reuses the memory
      }
      return true;
    });
    return rest;
  } catch (const nlohmann::json::exception& e) {
    throw NotValidJson(display_name, e);
  }
}

std::string ChildPath(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

std::string IndexPath(const std::string& parent, std::size_t index) {
  return parent + "[" + std::to_string(index) + "]";
}

void JsonValue::Fail(const std::string& message) const { throw InputError(source_->Where(path_), message); }

double JsonValue::Number() const {
  if (!value_->is_number()) Fail("expected a number, got " + TypeName(*value_));
  const double number = value_->get<double>();
  if (!std::isfinite(number)) Fail("expected a finite number");
  return number;
}

int JsonValue::Integer() const {
  if (!value_->is_number()) Fail("expected an integer, got " + TypeName(*value_));
  if (value_->is_number_float()) {
    const double number = value_->get<double>();
    if (number != std::floor(number)) Fail("expected an integer, got " + FormatNumber(number));
  }
  const double number = value_->get<double>();
  if (std::abs(number) > 2e9) Fail("integer out of range: " + FormatNumber(number));
  return static_cast<int>(number);
}

bool JsonValue::Boolean() const {
  if (!value_->is_boolean()) Fail("expected true or false, got " + TypeName(*value_));
  return value_->get<bool>();
}

std::string JsonValue::String() const {
  if (!value_->is_string()) Fail("expected a string, got " + TypeName(*value_));
  return value_->get<std::string>();
}

std::string JsonValue::OneOf(const std::vector<std::string>& choices) const {
  std::string expected;
  for (std::size_t i = 0; i < choices.size(); ++i) {
    expected += (i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ") + ("\"" + choices[i] + "\"");
  }
  if (!value_->is_string()) Fail("expected " + expected + ", got " + TypeName(*value_));
  const std::string text = value_->get<std::string>();
  if (std::find(choices.begin(), choices.end(), text) == choices.end()) {
    Fail("expected " + expected + ", got \"" + text + "\"");
  }
  return text;
}

Eigen::Vector2d JsonValue::Vector2() const {
  if (!value_->is_array() || value_->size() != 2) {
    Fail("expected an array of two numbers [x, y], got " +
         (value_->is_array() ? "an array of " + std::to_string(value_->size()) : TypeName(*value_)));
  }
  const std::vector<JsonValue> items = Array();
  return {items[0].Number(), items[1].Number()};
}

std::vector<JsonValue> JsonValue::Array() const {
  if (!value_->is_array()) Fail("expected an array, got " + TypeName(*value_));
  std::vector<JsonValue> items;
  items.reserve(value_->size());
  for (std::size_t i = 0; i < value_->size(); ++i) items.emplace_back((*value_)[i], *source_, IndexPath(path_, i));
  return items;
}

JsonObject::JsonObject(const JsonValue& value) : value_(value) {
  if (!value.raw().is_object()) {
    value.Fail("expected an object, got " + TypeName(value.raw()));
  }
}

bool JsonObject::Has(const std::string& key) const { return value_.raw().contains(key); }

std::optional<JsonValue> JsonObject::Optional(const std::string& key) {
  if (std::find(asked_keys_.begin(), asked_keys_.end(), key) == asked_keys_.end()) asked_keys_.push_back(key);
  const auto it = value_.raw().find(key);
  if (it == value_.raw().end()) return std::nullopt;
  return JsonValue(*it, value_.source(), ChildPath(value_.path(), key));
}

JsonValue JsonObject::Required(const std::string& key) {
  std::optional<JsonValue> value = Optional(key);
  if (!value) {
    JsonValue(nlohmann::json(), value_.source(), ChildPath(value_.path(), key)).Fail("required field is missing");
  }
  return *value;
}

double JsonObject::Number(const std::string& key, double fallback) {
  const std::optional<JsonValue> value = Optional(key);
  return value ? value->Number() : fallback;
}

int JsonObject::Integer(const std::string& key, int fallback) {
  const std::optional<JsonValue> value = Optional(key);
  return value ? value->Integer() : fallback;
}

std::string JsonObject::String(const std::string& key, const std::string& fallback) {
  const std::optional<JsonValue> value = Optional(key);
  return value ? value->String() : fallback;
}

void JsonObject::Finish() const {
  for (const auto& [key, item] : value_.raw().items()) {
    if (std::find(asked_keys_.begin(), asked_keys_.end(), key) != asked_keys_.end()) continue;
    std::string allowed;
    for (const std::string& known : asked_keys_) allowed += (allowed.empty() ? "" : ", ") + known;
    JsonValue(item, value_.source(), ChildPath(value_.path(), key))
        .Fail(allowed.empty() ? "unknown key" : "unknown key (known here: " + allowed + ")");
  }
}

void CheckPositive(const JsonValue& value, double number) {
  if (!(number > 0)) value.Fail("must be > 0, got " + FormatNumber(number));
}

void CheckNonNegative(const JsonValue& value, double number) {
  if (!(number >= 0)) value.Fail("must be >= 0, got " + FormatNumber(number));
}

}  // namespace octoarm::io
