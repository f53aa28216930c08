#include "core/io/overrides.h"

#include <algorithm>
#include <cctype>
#include <charconv>

#include "core/error.h"

namespace octoarm::io {
namespace {

// One step of a path: an object key or an array index.
struct PathStep {
  std::string key;
  bool is_index = false;
  std::size_t index = 0;
};

std::vector<PathStep> SplitPath(const std::string& path, const std::string& option) {
  // "a[1][2].b" and "a.1.2.b" are the same path.
  std::string dotted;
  for (char c : path) {
    if (c == '[') {
      dotted += '.';
    } else if (c != ']') {
      dotted += c;
    }
  }
  std::vector<PathStep> steps;
  std::size_t begin = 0;
  while (true) {
    const std::size_t end = dotted.find('.', begin);
    const std::string token = dotted.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
    if (token.empty()) throw InputError("--set " + option, "empty key in path '" + path + "'");
    PathStep step;
    if (std::all_of(token.begin(), token.end(), [](unsigned char c) { return std::isdigit(c); })) {
      step.is_index = true;
      const auto [end_of_number, error] = std::from_chars(token.data(), token.data() + token.size(), step.index);
      if (error != std::errc())
        throw InputError("--set " + option, "index " + token + " in path '" + path + "' is too large");
    } else {
      step.key = token;
    }
    steps.push_back(step);
    if (end == std::string::npos) break;
    begin = end + 1;
  }
  return steps;
}

std::string JoinPath(const std::vector<PathStep>& steps) {
  std::string path;
  for (const PathStep& step : steps) path = step.is_index ? IndexPath(path, step.index) : ChildPath(path, step.key);
  return path;
}

}  // namespace

std::string NormalisePath(const std::string& path, const std::string& option) {
  return JoinPath(SplitPath(path, option));
}

const nlohmann::json* FindPath(const nlohmann::json& document, const std::string& path) {
  const nlohmann::json* node = &document;
  for (const PathStep& step : SplitPath(path, path)) {
    if (step.is_index) {
      if (!node->is_array() || step.index >= node->size()) return nullptr;
      node = &(*node)[step.index];
    } else {
      if (!node->is_object() || !node->contains(step.key)) return nullptr;
      node = &(*node)[step.key];
    }
  }
  return node;
}

Override ParseOverride(const std::string& text) {
  const auto equals = text.find('=');
  if (equals == std::string::npos || equals == 0) {
    throw InputError("--set " + text, "expected key.path=value");
  }
  const std::string key = text.substr(0, equals);
  const std::string value_text = text.substr(equals + 1);
  Override result;
  result.path = NormalisePath(key, text);
  try {
    result.value = nlohmann::json::parse(value_text);
  } catch (const nlohmann::json::parse_error&) {
    result.value = value_text;  // a bare word: a string
  } catch (const nlohmann::json::out_of_range&) {
    throw InputError("--set " + result.path, "number out of range: " + value_text);
  }
  return result;
}

void ApplyOverrides(const std::vector<Override>& overrides, nlohmann::json& document, JsonSource& source) {
  for (const Override& override : overrides) {
    const std::vector<PathStep> steps = SplitPath(override.path, override.path);
    nlohmann::json* node = &document;
    std::string walked;
    for (const PathStep& step : steps) {
      if (step.is_index) {
        if (!node->is_array() || step.index >= node->size()) {
          throw InputError("--set " + override.path, walked + " has no element " + std::to_string(step.index));
        }
        node = &(*node)[step.index];
        walked = IndexPath(walked, step.index);
      } else {
        if (node->is_null()) *node = nlohmann::json::object();
        if (!node->is_object()) {
          throw InputError("--set " + override.path, (walked.empty() ? "the document" : walked) + " is not an object");
        }
        node = &(*node)[step.key];
        walked = ChildPath(walked, step.key);
      }
    }
    *node = override.value;
    source.overridden_paths.insert(override.path);
  }
}

}  // namespace octoarm::io
