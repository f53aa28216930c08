#include "app/cli.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>

#include "core/error.h"
#include "core/log/logging.h"

namespace octoarm::app {

void SetUpCommand(CLI::App& app, CommonOptions& common, const std::string& example) {
  app.add_option("--out", common.out, "output folder (created if missing)")->capture_default_str();
  app.add_flag("--quiet", common.quiet, "no progress line; only warnings and errors");
  app.add_option("--log-level", common.log_level, "debug, info, warning, error or off")
      ->capture_default_str()
      ->check(CLI::IsMember({"debug", "info", "warning", "warn", "error", "off"}));
  app.footer("Example:\n  " + example);
}

void AddOverrideOption(CLI::App& app, std::vector<std::string>& overrides) {
  app.add_option("--set", overrides,
                 "override one scenario field, value read as JSON, e.g. --set control.mu_tilde=40 "
                 "--set 'target.position=[0.1,0.08]' (repeatable)")
      ->take_all()
      ->allow_extra_args(false);
}

std::string Trim(const std::string& text) {
  const auto begin = text.find_first_not_of(" \t");
  if (begin == std::string::npos) return "";
  return text.substr(begin, text.find_last_not_of(" \t") - begin + 1);
}

std::vector<std::string> SplitList(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::size_t begin = 0;
  while (true) {
    const std::size_t end = text.find(separator, begin);
    parts.push_back(Trim(text.substr(begin, end == std::string::npos ? std::string::npos : end - begin)));
    if (end == std::string::npos) break;
    begin = end + 1;
  }
  return parts;
}

std::optional<double> ParseNumber(const std::string& text) {
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (used != text.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

bool SweepAxis::Numeric() const {
  return std::all_of(values.begin(), values.end(), [](const nlohmann::json& v) { return v.is_number(); });
}

SweepAxis ParseSweep(const std::string& text) {
  const std::size_t equals = text.find('=');
  if (equals == std::string::npos || equals == 0) {
    throw InputError("--sweep " + text, "expected field.path=v1,v2,... or field.path=first:last:step");
  }
  SweepAxis sweep;
  sweep.field = io::NormalisePath(text.substr(0, equals), text);
  const std::string list = text.substr(equals + 1);
  const std::vector<std::string> range = SplitList(list, ':');
  if (range.size() == 3) {
    const std::optional<double> first = ParseNumber(range[0]), last = ParseNumber(range[1]),
                                step = ParseNumber(range[2]);
    if (!first || !last || !step || !(*step > 0) || *last < *first) {
      throw InputError("--sweep " + sweep.field,
                       "a range is first:last:step with first <= last and step > 0, got '" + list + "'");
    }
    const double count = std::floor((*last - *first) / *step * (1 + 1e-12)) + 1;
    if (count > kMaxSweepValues) {
      throw InputError("--sweep " + sweep.field,
                       "a range of at most " + std::to_string(kMaxSweepValues) + " values, got '" + list + "'");
    }
    for (int i = 0; i < static_cast<int>(count); ++i) sweep.values.emplace_back(*first + i * *step);
    return sweep;
  }
  if (range.size() != 1) throw InputError("--sweep " + sweep.field, "a range is first:last:step, got '" + list + "'");
  // Vectors hold commas: a list of them is separated by ';'.
  const bool vectors = list.find(';') != std::string::npos || Trim(list).starts_with('[');
  for (const std::string& item : SplitList(list, vectors ? ';' : ',')) {
    if (item.empty()) throw InputError("--sweep " + sweep.field, "an empty value in '" + list + "'");
    const std::optional<double> value = ParseNumber(item);
    if (value) {
      sweep.values.emplace_back(*value);
    } else if (item.starts_with('[')) {
      nlohmann::json vector = nlohmann::json::parse(item, nullptr, /*allow_exceptions=*/false);
      const bool numbers = vector.is_array() && !vector.empty() &&
                           std::all_of(vector.begin(), vector.end(), [](const auto& v) { return v.is_number(); });
      if (!numbers) {
        throw InputError("--sweep " + sweep.field, "a vector is [number, number, ...], got '" + item + "'");
      }
      sweep.values.push_back(std::move(vector));
    } else {
      sweep.values.emplace_back(item);
    }
  }
  return sweep;
}

std::vector<io::Override> ParseOverrides(const std::vector<std::string>& texts) {
  std::vector<io::Override> overrides;
  for (const std::string& text : texts) overrides.push_back(io::ParseOverride(text));
  return overrides;
}

namespace {

// --out is a folder, or is made one: a regular file on its way is refused
// before any work is done, not when the first output is written.
void CheckOutFolder(const std::string& out) {
  std::filesystem::path prefix;
  for (const std::filesystem::path& part : std::filesystem::path(out)) {
    prefix /= part;
    std::error_code error;
    const std::filesystem::file_status status = std::filesystem::status(prefix, error);
    if (!std::filesystem::exists(status)) return;
    if (!std::filesystem::is_directory(status)) {
      throw InputError("--out " + out, prefix.string() + " is a file, not a folder");
    }
  }
}

}  // namespace

int RunCommand(CLI::App& app, const CommonOptions& common, int argc, char** argv, const std::function<int()>& body) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitUsage;
  }
  log::Level level = log::Level::kInfo;
  log::ParseLevel(common.log_level, level);
  if (common.quiet && level < log::Level::kWarning) level = log::Level::kWarning;
  log::SetLevel(level);
  try {
    CheckOutFolder(common.out);
    return body();
  } catch (const InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
  }
  return kExitFailure;
}

}  // namespace octoarm::app
