#include "app/stage_files.h"

#include <fmt/format.h>

#include <cmath>

#include "core/io/scenario_io.h"
#include "core/io/stage_io.h"
#include "core/io/tables.h"
#include "core/io/tracking_io.h"
#include "core/io/trajectory_io.h"
#include "core/log/logging.h"

namespace octoarm::app {

// An unset value is "not defined" inside the stage; files say it with null.
nlohmann::json NumberOrNull(std::optional<double> value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

nlohmann::json NumbersOrNull(const std::vector<std::optional<double>>& values) {
  nlohmann::json out = nlohmann::json::array();
  for (std::optional<double> v : values) out.push_back(NumberOrNull(v));
  return out;
}

namespace {

nlohmann::json SummaryToJson(const Scenario& scenario, const simulation::SimulationResult& result) {
  const simulation::SimulationSummary& summary = result.summary;
  const ArmFrame& last = result.trajectory.frames.back();
  return {{"final_distance_to_target", NumberOrNull(summary.final_distance_to_target_m)},
          {"final_s_bar", scenario.target ? NumberOrNull(summary.final_s_bar_m) : nlohmann::json(nullptr)},
          {"tip", {last.x_m.back(), last.y_m.back()}},
          {"reached", summary.reached},
          {"steps", summary.steps},
          {"rejected_steps", summary.rejected_steps},
          {"newton_iterations", summary.newton_iterations},
          {"min_step", summary.min_step_s},
          {"max_step", summary.max_step_s},
          {"wall_seconds", summary.wall_seconds},
          {"real_time_factor", summary.wall_seconds > 0 ? NumberOrNull(summary.simulated_s / summary.wall_seconds)
                                                        : nlohmann::json(nullptr)},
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
          {"max_step", NumberOrNull(options.max_step_s)},  // null: the output interval.
          {"max_newton_iterations", options.max_newton_iterations}};
}

}  // namespace

nlohmann::json PursuitBody(const simulation::PursuitAnalysis& analysis, const simulation::PursuitOptions& options) {
  auto path = [](const simulation::PlanePath& p) {
    std::vector<double> x, y;
    for (const Eigen::Vector2d& point : p.position_m) {
      x.push_back(point.x());
      y.push_back(point.y());
    }
    return nlohmann::json{{"t", p.t_s}, {"x", x}, {"y", y}};
  };
  auto pursuer = [&](const simulation::PlanePath& p, const simulation::PathAgreement& a) {
    nlohmann::json body = path(p);
    body["mean_distance"] = a.mean_distance_m;
    body["max_distance"] = a.max_distance_m;
    body["frechet_distance"] = a.frechet_distance_m;
    return body;
  };
  auto closer = [](double classical, double camouflage) {
    return classical <= camouflage ? "classical_pursuit" : "motion_camouflage";
  };
  return {{"chi", options.chi_per_s},
          {"s_bar", path(analysis.s_bar)},
          {"target", path(analysis.target)},
          {"speed", analysis.speed_m_per_s},
          {"initial_heading", analysis.initial_heading_rad},
          {"classical_pursuit", pursuer(analysis.classical_pursuit, analysis.classical_agreement)},
          {"motion_camouflage", pursuer(analysis.motion_camouflage, analysis.camouflage_agreement)},
          {"closer_at_equal_times",
           closer(analysis.classical_agreement.mean_distance_m, analysis.camouflage_agreement.mean_distance_m)},
          {"closer_by_frechet",
           closer(analysis.classical_agreement.frechet_distance_m, analysis.camouflage_agreement.frechet_distance_m)}};
}

void RecordSkipped(nlohmann::json& body, const std::string& stage, const std::string& analysis,
                   const std::string& reason) {
  if (!body.contains("skipped")) body["skipped"] = nlohmann::json::array();
  body["skipped"].push_back({{"analysis", analysis}, {"reason", reason}});
  log::Warning("{}: {} skipped: {}", stage, analysis, reason);
}

StageBody SimulationBody(const Scenario& scenario, const simulation::SimulationOptions& options,
                         const simulation::SimulationResult& result) {
  StageBody stage_body;
  stage_body.arm = ArmFrames::Of(result.trajectory);
  nlohmann::json& body = stage_body.fields;
  body["s"] = result.trajectory.s_m;
  body["skipped"] = nlohmann::json::array();
  const BendTrack bend = TrackBend(result.trajectory);
  body["bend"] = io::BendToJson(bend);
  if (bend.skipped) RecordSkipped(body, "simulation", "bend", bend.reason);
  if (scenario.target && scenario.target->AtInfinity()) {
    // The direction the law steers toward (eq. 13), in every frame like a point target's position.
    const Eigen::Vector2d direction = Eigen::Vector2d(1.0, *scenario.target->at_infinity_slope).normalized();
    stage_body.frame_members.push_back({"target_direction", [direction](std::size_t, int digits, std::string& out) {
                                          out += '[';
                                          io::AppendJsonNumber(direction.x(), digits, out);
                                          out += ',';
                                          io::AppendJsonNumber(direction.y(), digits, out);
                                          out += ']';
                                        }});
  }
  if (scenario.target && !scenario.target->AtInfinity()) {
    // The authors' "bend velocity": the material speed of the point at s_bar.
    std::vector<double> s_bar;
    for (const ArmFrame& frame : result.trajectory.frames) s_bar.push_back(frame.s_bar_m);
    const PointSpeedSeries at_s_bar = MaterialSpeedAt(result.trajectory, s_bar);
    nlohmann::json& series = body["bend"]["s_bar_speed"];
    series = {{"t", at_s_bar.t_s}, {"s", at_s_bar.s_m}, {"speed", at_s_bar.speed_m_per_s}};
    if (at_s_bar.reason.empty()) {
      series["speed_filtered"] = at_s_bar.speed_filtered_m_per_s;
    } else {
      series["speed_filtered"] = nullptr;  // the frame rate is too low for the filter
      series["reason"] = at_s_bar.reason;
      RecordSkipped(body, "simulation", "bend.s_bar_speed.speed_filtered", at_s_bar.reason);
    }
  }
  body["summary"] = SummaryToJson(scenario, result);
  body["scenario"] = io::ScenarioToJson(scenario);
  body["solver"] = SolverToJson(options);
  const simulation::SimulationSummary& summary = result.summary;
  body["stage"] = io::StageToJson({"simulate",
                                   !summary.diverged,
                                   summary.BriefReport(),
                                   summary.wall_seconds,
                                   {{"steps", static_cast<double>(summary.steps)},
                                    {"simulated seconds", summary.simulated_s},
                                    {"final s_bar [m]", summary.final_s_bar_m}}});
  return stage_body;
}

nlohmann::json EquilibriumBody(const Scenario& scenario, const simulation::EquilibriumSolution& solution) {
  nlohmann::json body = {
      {"s", solution.s_m},
      {"x", solution.x_m},
      {"y", solution.y_m},
      {"theta", solution.theta_rad},
      {"kappa", solution.kappa_per_m},
      {"s_bar", solution.s_bar_m},
      {"distance_to_target",
       solution.distance_to_target_m ? nlohmann::json(*solution.distance_to_target_m) : nlohmann::json(nullptr)},
      {"tip_alignment", NumberOrNull(solution.tip_alignment)},
      {"s_bar_roots", solution.s_bar_roots_m},
      {"indicator", solution.sharp_indicator ? "sharp" : "smooth"},
      {"integration_steps", solution.integration_steps},
      {"obstacles_ignored", solution.obstacles_ignored},
      {"target_moving", solution.target_moving},
      {"message", solution.message},
      {"scenario", io::ScenarioToJson(scenario)}};
  if (solution.closed_form) {
    body["theta_closed_form"] = solution.closed_form->theta_rad;
    body["closed_form_max_error"] = solution.closed_form->max_error_rad;
  }
  return body;
}

void WriteStageOutput(const std::filesystem::path& path, const std::string& kind, StageBody body,
                      const std::vector<io::InputRecord>& inputs) {
  // A simulation is accurate to its local error tolerance (1e-6 m by
  // default) on arms of decimetres: 9 significant digits (1e-10 m there)
  // carry all of it; the shortest exact form takes up to 17.
  const int digits = kind == "simulation" ? 9 : 0;
  io::WriteTables(path, body.fields, digits, body.arm ? &*body.arm : nullptr, body.frame_index,
                  body.track ? &*body.track : nullptr);
  std::vector<io::JsonText> texts;
  if (body.track) texts.push_back({"frames", [&](io::TextSink& out) { io::WriteTrackFramesJson(*body.track, out); }});
  if (body.arm) {
    texts.push_back(
        {"frames", [&](io::TextSink& out) { io::WriteFramesJson(body.arm->frames, digits, body.frame_members, out); }});
  }
  io::WriteJsonOutput(path, kind, std::move(body.fields), inputs, digits, texts);
}

}  // namespace octoarm::app
