// `octoarm simulate SCENARIO.json`: the planar arm under the sensory feedback
// law (simulation/), written as simulation.json with its bend track.

#include <cmath>
#include <chrono>
#include <cstdio>
#include <filesystem>

#include <fmt/format.h>

#include "app/cli.h"
#include "app/commands.h"
#include "core/bend.h"
#include "core/io/output_writer.h"
#include "core/io/scenario_io.h"
#include "core/io/trajectory_io.h"
#include "core/logging.h"
#include "core/progress.h"
#include "simulation/simulation.h"

namespace octoarm::app {
namespace {

// The arm reaches a point target when the target touches its surface: the
// centerline distance at s_bar is within the local radius there.
bool Reached(const Scenario& scenario, const simulation::SimulationSummary& summary) {
  if (!scenario.target || scenario.target->AtInfinity()) return false;
  return summary.final_distance_to_target_m <= scenario.rod.RadiusAt(summary.final_s_bar_m);
}

nlohmann::json SimulationSummaryToJson(const Scenario& scenario, const simulation::SimulationResult& result) {
  const simulation::SimulationSummary& summary = result.summary;
  const ArmFrame& last = result.trajectory.frames.back();
  const bool point_target = scenario.target && !scenario.target->AtInfinity();
  return {{"final_distance_to_target",
           point_target ? nlohmann::json(summary.final_distance_to_target_m) : nlohmann::json(nullptr)},
          {"final_s_bar", summary.final_s_bar_m},
          {"tip", {last.x_m.back(), last.y_m.back()}},
          {"reached", Reached(scenario, summary)},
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
nlohmann::json SimulationOptionsToJson(const simulation::SimulationOptions& options) {
  return {{"contact_stiffness", options.contact_stiffness_n_per_m},
          {"contact_damping_ratio", options.contact_damping_ratio},
          {"blowup_penetration_ratio", options.blowup_penetration_ratio},
          {"initial_step", options.initial_step_s},
          {"min_step", options.min_step_s},
          {"max_step", options.max_step_s},
          {"max_newton_iterations", options.max_newton_iterations}};
}

}  // namespace

int RunSimulate(int argc, char** argv) {
  CLI::App app("Simulate the arm under the sensory feedback law; writes simulation.json into --out.",
               "octoarm simulate");
  CommonOptions common;
  std::string scenario_path;
  std::vector<std::string> overrides;
  app.add_option("scenario", scenario_path, "scenario file (octoarm.scenario/1)")->required();
  AddOverrideOption(app, overrides);
  SetUpCommand(app, common,
               "octoarm simulate data/scenarios/bend_formation.json --set control.mu_tilde=40 --out runs/bend");
  return RunCommand(app, common, argc, argv, [&] {
    const Scenario scenario = io::LoadScenario(scenario_path, ParseOverrides(overrides));
    ProgressLine progress(!common.quiet);
    simulation::SimulationOptions options;
    const auto started = std::chrono::steady_clock::now();
    options.progress = [&](double t_s, long steps) {
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      progress.Update(fmt::format("simulate {}: t = {:.2f} / {:.2f} s, {} steps, {:.0f} steps/s", scenario.name, t_s,
                                  scenario.time.duration_s, steps, wall > 0 ? steps / wall : 0.0));
    };
    const simulation::SimulationResult result = simulation::Simulate(scenario, options);
    progress.Finish();
    log::Info("{}", result.summary.BriefReport());
    if (result.summary.diverged) {
      std::fprintf(stderr,
                   "error: simulation diverged at t = %.6g s (%s)\n"
                   "hint: try a tighter time.tolerance, a fixed smaller time.dt, or a lower control.mu_tilde; "
                   "no simulation.json was written\n",
                   result.summary.diverged_at_s, result.summary.divergence_reason.c_str());
      return kExitFailure;
    }
    const BendTrack bend = TrackBend(result.trajectory);
    std::vector<double> s_bar;
    for (const ArmFrame& frame : result.trajectory.frames) s_bar.push_back(frame.s_bar_m);

    nlohmann::json body = io::TrajectoryToJson(result.trajectory);
    body["bend"] = io::BendToJson(bend);
    if (scenario.target) {
      // The authors' "bend velocity": the material speed of the point at s_bar.
      const PointSpeedSeries at_s_bar = MaterialSpeedAt(result.trajectory, s_bar);
      body["bend"]["s_bar_speed"] = {{"t", at_s_bar.t_s},
                                     {"s", at_s_bar.s_m},
                                     {"speed", at_s_bar.speed_m_per_s},
                                     {"speed_filtered", at_s_bar.speed_filtered_m_per_s}};
    }
    body["summary"] = SimulationSummaryToJson(scenario, result);
    body["scenario"] = io::ScenarioToJson(scenario);
    body["solver"] = SimulationOptionsToJson(options);
    const auto out = std::filesystem::path(common.out) / "simulation.json";
    io::WriteJsonOutput(out, "simulation", std::move(body), {io::DescribeInput(scenario_path)});
    std::printf("%s\n", out.string().c_str());
    return kExitSuccess;
  });
}

}  // namespace octoarm::app
