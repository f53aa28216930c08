#include "app/simulation_run.h"

#include <fmt/format.h>

#include <chrono>
#include <cstdio>

#include "app/cli.h"
#include "app/progress.h"
#include "core/analysis/bend.h"
#include "core/io/scenario_io.h"
#include "core/io/stage_io.h"
#include "core/io/trajectory_io.h"
#include "core/log/logging.h"

namespace octoarm::app {

SimulationRun RunSimulation(const Scenario& scenario, bool quiet) {
  SimulationRun run;
  ProgressLine progress(!quiet);
  const auto started = std::chrono::steady_clock::now();
  run.options.progress = [&](double t_s, long steps) {
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    progress.Update(fmt::format("simulate {}: t = {:.2f} / {:.2f} s, {} steps, {:.0f} steps/s", scenario.name, t_s,
                                scenario.time.duration_s, steps, wall > 0 ? steps / wall : 0.0));
  };
  run.result = simulation::Simulate(scenario, run.options);
  progress.Finish();
  run.options.progress = nullptr;  // it refers to this frame's locals
  log::Info("{}", run.result.summary.BriefReport());
  return run;
}

int ReportDivergence(const simulation::SimulationSummary& summary, const std::string& not_written) {
  std::fprintf(stderr,
               "error: simulation diverged at t = %.6g s (%s)\n"
               "hint: try a tighter time.tolerance, a smaller fixed time.dt, or a lower control.mu_tilde; %s\n",
               summary.diverged_at_s, summary.divergence_reason.c_str(), not_written.c_str());
  return kExitFailure;
}

}  // namespace octoarm::app
