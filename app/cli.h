#pragma once
// What every `octoarm` subcommand shares: the global options of SPEC.md
// (--out, --quiet, --log-level), the exit codes, and the one place that
// turns errors into them.

#include <CLI/CLI.hpp>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/io/overrides.h"

namespace octoarm::app {

// Exit status (SPEC.md): 0 success, 1 bad input or a failed run, 2 bad command line.
inline constexpr int kExitSuccess = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;

struct CommonOptions {
  std::string out = ".";           // --out DIR, created if missing.
  bool quiet = false;              // --quiet: no progress, warnings and errors only.
  std::string log_level = "info";  // --log-level.
};

// A subcommand's parser with the global options already added. `example`
// is printed at the end of --help.
void SetUpCommand(CLI::App& app, CommonOptions& common, const std::string& example);

// Adds `--set key.path=value` (repeatable).
void AddOverrideOption(CLI::App& app, std::vector<std::string>& overrides);

// `text` without leading and trailing blanks.
std::string Trim(const std::string& text);
// "a, b,c" -> {"a", "b", "c"}, each trimmed (an empty item stays, for the caller to refuse);
// `separator` ':' splits a range "first:last:step".
std::vector<std::string> SplitList(const std::string& text, char separator = ',');
// The whole of `text` as a finite number, else nullopt.
std::optional<double> ParseNumber(const std::string& text);
std::vector<io::Override> ParseOverrides(const std::vector<std::string>& texts);

// `--sweep field=v1,v2,...` or `field=first:last:step`: a scenario field and
// its values, numbers or, for a field that takes words (rod.damping_model),
// words; vectors are separated by ';' (`target.position=[0.1,0.08];[0.12,0.06]`).
struct SweepAxis {
  std::string field;  // normalised path.
  std::vector<nlohmann::json> values;
  // Every value is a number; the first word otherwise.
  bool Numeric() const;
  double Number(std::size_t i) const { return values[i].get<double>(); }
};
// The values one sweep (or a stability grid) may hold.
inline constexpr std::size_t kMaxSweepValues = 10000;
// Throws InputError "--sweep <text>: ..." when malformed.
SweepAxis ParseSweep(const std::string& text);

// Parses the command line, applies the log level, runs `body`, and maps
// failures to exit codes: a command-line error prints CLI11's message and
// returns 2; an InputError or any other exception prints "error: <cause>" on
// one line and returns 1.
int RunCommand(CLI::App& app, const CommonOptions& common, int argc, char** argv, const std::function<int()>& body);

}  // namespace octoarm::app
