// `octoarm stability SCENARIO.json`: the closed loop linearised about its
// equilibrium (simulation/stability.h), over up to two swept fields; where
// the leading eigenvalue crosses the axis along the first field, found by
// bisection, each side confirmed by a dynamic run; stability.json,
// stability.csv and stability.html.

#include <fmt/format.h>

#include <cstdio>
#include <filesystem>

#include "app/analyses.h"
#include "app/cli.h"
#include "app/commands.h"
#include "app/scenario_file.h"
#include "compare/report.h"
#include "core/error.h"
#include "core/io/output_writer.h"
#include "core/io/scenario_io.h"
#include "core/log/logging.h"
#include "simulation/stability.h"

namespace octoarm::app {
namespace {

// The leading eigenvalues written per point.
constexpr int kWrittenEigenvalues = 8;

nlohmann::json Complex(std::complex<double> z) { return {{"re", z.real()}, {"im", z.imag()}}; }

std::string ValueText(const nlohmann::json& value) {
  return value.is_string() ? value.get<std::string>() : FormatNumber(value.get<double>());
}

// One grid point: its swept values, the analysis, a dynamic check if run.
struct Point {
  std::vector<nlohmann::json> values;  // one per swept field.
  simulation::StabilityAnalysis analysis;
  std::optional<simulation::DynamicCheck> dynamic;
  Scenario scenario;
};

nlohmann::json PointJson(const std::vector<SweepAxis>& axes, const Point& p) {
  nlohmann::json row = nlohmann::json::object();
  for (std::size_t a = 0; a < axes.size(); ++a) row[axes[a].field] = p.values[a];
  const simulation::StabilityAnalysis& a = p.analysis;
  row["converged"] = a.converged;
  if (!a.converged) {
    row["message"] = a.message;
    return row;
  }
  const simulation::StabilityMode& lead = a.Leading();
  row["stable"] = a.Stable();
  row["leading_eigenvalue"] = Complex(lead.eigenvalue);
  row["frequency_hz"] = lead.FrequencyHz();
  row["damping_ratio"] = lead.DampingRatio();
  row["s_bar"] = a.s_bar_m;
  row["equilibrium_residual"] = a.residual_rad_per_s2;
  row["newton_iterations"] = a.newton_iterations;
  nlohmann::json eigenvalues = nlohmann::json::array(), modes = nlohmann::json::array();
  for (std::size_t k = 0; k < a.modes.size() && k < kWrittenEigenvalues; ++k) {
    eigenvalues.push_back(Complex(a.modes[k].eigenvalue));
    if (a.modes[k].theta.size() == 0) continue;
    std::vector<double> re(a.modes[k].theta.size()), im(re.size());
    for (std::size_t j = 0; j < re.size(); ++j) re[j] = a.modes[k].theta[j].real(), im[j] = a.modes[k].theta[j].imag();
    modes.push_back({{"eigenvalue", Complex(a.modes[k].eigenvalue)},
                     {"frequency_hz", a.modes[k].FrequencyHz()},
                     {"theta_re", re},
                     {"theta_im", im}});
  }
  row["eigenvalues"] = eigenvalues;
  row["modes"] = modes;
  if (p.dynamic) {
    const simulation::DynamicCheck& d = *p.dynamic;
    row["dynamic"] = {{"duration", d.duration_s},
                      {"perturbation", d.perturbation_rad},
                      {"window", d.window_s},
                      {"early_amplitude", d.early_amplitude_m},
                      {"late_amplitude", d.late_amplitude_m},
                      {"growth_rate", d.growth_rate_per_s},
                      {"diverged", d.diverged},
                      {"grows", d.Grows()},
                      {"agrees", d.Grows() != a.Stable()}};
  }
  return row;
}

}  // namespace

compare::TablePage RunStabilityMap(const std::string& scenario_path, const std::vector<io::Override>& overrides,
                                   const std::vector<SweepAxis>& axes, const StabilityRunOptions& run,
                                   const std::string& out_dir) {
  const double boundary_tolerance = run.boundary_tolerance, confirm_duration_s = run.confirm_duration_s,
               perturbation_rad = run.perturbation_rad;
  if (axes.size() > 2)
    throw InputError("--sweep", "at most two fields (a line or a grid), got " + std::to_string(axes.size()));
  // Each point is an eigenproblem and its dynamic runs: as many as one --sweep may hold.
  if (axes.size() == 2 && axes[0].values.size() * axes[1].values.size() > kMaxSweepValues) {
    throw InputError("--sweep", "a grid of " + std::to_string(axes[0].values.size()) + " x " +
                                    std::to_string(axes[1].values.size()) + " points, more than the " +
                                    std::to_string(kMaxSweepValues) + " allowed");
  }
  if (!axes.empty() && !axes[0].Numeric()) {
    throw InputError("--sweep " + axes[0].field,
                     "the first swept field must be numeric (the boundary is found along it)");
  }
  simulation::StabilityOptions options;
  options.reported_modes = run.modes;
  auto scenario_at = [&](const std::vector<nlohmann::json>& values) {
    std::vector<io::Override> with_values = overrides;
    for (std::size_t a = 0; a < axes.size(); ++a) with_values.push_back({axes[a].field, values[a]});
    Scenario scenario = LoadScenarioFile(scenario_path, with_values).scenario;
    simulation::RequireEquilibrium(scenario, scenario_path);
    return scenario;
  };
  auto describe = [&](const std::vector<nlohmann::json>& values) {
    std::string text;
    for (std::size_t a = 0; a < axes.size(); ++a)
      text += (a ? ", " : "") + axes[a].field + " = " + ValueText(values[a]);
    return text.empty() ? std::string("scenario") : text;
  };

  // The grid: lines along the first field, one per value of the second.
  const std::size_t n_first = axes.empty() ? 1 : axes[0].values.size();
  const std::size_t n_second = axes.size() < 2 ? 1 : axes[1].values.size();
  std::vector<std::vector<Point>> lines(n_second);
  for (std::size_t l = 0; l < n_second; ++l) {
    for (std::size_t i = 0; i < n_first; ++i) {
      Point p;
      if (!axes.empty()) p.values.push_back(axes[0].values[i]);
      if (axes.size() > 1) p.values.push_back(axes[1].values[l]);
      p.scenario = scenario_at(p.values);
      p.analysis = simulation::AnalyseStability(p.scenario, options);
      if (p.analysis.converged) {
        const auto& lead = p.analysis.Leading();
        log::Info("stability {}: leading eigenvalue {:.4g} {:+.4g}i, {} ({:.3f} Hz)", describe(p.values),
                  lead.eigenvalue.real(), lead.eigenvalue.imag(), p.analysis.Stable() ? "stable" : "unstable",
                  lead.FrequencyHz());
      } else {
        log::Warning("stability {}: {}", describe(p.values), p.analysis.message);
      }
      lines[l].push_back(std::move(p));
    }
  }

  // Boundaries along the first field, and the points that confirm them.
  nlohmann::json boundaries = nlohmann::json::array();
  std::vector<std::vector<bool>> confirm(n_second, std::vector<bool>(n_first, false));
  for (std::size_t l = 0; l < n_second; ++l) {
    bool found = false;
    for (std::size_t i = 0; i + 1 < n_first; ++i) {
      const Point &a = lines[l][i], &b = lines[l][i + 1];
      if (!a.analysis.converged || !b.analysis.converged || a.analysis.Stable() == b.analysis.Stable()) continue;
      found = true;
      confirm[l][i] = confirm[l][i + 1] = true;
      const double stable = a.analysis.Stable() ? axes[0].Number(i) : axes[0].Number(i + 1);
      const double unstable = a.analysis.Stable() ? axes[0].Number(i + 1) : axes[0].Number(i);
      const double tolerance = boundary_tolerance > 0 ? boundary_tolerance : 0.01 * std::abs(unstable - stable);
      const simulation::StabilityBoundary boundary = simulation::BisectStabilityBoundary(
          [&](double value) {
            std::vector<nlohmann::json> values = a.values;
            values[0] = value;
            return simulation::AnalyseStability(scenario_at(values), options);
          },
          stable, unstable, tolerance);
      nlohmann::json row = nlohmann::json::object();
      if (axes.size() > 1) row[axes[1].field] = axes[1].values[l];
      row[axes[0].field] = boundary.value;
      row["tolerance"] = tolerance;
      row["kind"] = boundary.mode.eigenvalue.imag() > 0 ? "flutter" : "divergence";
      row["leading_eigenvalue"] = Complex(boundary.mode.eigenvalue);
      row["frequency_hz"] = boundary.mode.FrequencyHz();
      row["unstable_side"] = unstable > stable ? "above" : "below";
      log::Info("stability boundary{}: {} = {:.4g} ({}, {:.3f} Hz)",
                axes.size() > 1 ? " at " + axes[1].field + " = " + ValueText(axes[1].values[l]) : "", axes[0].field,
                boundary.value, row["kind"].get<std::string>(), boundary.mode.FrequencyHz());
      boundaries.push_back(row);
    }
    if (!found && !lines[l].empty()) confirm[l].back() = true;
  }
  int disagreements = 0;
  if (confirm_duration_s > 0) {
    for (std::size_t l = 0; l < n_second; ++l) {
      for (std::size_t i = 0; i < n_first; ++i) {
        Point& p = lines[l][i];
        if (!confirm[l][i] || !p.analysis.converged) continue;
        p.dynamic = simulation::CheckDynamically(p.scenario, p.analysis, confirm_duration_s, perturbation_rad);
        const bool agrees = p.dynamic->Grows() != p.analysis.Stable();
        if (!agrees) ++disagreements;
        log::Info("stability {}: dynamic run {} ({:.3g} -> {:.3g} m, {:+.3f} 1/s){}", describe(p.values),
                  p.dynamic->Grows() ? "grows" : "decays", p.dynamic->early_amplitude_m, p.dynamic->late_amplitude_m,
                  p.dynamic->growth_rate_per_s, agrees ? "" : ": disagrees with the linearisation");
      }
    }
  }
  if (disagreements > 0) log::Warning("stability: {} dynamic run(s) disagree with the linearisation", disagreements);

  // stability.json, stability.csv, stability.html.
  nlohmann::json points = nlohmann::json::array();
  for (const auto& line : lines)
    for (const Point& p : line) points.push_back(PointJson(axes, p));
  nlohmann::json fields = nlohmann::json::array();
  for (const SweepAxis& axis : axes) fields.push_back(axis.field);
  const std::filesystem::path out(out_dir);
  const Scenario& first = lines.front().front().scenario;
  io::WriteJsonOutput(out / "stability.json", "stability",
                      {{"fields", fields},
                       {"points", points},
                       {"boundary", boundaries},
                       {"obstacles_ignored", !first.obstacles.empty()},
                       {"method",
                        "eigenvalues of the reduced equations of motion linearised by central differences about the "
                        "discrete equilibrium (Newton from the continuous one); dynamic runs from the equilibrium "
                        "perturbed along the leading mode"},
                       {"scenario", io::ScenarioToJson(first)}},
                      {io::DescribeInput(scenario_path)});

  std::string csv;
  for (const SweepAxis& axis : axes) csv += axis.field + ",";
  csv += "converged,stable,leading_re,leading_im,frequency_hz,s_bar,dynamic_growth_rate\n";
  compare::TablePage page;
  page.title = "Linear stability: " + first.name + (axes.empty() ? "" : " over " + axes[0].field);
  page.note =
      "The leading eigenvalue of the closed loop linearised about its equilibrium (reduced coordinates, the "
      "simulator's own right-hand side). Re > 0: the equilibrium is unstable (flutter when the crossing pair is "
      "complex). Boundaries: " +
      std::to_string(boundaries.size()) + ".";
  for (const nlohmann::json& b : boundaries) {
    page.note += " " + (axes.size() > 1 ? axes[1].field + " = " + ValueText(b[axes[1].field]) + ": " : "") +
                 axes[0].field + " = " + fmt::format("{:.4g}", b[axes[0].field].get<double>()) + " (" +
                 b["kind"].get<std::string>() + ", " + fmt::format("{:.3f}", b["frequency_hz"].get<double>()) + " Hz).";
  }
  page.x_label = axes.empty() ? "point" : axes[0].field;
  page.y_label = "Re of the leading eigenvalue (1/s)";
  page.columns = {};
  for (const SweepAxis& axis : axes) page.columns.push_back(axis.field);
  for (const char* c :
       {"stable", "Re lambda (1/s)", "Im lambda (1/s)", "frequency (Hz)", "s_bar (m)", "dynamic growth rate (1/s)"})
    page.columns.push_back(c);
  static const char* kColours[] = {"#1f6fb4", "#d2552a", "#2a9d4a", "#8e44ad", "#b8860b", "#555555"};
  compare::PlotSeries zero{"Re = 0", "#999999", "2 3", {}, {}};
  std::vector<compare::PlotSeries> frequency;
  for (std::size_t l = 0; l < n_second; ++l) {
    // The field's last name keeps the legend short: "damping_model = paper".
    const std::string label =
        axes.size() > 1 ? axes[1].field.substr(axes[1].field.rfind('.') + 1) + " = " + ValueText(axes[1].values[l])
                        : "leading";
    compare::PlotSeries re{label, kColours[l % 6], "", {}, {}}, hz{label, kColours[l % 6], "", {}, {}};
    for (std::size_t i = 0; i < n_first; ++i) {
      const Point& p = lines[l][i];
      const double x = axes.empty() ? 0.0 : axes[0].Number(i);
      std::vector<std::optional<double>> cells;
      for (std::size_t a = 0; a < axes.size(); ++a) {
        cells.push_back(p.values[a].is_number() ? std::optional(p.values[a].get<double>()) : std::nullopt);
        csv += ValueText(p.values[a]) + ",";
      }
      if (!p.analysis.converged) {
        page.rows.push_back(cells);
        csv += "0,,,,,,\n";
        continue;
      }
      const auto& lead = p.analysis.Leading();
      re.x.push_back(x), re.y.push_back(lead.eigenvalue.real());
      hz.x.push_back(x), hz.y.push_back(lead.FrequencyHz());
      zero.x.push_back(x), zero.y.push_back(0.0);
      const std::optional<double> growth = p.dynamic ? std::optional(p.dynamic->growth_rate_per_s) : std::nullopt;
      for (std::optional<double> v : {std::optional<double>(p.analysis.Stable() ? 1 : 0),
                                      std::optional(lead.eigenvalue.real()), std::optional(lead.eigenvalue.imag()),
                                      std::optional(lead.FrequencyHz()), std::optional(p.analysis.s_bar_m), growth})
        cells.push_back(v);
      page.rows.push_back(cells);
      csv += fmt::format("1,{},{:.9g},{:.9g},{:.9g},{:.9g},{}\n", p.analysis.Stable() ? 1 : 0, lead.eigenvalue.real(),
                         lead.eigenvalue.imag(), lead.FrequencyHz(), p.analysis.s_bar_m,
                         growth ? fmt::format("{:.9g}", *growth) : "");
    }
    page.series.push_back(re);
    frequency.push_back(hz);
  }
  page.series.push_back(zero);
  page.more_plots.push_back(
      compare::LinePlot("Frequency of the leading mode", page.x_label, "frequency (Hz)", frequency));
  io::WriteFileAtomic(out / "stability.csv", csv);
  io::WriteFileAtomic(out / "stability.html", compare::RenderTablePageHtml(page));
  return page;
}

int StabilityMain(int argc, char** argv) {
  CLI::App app(
      "Linearise the closed loop about its equilibrium and report the leading eigenvalues and modes; with --sweep "
      "(once for a line, twice for a grid) find where the leading eigenvalue crosses the axis along the first field "
      "and confirm each side by a dynamic run; writes stability.json, stability.csv and stability.html into --out.",
      "octoarm stability");
  CommonOptions common;
  std::string scenario_path;
  std::vector<std::string> overrides, sweeps;
  StabilityRunOptions run;
  app.add_option("scenario", scenario_path, "scenario file (octoarm.scenario/1) with a fixed clamp and target")
      ->required();
  AddOverrideOption(app, overrides);
  app.add_option("--sweep", sweeps,
                 "field=v1,v2,... or field=first:last:step; twice for a grid (the boundary is sought along the first)");
  app.add_option("--boundary-tolerance", run.boundary_tolerance,
                 "width of the bracket the boundary is bisected to, in the first field's units (default: 1/100 of "
                 "the sweep's spacing)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--confirm-duration", run.confirm_duration_s,
                 "simulated time of each confirming dynamic run [s]; 0 skips them")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--perturbation", run.perturbation_rad,
                 "largest angle of the leading mode a dynamic run starts with [rad]")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--modes", run.modes, "leading modes whose shapes are written per point")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  SetUpCommand(app, common,
               "octoarm stability data/scenarios/bend_formation.json --sweep control.mu_tilde=10:60:5 "
               "--sweep rod.damping=0.001,0.01 --out runs/stability");
  return RunCommand(app, common, argc, argv, [&] {
    std::vector<SweepAxis> axes;
    for (const std::string& text : sweeps) axes.push_back(ParseSweep(text));
    RunStabilityMap(scenario_path, ParseOverrides(overrides), axes, run, common.out);
    std::printf("%s\n", (std::filesystem::path(common.out) / "stability.json").string().c_str());
    return kExitSuccess;
  });
}

}  // namespace octoarm::app
