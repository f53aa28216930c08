// `octoarm equilibrium SCENARIO.json`: the static closed loop of the paper
// (eqs. 10-11) solved directly by shooting, no dynamics; with --sweep, over
// the values of one field (Proposition 1: the distance to a target in reach,
// the tip's misalignment with one out of reach), a few points confirmed by
// dynamic runs, as equilibrium.json, sweep.csv and sweep.html.

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>

#include "app/analyses.h"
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

}  // namespace

compare::TablePage RunEquilibriumSweep(const std::string& scenario_path, const std::vector<io::Override>& overrides,
                                       const SweepAxis& axis, bool sharp, int confirm, double confirm_duration_s,
                                       const std::string& out_dir) {
  for (const nlohmann::json& value : axis.values) {
    if (!value.is_number()) {
      // The one-number plots and sweep.csv column of an equilibrium sweep hold no vector or text.
      throw InputError("--sweep " + axis.field, "equilibrium sweeps a numeric field; not a number: '" +
                                                    (value.is_string() ? value.get<std::string>() : value.dump()) +
                                                    "'");
    }
  }
  std::vector<double> values;
  for (std::size_t i = 0; i < axis.values.size(); ++i) values.push_back(axis.Number(i));
  simulation::EquilibriumOptions options;
  options.sharp_indicator = sharp;
  // The points confirmed dynamically: first, last and evenly between.
  std::vector<bool> confirmed(values.size(), false);
  const int n = static_cast<int>(values.size());
  for (int k = 0; k < std::min(confirm, n); ++k) {
    confirmed[static_cast<std::size_t>(confirm == 1 ? 0 : std::lround(k * (n - 1.0) / (confirm - 1)))] = true;
  }
  // One sweep value: the equilibrium, and the end of its dynamic run when confirmed.
  struct Point {
    double value = 0;
    simulation::EquilibriumSolution solution;
    bool in_reach = false;
    std::optional<simulation::SimulationSummary> dynamic;
    std::optional<double> dynamic_misalignment;
    double dynamic_t_s = 0;
  };
  std::vector<Point> points;
  Scenario first;
  for (std::size_t i = 0; i < values.size(); ++i) {
    std::vector<io::Override> with_value = overrides;
    with_value.push_back({axis.field, values[i]});
    const Scenario scenario = LoadScenarioFile(scenario_path, with_value).scenario;
    if (!scenario.target) throw InputError(scenario_path, "target: a sweep of Proposition 1 needs a target");
    if (i == 0) first = scenario;
    Point point;
    point.value = values[i];
    point.solution = simulation::SolveEquilibrium(scenario, options);
    point.in_reach = !scenario.target->AtInfinity() && scenario.target->position_m.norm() <= scenario.rod.length_m;
    if (confirmed[i]) {
      Scenario dynamic = scenario;
      dynamic.time.duration_s = confirm_duration_s;
      dynamic.time.output_interval_s = std::min(dynamic.time.output_interval_s, confirm_duration_s);
      const simulation::SimulationResult run = simulation::Simulate(dynamic);
      point.dynamic = run.summary;
      point.dynamic_t_s = run.summary.diverged ? run.summary.diverged_at_s : run.trajectory.frames.back().t_s;
      if (!run.summary.diverged) point.dynamic_misalignment = TipMisalignment(dynamic, run.trajectory.frames.back());
    }
    log::Info(
        "equilibrium {} = {}: {}", axis.field, point.value,
        point.solution.converged ? fmt::format("s_bar {:.4f} m", point.solution.s_bar_m) : point.solution.message);
    points.push_back(std::move(point));
  }
  // What a point reports (unset: undefined there).
  auto distance = [](const Point& p) -> std::optional<double> {
    return p.solution.converged ? p.solution.distance_to_target_m : std::nullopt;
  };
  auto misalignment = [](const Point& p) -> std::optional<double> {
    if (!p.solution.converged || !p.solution.tip_alignment) return std::nullopt;
    return 1 - *p.solution.tip_alignment;
  };
  auto s_bar = [](const Point& p) { return p.solution.converged ? std::optional(p.solution.s_bar_m) : std::nullopt; };
  auto dynamic_distance = [](const Point& p) -> std::optional<double> {
    return p.dynamic && !p.dynamic->diverged ? p.dynamic->final_distance_to_target_m : std::nullopt;
  };
  auto json = [](const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(); };

  // The file, the table and the plot.
  nlohmann::json rows = nlohmann::json::array();
  for (const Point& p : points) {
    nlohmann::json row = {{axis.field, p.value},
                          {"converged", p.solution.converged},
                          {"in_reach", p.in_reach},
                          {"s_bar", json(s_bar(p))},
                          {"distance_to_target", json(distance(p))},
                          {"tip_misalignment", json(misalignment(p))}};
    if (!p.solution.converged) row["message"] = p.solution.message;
    if (p.solution.closed_form) row["closed_form_max_error"] = p.solution.closed_form->max_error_rad;
    if (p.dynamic) {
      row["dynamic"] = {{"t", p.dynamic_t_s}, {"diverged", p.dynamic->diverged}};
      if (!p.dynamic->diverged) {
        row["dynamic"]["distance_to_target"] = json(dynamic_distance(p));
        row["dynamic"]["tip_misalignment"] = json(p.dynamic_misalignment);
      }
    }
    rows.push_back(row);
  }
  const std::filesystem::path out(out_dir);
  io::WriteJsonOutput(out / "equilibrium.json", "equilibrium",
                      {{"sweep", {{"field", axis.field}, {"points", rows}}},
                       {"indicator", sharp ? "sharp" : "smooth"},
                       {"scenario", io::ScenarioToJson(first)}},
                      {io::DescribeInput(scenario_path)});
  compare::TablePage page;
  page.title = "Proposition 1: " + first.name + " over " + axis.field;
  page.note =
      "The static closed loop (eqs. 10-11) at each value; the distance |rho(s_bar)| to a target in reach "
      "and 1 - cos alpha(L) of the tip against the line of sight. The dynamic columns are the state after "
      "the confirming runs (--confirm-duration).";
  page.x_label = axis.field;
  page.y_label = "distance to target (m), 1 - cos alpha(L)";
  page.columns = {axis.field,
                  "s_bar (m)",
                  "distance to target (m)",
                  "1 - cos alpha(L)",
                  "dynamic: distance (m)",
                  "dynamic: 1 - cos alpha(L)"};
  using Quantity = std::function<std::optional<double>(const Point&)>;
  const std::pair<compare::PlotSeries, Quantity> plotted[] = {
      {{"distance to target", "#1f6fb4", "", {}, {}}, distance},
      {{"1 - cos alpha(L)", "#d2552a", "", {}, {}}, misalignment},
      {{"dynamic distance", "#1f6fb4", "4 3", {}, {}}, dynamic_distance},
      {{"dynamic 1 - cos alpha(L)", "#d2552a", "4 3", {}, {}}, [](const Point& p) { return p.dynamic_misalignment; }}};
  for (const auto& [series, quantity] : plotted) {
    compare::PlotSeries line = series;
    for (const Point& p : points) {
      if (const std::optional<double> v = quantity(p)) line.x.push_back(p.value), line.y.push_back(*v);
    }
    page.series.push_back(line);
  }
  std::string csv = axis.field +
                    ",converged,s_bar,distance_to_target,tip_misalignment,dynamic_distance_to_target,"
                    "dynamic_tip_misalignment\n";
  auto cell = [](const std::optional<double>& v) { return v ? fmt::format("{:.9g}", *v) : std::string(); };
  for (const Point& p : points) {
    page.rows.push_back({p.value, s_bar(p), distance(p), misalignment(p), dynamic_distance(p), p.dynamic_misalignment});
    csv +=
        fmt::format("{:.9g},{},{},{},{},{},{}\n", p.value, p.solution.converged ? 1 : 0, cell(s_bar(p)),
                    cell(distance(p)), cell(misalignment(p)), cell(dynamic_distance(p)), cell(p.dynamic_misalignment));
  }
  io::WriteFileAtomic(out / "sweep.csv", csv);
  io::WriteFileAtomic(out / "sweep.html", compare::RenderTablePageHtml(page));
  return page;
}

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
                 "solve for each value of one numeric field, e.g. --sweep control.mu_tilde=5,10,20,40 or "
                 "control.mu_tilde=5:40:5 (writes sweep.csv and sweep.html too)");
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
      RunEquilibriumSweep(scenario_path, ParseOverrides(overrides), ParseSweep(sweep_text), sharp, confirm,
                          confirm_duration_s, common.out);
      std::printf("%s\n", (std::filesystem::path(common.out) / "equilibrium.json").string().c_str());
      return kExitSuccess;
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
