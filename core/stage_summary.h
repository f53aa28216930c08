#pragma once
// What every stage run reports, as data (STYLE.md: the report is built from
// summaries, not from logs): which stage, whether its result is usable, one
// line for people, the wall time, and the few numbers worth a table row.

#include <string>
#include <utility>
#include <vector>

namespace octoarm {

struct StageSummary {
  std::string stage;   // "track", "reconstruct", "simulate", ...
  bool usable = true;  // false: later stages cannot use the result.
  std::string brief;   // the stage's one-line report.
  double wall_seconds = 0.0;
  std::vector<std::pair<std::string, double>> figures;  // (name with unit, value)
};

}  // namespace octoarm
