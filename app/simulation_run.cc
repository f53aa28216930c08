#include "app/simulation_run.h"

#include <chrono>
#include <cstdio>

#include <fmt/format.h>

#include "app/cli.h"
#include "core/analysis/bend.h"
#include "core/io/scenario_io.h"
#include "core/io/stage_io.h"
#include "core/io/trajectory_io.h"
#include "core/log/logging.h"
#include "app/progress.h"

namespace octoarm::app {
namespace {

nlohmann::json SummaryToJson(const simulation::SimulationResult& result) {
  const simulation::SimulationSummary& summary = result.summary;
  const ArmFrame& last = result.trajectory.frames.back();
  return {{"final_distance_to_target",
           summary.final_distance_to_target_m ? nlohmann::json(*summary.final_distance_to_target_m)
                                              : nlohmann::json(nullptr)},
          {"final_s_bar", summary.final_s_bar_m},
          {"tip", {last.x_m.back(), last.y_m.back()}},
          {"reached", summary.reached},
          {"steps", summary.steps},
          {"rejected_steps", summary.rejected_steps},
          {"newton_iterations", summary.newton_iterations},
          {"min_step", summary.min_step_s},
          {"max_step", summary.max_step_s},
          {"wall_seconds", summary.wall_seconds},
          {"real_time_factor", summary.wall_seconds > 0 ? summary.simulated_s / summary.wall_seconds : 0.0},
          {"max_penetration_ratio", summary.max_penetration_ratio},
          {"warnings", summary.warnings}};
}

// The solver settings actually used, for provenance next to the scenario.
nlohmann::json SolverToJson(const simulation::SimulationOptions& options) {
  return {{"contact_stiffness", options.contact_stiffness_n_per_m},
          {"contact_damping_ratio", options.contact_damping_ratio},
          {"blowup_penetration_ratio", options.blowup_penetration_ratio},
          {"initial_step", options.initial_step_s},
          {"min_step", options.min_step_s},
          {"max_step", options.max_step_s.value_or(0.0)},
          {"max_newton_iterations", options.max_newton_iterations}};
}

}  // namespace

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

nlohmann::json SimulationToJson(const Scenario& scenario, const SimulationRun& run) {
  const simulation::SimulationResult& result = run.result;
  nlohmann::json body = io::TrajectoryToJson(result.trajectory);
  body["bend"] = io::BendToJson(TrackBend(result.trajectory));
  if (scenario.target && !scenario.target->AtInfinity()) {
    // The authors' "bend velocity": the material speed of the point at s_bar.
    std::vector<double> s_bar;
    for (const ArmFrame& frame : result.trajectory.frames) s_bar.push_back(frame.s_bar_m);
    const PointSpeedSeries at_s_bar = MaterialSpeedAt(result.trajectory, s_bar);
    body["bend"]["s_bar_speed"] = {{"t", at_s_bar.t_s},
                                   {"s", at_s_bar.s_m},
                                   {"speed", at_s_bar.speed_m_per_s},
                                   {"speed_filtered", at_s_bar.speed_filtered_m_per_s}};
  }
  body["summary"] = SummaryToJson(result);
  body["scenario"] = io::ScenarioToJson(scenario);
  body["solver"] = SolverToJson(run.options);
  const simulation::SimulationSummary& summary = result.summary;
  body["stage"] = io::StageToJson({"simulate",
                                   !summary.diverged,
                                   summary.BriefReport(),
                                   summary.wall_seconds,
                                   {{"steps", static_cast<double>(summary.steps)},
                                    {"simulated seconds", summary.simulated_s},
                                    {"final s_bar [m]", summary.final_s_bar_m}}});
  return body;
}

}  // namespace octoarm::app
