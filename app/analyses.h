#pragma once
// The paper's analyses beyond single runs, as runs that write their files
// into a folder and return the page they drew: shared by their commands
// (`equilibrium --sweep`, `stability`) and by `reproduce`.

#include <string>
#include <vector>

#include "app/cli.h"
#include "compare/report.h"
#include "core/io/overrides.h"

namespace octoarm::app {

// Proposition 1 over one numeric field: equilibrium.json (`sweep`),
// sweep.csv, sweep.html; `confirm` points (first, last, between) confirmed
// by dynamic runs of `confirm_duration_s`.
compare::TablePage RunEquilibriumSweep(const std::string& scenario_path, const std::vector<io::Override>& overrides,
                                       const SweepAxis& axis, bool sharp, int confirm, double confirm_duration_s,
                                       const std::string& out_dir);

struct StabilityRunOptions {
  double boundary_tolerance = 0;   // 0: 1/100 of the sweep's spacing at each crossing.
  double confirm_duration_s = 10;  // 0: no dynamic runs.
  double perturbation_rad = 1e-3;
  int modes = 3;
};
// Linear stability over up to two swept fields (none: the scenario alone):
// stability.json, stability.csv, stability.html.
compare::TablePage RunStabilityMap(const std::string& scenario_path, const std::vector<io::Override>& overrides,
                                   const std::vector<SweepAxis>& axes, const StabilityRunOptions& options,
                                   const std::string& out_dir);

}  // namespace octoarm::app
