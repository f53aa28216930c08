// `octoarm equilibrium SCENARIO.json`: the static closed loop of the paper
// (eqs. 10-11) solved directly by shooting, no dynamics; with --sweep, over
// the values of one field (Proposition 1: the distance to a target in reach,
// the tip's misalignment with one out of reach), a few points confirmed by
// dynamic runs, as equilibrium.json, sweep.csv and sweep.html.

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "app/cli.h"
#include "app/commands.h"
#include "app/scenario_file.h"
#include "app/stage_files.h"
#include "compare/report.h"
#include "core/error.h"
#include "core/io/output_writer.h"
#include "core/io/scenario_io.h"
#include "core/log/logging.h"
#include "simulation/equilibrium.h"
#include "simulation/simulation.h"

namespace octoarm::app {
namespace {

// "field=v1,v2,...": the field's path and its values.
struct Sweep {
  std::string field;
  std::vector<double> values;
};
Sweep ParseSweep(const std::string& text) {
  const std::size_t equals = text.find('=');
  if (equals == std::string::npos || equals == 0) throw InputError("--sweep " + text, "expected field.path=v1,v2,...");
  Sweep sweep;
  sweep.field = io::NormalisePath(text.substr(0, equals), text);
  std::size_t begin = equals + 1;
  while (begin <= text.size()) {
    const std::size_t end = std::min(text.find(',', begin), text.size());
    const std::string item = text.substr(begin, end - begin);
    std::size_t used = 0;
    double value = 0;
    try {
      value = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (item.empty() || used != item.size() || !std::isfinite(value)) {
      throw InputError("--sweep " + sweep.field, "not a number: '" + item + "'");
    }
    sweep.values.push_back(value);
    begin = end + 1;
  }
  return sweep;
}

// 1 - cos(alpha(L)) of a frame: the tip's tangent against the direction to
// the target (a point, or at infinity).
double TipMisalignment(const Scenario& scenario, const ArmFrame& frame) {
  const double theta = frame.theta_rad.back();
  const Eigen::Vector2d tangent(std::cos(theta), std::sin(theta));
  const TargetParameters& target = *scenario.target;
  const Eigen::Vector2d direction =
      target.AtInfinity()
          ? Eigen::Vector2d(1.0, *target.at_infinity_slope).normalized()
          : (target.PositionAt(frame.t_s) - Eigen::Vector2d(frame.x_m.back(), frame.y_m.back())).normalized();
  return 1 - tangent.dot(direction);
}

std::optional<double> Optional(const nlohmann::json& value) {
  return value.is_number() ? std::optional(value.get<double>()) : std::nullopt;
}

}  // namespace

namespace {

int SweepMain(const std::string& scenario_path, const std::vector<io::Override>& overrides, const Sweep& sweep,
              bool sharp, int confirm, double confirm_duration_s, const std::string& out_dir) {
  simulation::EquilibriumOptions options;
  options.sharp_indicator = sharp;
  // The points confirmed dynamically: first, last and evenly between.
  std::vector<bool> confirmed(sweep.values.size(), false);
  const int n = static_cast<int>(sweep.values.size());
  for (int k = 0; k < std::min(confirm, n); ++k) {
    confirmed[static_cast<std::size_t>(confirm == 1 ? 0 : std::lround(k * (n - 1.0) / (confirm - 1)))] = true;
  }
  nlohmann::json points = nlohmann::json::array();
  Scenario first;
  for (std::size_t i = 0; i < sweep.values.size(); ++i) {
    std::vector<io::Override> with_value = overrides;
    with_value.push_back({sweep.field, sweep.values[i]});
    const Scenario scenario = LoadScenarioFile(scenario_path, with_value).scenario;
    if (!scenario.target) throw InputError(scenario_path, "target: a sweep of Proposition 1 needs a target");
    if (i == 0) first = scenario;
    const simulation::EquilibriumSolution solution = simulation::SolveEquilibrium(scenario, options);
    const bool at_infinity = scenario.target->AtInfinity();
    const bool in_reach = !at_infinity && scenario.target->position_m.norm() <= scenario.rod.length_m;
    nlohmann::json point = {
        {sweep.field, sweep.values[i]},
        {"converged", solution.converged},
        {"in_reach", in_reach},
        {"s_bar", solution.converged ? nlohmann::json(solution.s_bar_m) : nlohmann::json()},
        {"distance_to_target", solution.converged && solution.distance_to_target_m
                                   ? nlohmann::json(*solution.distance_to_target_m)
                                   : nlohmann::json()},
        {"tip_misalignment", solution.converged && solution.tip_alignment ? nlohmann::json(1 - *solution.tip_alignment)
                                                                          : nlohmann::json()}};
    if (!solution.converged) point["message"] = solution.message;
    if (solution.closed_form) point["closed_form_max_error"] = solution.closed_form->max_error_rad;
    if (confirmed[i]) {
      Scenario dynamic = scenario;
      dynamic.time.duration_s = confirm_duration_s;
      dynamic.time.output_interval_s = std::min(dynamic.time.output_interval_s, confirm_duration_s);
      const simulation::SimulationResult run = simulation::Simulate(dynamic);
      if (run.summary.diverged) {
        point["dynamic"] = {{"t", run.summary.diverged_at_s}, {"diverged", true}};
      } else {
        const ArmFrame& last = run.trajectory.frames.back();
        point["dynamic"] = {{"t", last.t_s},
                            {"diverged", false},
                            {"distance_to_target", run.summary.final_distance_to_target_m
                                                       ? nlohmann::json(*run.summary.final_distance_to_target_m)
                                                       : nlohmann::json()},
                            {"tip_misalignment", TipMisalignment(dynamic, last)}};
      }
    }
    log::Info("equilibrium {} = {}: {}", sweep.field, sweep.values[i],
              solution.converged ? fmt::format("s_bar {:.4f} m", solution.s_bar_m) : solution.message);
    points.push_back(point);
  }

  // The file, the table and the plot.
  const std::filesystem::path out(out_dir);
  io::WriteJsonOutput(out / "equilibrium.json", "equilibrium",
                      {{"sweep", {{"field", sweep.field}, {"points", points}}},
                       {"indicator", sharp ? "sharp" : "smooth"},
                       {"scenario", io::ScenarioToJson(first)}},
                      {io::DescribeInput(scenario_path)});
  compare::TablePage page;
  page.title = "Proposition 1: " + first.name + " over " + sweep.field;
  page.note =
      "The static closed loop (eqs. 10-11) at each value; the distance |rho(s_bar)| to a target in reach "
      "and 1 - cos alpha(L) of the tip against the line of sight. The dynamic columns are the state after "
      "the confirming runs (--confirm-duration).";
  page.x_label = sweep.field;
  page.y_label = "distance to target (m), 1 - cos alpha(L)";
  page.columns = {sweep.field,
                  "s_bar (m)",
                  "distance to target (m)",
                  "1 - cos alpha(L)",
                  "dynamic: distance (m)",
                  "dynamic: 1 - cos alpha(L)"};
  compare::PlotSeries distance{"distance to target", "#1f6fb4", "", {}, {}};
  compare::PlotSeries misalignment{"1 - cos alpha(L)", "#d2552a", "", {}, {}};
  compare::PlotSeries dynamic_distance{"dynamic distance", "#1f6fb4", "4 3", {}, {}};
  compare::PlotSeries dynamic_misalignment{"dynamic 1 - cos alpha(L)", "#d2552a", "4 3", {}, {}};
  std::string csv = sweep.field +
                    ",converged,s_bar,distance_to_target,tip_misalignment,dynamic_distance_to_target,"
                    "dynamic_tip_misalignment\n";
  auto cell = [](const std::optional<double>& v) { return v ? fmt::format("{:.9g}", *v) : std::string(); };
  for (const nlohmann::json& point : points) {
    const double x = point[sweep.field].get<double>();
    const std::optional<double> d = Optional(point["distance_to_target"]), m = Optional(point["tip_misalignment"]);
    std::optional<double> dd, dm;
    if (point.contains("dynamic") && !point["dynamic"]["diverged"].get<bool>()) {
      dd = Optional(point["dynamic"]["distance_to_target"]);
      dm = Optional(point["dynamic"]["tip_misalignment"]);
    }
    if (d) distance.x.push_back(x), distance.y.push_back(*d);
    if (m) misalignment.x.push_back(x), misalignment.y.push_back(*m);
    if (dd) dynamic_distance.x.push_back(x), dynamic_distance.y.push_back(*dd);
    if (dm) dynamic_misalignment.x.push_back(x), dynamic_misalignment.y.push_back(*dm);
    page.rows.push_back({x, Optional(point["s_bar"]), d, m, dd, dm});
    csv += fmt::format("{:.9g},{},{},{},{},{},{}\n", x, point["converged"].get<bool>() ? 1 : 0,
                       cell(Optional(point["s_bar"])), cell(d), cell(m), cell(dd), cell(dm));
  }
  page.series = {distance, misalignment, dynamic_distance, dynamic_misalignment};
  io::WriteFileAtomic(out / "sweep.csv", csv);
  io::WriteFileAtomic(out / "sweep.html", compare::RenderTablePageHtml(page));
  std::printf("%s\n", (out / "equilibrium.json").string().c_str());
  return kExitSuccess;
}

}  // namespace

int EquilibriumMain(int argc, char** argv) {
  CLI::App app("Solve the static equilibrium of the closed loop (eqs. 10-11); writes equilibrium.json into --out.",
               "octoarm equilibrium");
  CommonOptions common;
  std::string scenario_path;
  std::vector<std::string> overrides;
  bool sharp = false;
  std::string sweep_text;
  int confirm = 3;
  double confirm_duration_s = 20;
  app.add_option("scenario", scenario_path, "scenario file (octoarm.scenario/1)")->required();
  AddOverrideOption(app, overrides);
  app.add_flag("--sharp", sharp, "use the sharp indicator 1{s <= s_bar} instead of the smooth one");
  app.add_option("--sweep", sweep_text,
                 "solve for each value of one numeric field, e.g. --sweep control.mu_tilde=5,10,20,40 (writes "
                 "sweep.csv and sweep.html too)");
  app.add_option("--confirm", confirm, "sweep points confirmed by a dynamic run (first, last and between)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--confirm-duration", confirm_duration_s, "simulated time of each confirming run [s]")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  SetUpCommand(app, common,
               "octoarm equilibrium data/scenarios/target_at_infinity.json --out runs/eq\n"
               "  octoarm equilibrium data/scenarios/bend_formation.json --sweep control.mu_tilde=5,10,15,20,25 "
               "--out runs/prop1");
  return RunCommand(app, common, argc, argv, [&] {
    if (!sweep_text.empty()) {
      return SweepMain(scenario_path, ParseOverrides(overrides), ParseSweep(sweep_text), sharp, confirm,
                       confirm_duration_s, common.out);
    }
    const Scenario scenario = LoadScenarioFile(scenario_path, ParseOverrides(overrides)).scenario;
    simulation::EquilibriumOptions options;
    options.sharp_indicator = sharp;
    const simulation::EquilibriumSolution solution = simulation::SolveEquilibrium(scenario, options);
    if (!solution.converged) {
      std::fprintf(stderr, "error: %s: no self-consistent equilibrium found (%s)\n", scenario_path.c_str(),
                   solution.message.c_str());
      return kExitFailure;
    }
    log::Info("equilibrium {}: s_bar = {:.4f} m, {} root(s)", scenario.name, solution.s_bar_m,
              solution.s_bar_roots_m.size());
    const auto out = std::filesystem::path(common.out) / "equilibrium.json";
    io::WriteJsonOutput(out, "equilibrium", EquilibriumBody(scenario, solution), {io::DescribeInput(scenario_path)});
    std::printf("%s\n", out.string().c_str());
    return kExitSuccess;
  });
}

}  // namespace octoarm::app
