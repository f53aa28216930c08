#pragma once
// Errors that reach the user. Bad input (a file, a field, a frame) throws
// InputError whose message names where the problem is; the CLI prints it as
// one line and exits 1. Expected outcomes (a lost frame, a diverged run) are
// values in the stage summaries, not exceptions.

#include <stdexcept>
#include <string>

namespace octoarm {

class InputError : public std::runtime_error {
 public:
  // `where` is a file, optionally followed by a JSON path or a CSV line:
  // "scenario.json: rod.length", "markers.csv:12".
  InputError(const std::string& where, const std::string& message)
      : std::runtime_error(where.empty() ? message : where + ": " + message) {}
};

}  // namespace octoarm
