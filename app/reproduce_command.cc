// `octoarm reproduce --out DIR`: every simulation figure of the paper (Fig. 3's
// static-target cases, Fig. 4a and 4b, the simulated profile of Fig. 5c, the
// target at infinity of Sec. IV-C), the Proposition 1 sweeps and the
// stability map, on one offline page (reproduce.html) with each panel's
// scenario and results in a folder beside it.

#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>

#include "app/analyses.h"
#include "app/cli.h"
#include "app/commands.h"
#include "app/embedded_file.h"
#include "app/scenario_file.h"
#include "app/simulation_run.h"
#include "app/stage_files.h"
#include "compare/compare.h"
#include "compare/figures.h"
#include "core/analysis/bend.h"
#include "core/error.h"
#include "core/io/output_writer.h"
#include "core/log/logging.h"
#include "simulation/pursuit.h"

namespace octoarm::app {
namespace {

namespace fs = std::filesystem;

// The cases every panel draws on, in the paper's order.
constexpr const char* kCases[] = {"bend_formation", "bend_propagation", "obstacle",
                                  "hole",           "moving_target",    "target_at_infinity"};

struct Case {
  std::string scenario_path;  // DIR/<case>/scenario.json
  Scenario scenario;
  ArmTrajectory trajectory;
};

std::vector<std::pair<std::string, std::string>> Links(const std::string& folder,
                                                       const std::vector<std::string>& files) {
  std::vector<std::pair<std::string, std::string>> links;
  for (const std::string& file : files) links.emplace_back(file, folder + "/" + file);
  return links;
}

compare::Panel ArmPanel(const std::string& name, const Case& c, const std::string& caption) {
  compare::ArmScene scene;
  scene.title = name;
  scene.arm = &c.trajectory;
  scene.rod = c.scenario.rod;
  scene.obstacles = c.scenario.obstacles;
  scene.target = c.scenario.target;
  scene.times_s = compare::EvenInstants(c.trajectory, 6);
  return {name,
          caption,
          {compare::ArmSnapshotsSvg(scene), compare::CurvatureSnapshotsPlot(scene)},
          Links(name, {"scenario.json", "simulation.json"})};
}

compare::PlotSeries Path(const std::string& label, const std::string& color, const std::string& dash,
                         const simulation::PlanePath& path) {
  compare::PlotSeries series{label, color, dash, {}, {}};
  for (const Eigen::Vector2d& p : path.position_m) series.x.push_back(p.x()), series.y.push_back(p.y());
  return series;
}

std::vector<std::string> PagePlots(const compare::TablePage& page) {
  std::vector<std::string> svgs = {compare::LinePlot(page.title, page.x_label, page.y_label, page.series)};
  svgs.insert(svgs.end(), page.more_plots.begin(), page.more_plots.end());
  return svgs;
}

int Reproduce(const std::string& scenarios_dir, const std::string& out_dir) {
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  const fs::path out(out_dir);

  // The scenarios, written beside their results so every panel links its own.
  std::map<std::string, std::string> texts;
  if (scenarios_dir.empty()) {
    for (const EmbeddedFile& file : PaperScenarios()) texts[std::string(file.name)] = std::string(file.text);
  } else {
    for (const char* name : kCases) {
      const fs::path source = fs::path(scenarios_dir) / (std::string(name) + ".json");
      std::ifstream in(source, std::ios::binary);
      if (!in) throw InputError(scenarios_dir, "no " + source.filename().string() + " in this folder");
      texts[name] = std::string(std::istreambuf_iterator<char>(in), {});
    }
  }
  std::map<std::string, Case> cases;
  for (const char* name : kCases) {
    Case c;
    c.scenario_path = (out / name / "scenario.json").string();
    io::WriteFileAtomic(c.scenario_path, texts.at(name));
    c.scenario = LoadScenarioFile(c.scenario_path).scenario;
    const SimulationRun run = RunSimulation(c.scenario, true);
    if (run.result.summary.diverged) {
      throw InputError(c.scenario_path,
                       "the simulation diverged at t = " + FormatNumber(run.result.summary.diverged_at_s) + " s (" +
                           run.result.summary.divergence_reason + ")");
    }
    WriteStageOutput(out / name / "simulation.json", "simulation", SimulationBody(c.scenario, run.options, run.result),
                     {io::DescribeInput(c.scenario_path)});
    c.trajectory = run.result.trajectory;
    log::Info("reproduce: {} simulated ({:.1f} s)", name, elapsed());
    cases.emplace(name, std::move(c));
  }

  compare::PanelPage page;
  page.title = "The paper's simulations, reproduced";
  page.note =
      "Wang, Halder, Gribkova, Gillette, Gazzola, Mehta (2022), A Sensory Feedback Control Law for Octopus Arm "
      "Movements: every simulated figure, recomputed by octoarm from the scenarios linked under each panel. The "
      "arm is drawn at six instants, faint to solid, with the contracting longitudinal muscle in red; curvature "
      "at the same instants beside it.";

  compare::PanelSection fig3{"Fig. 3: reaching a static target", "", {}};
  fig3.panels.push_back(ArmPanel("bend_formation", cases.at("bend_formation"),
                                 "(a) Straight arm, target in reach: a bend forms at the base and moves out."));
  fig3.panels.push_back(ArmPanel("bend_propagation", cases.at("bend_propagation"),
                                 "(a) Initial bend, target out of reach: the bend propagates to the tip."));
  fig3.panels.push_back(ArmPanel("obstacle", cases.at("obstacle"), "(b) Reaching past one obstacle."));
  fig3.panels.push_back(ArmPanel("hole", cases.at("hole"), "(b) Reaching through a hole between two obstacles."));
  page.sections.push_back(fig3);

  compare::PanelSection fig4{"Fig. 4: a moving target", "", {}};
  const Case& moving = cases.at("moving_target");
  fig4.panels.push_back(
      ArmPanel("moving_target", moving, "(a) The target (yellow) moves right to left; the arm follows it."));
  const simulation::PursuitOptions pursuit_options;
  const simulation::PursuitAnalysis pursuit = simulation::AnalysePursuit(moving.trajectory, pursuit_options);
  io::WriteJsonOutput(out / "moving_target" / "pursuit.json", "pursuit", PursuitBody(pursuit, pursuit_options),
                      {io::DescribeInput(out / "moving_target" / "simulation.json")});
  const std::vector<compare::PlotSeries> paths = {
      Path("closest point s_bar", "#d62728", "", pursuit.s_bar),
      Path("motion camouflage", "#ff9f1c", "6 4", pursuit.motion_camouflage),
      Path("classical pursuit", "#2a9d4a", "8 3 2 3", pursuit.classical_pursuit),
      Path("target", "#1f6fb4", "2 3", pursuit.target)};
  fig4.panels.push_back(
      {"pursuit",
       fmt::format("(b) The closest point's path against two unicycle pursuers at its mean speed (App. C, chi = {} "
                   "1/s). Mean distance at equal times: classical pursuit {:.1f} mm, motion camouflage {:.1f} mm; "
                   "Frechet distance {:.1f} and {:.1f} mm.",
                   pursuit_options.chi_per_s, 1e3 * pursuit.classical_agreement.mean_distance_m,
                   1e3 * pursuit.camouflage_agreement.mean_distance_m,
                   1e3 * pursuit.classical_agreement.frechet_distance_m,
                   1e3 * pursuit.camouflage_agreement.frechet_distance_m),
       {compare::LinePlot("Paths in the plane", "x (m)", "y (m)", paths, true)},
       Links("moving_target", {"pursuit.json", "simulation.json", "scenario.json"})});
  page.sections.push_back(fig4);

  compare::PanelSection fig5{"Fig. 5c: the simulated bend-speed profile", "", {}};
  const Case& propagation = cases.at("bend_propagation");
  const BendTrack bend = TrackBend(propagation.trajectory);
  compare::PlotSeries raw{"raw", "#9aa0a6", "", {}, {}};
  compare::PlotSeries filtered{"1 Hz low-pass", "#1f6fb4", "", {}, {}};
  for (std::size_t k = 0; k < bend.t_s.size(); ++k) {
    if (bend.segment[k] != bend.main_segment) continue;
    raw.x.push_back(bend.t_s[k]), raw.y.push_back(bend.material_speed_m_per_s[k]);
    filtered.x.push_back(bend.t_s[k]), filtered.y.push_back(bend.material_speed_filtered_m_per_s[k]);
  }
  std::vector<compare::PlotSeries> profile = {raw, filtered};
  std::string bell_caption = "no main bend segment: " + bend.reason;
  if (const std::optional<compare::SpeedProfile> p = compare::ExtractProfile(bend)) {
    compare::PlotSeries bell{"bell fit", "#d62728", "5 3", p->t_s, {}};
    for (double t : p->t_s) bell.y.push_back(p->bell_fit.At(t));
    profile.push_back(bell);
    bell_caption = fmt::format("peak {:.3f} m/s at {:.2f} s; bell fit R^2 = {:.3f}", p->peak_speed_m_per_s,
                               p->peak_time_s, p->bell_fit.r2);
  }
  fig5.panels.push_back({"bend_propagation profile",
                         "The speed of the material point at the bend point in the bend-propagation run, raw and "
                         "low-passed at 1 Hz as in the paper, with its bell fit: " +
                             bell_caption + ".",
                         {compare::LinePlot("Bend speed, bend propagation", "t (s)", "speed (m/s)", profile)},
                         Links("bend_propagation", {"simulation.json", "scenario.json"})});
  page.sections.push_back(fig5);

  compare::PanelSection infinity{"Sec. IV-C: a target at infinity", "", {}};
  infinity.panels.push_back(ArmPanel("target_at_infinity", cases.at("target_at_infinity"),
                                     "The arm straightens along the target's direction (1, m)."));
  page.sections.push_back(infinity);
  log::Info("reproduce: figures drawn ({:.1f} s)", elapsed());

  compare::PanelSection prop1{"Proposition 1: equilibria over the gain",
                              "The static closed loop at each gain; two points per sweep confirmed by 20-s dynamic "
                              "runs (dashed).",
                              {}};
  const struct {
    const char* folder;
    const char* scenario;
    const char* values;
    const char* caption;
  } sweeps[] = {
      {"prop1_in_reach", "bend_formation", "control.mu_tilde=5:40:5",
       "(i) Target in reach: the distance |rho(s_bar)| falls with mu_tilde."},
      {"prop1_out_of_reach", "bend_propagation", "control.mu_tilde=10:60:10",
       "(ii) Target out of reach: the tip turns onto the line of sight, 1 - cos alpha(L) falls to 0."},
  };
  for (const auto& sweep : sweeps) {
    const compare::TablePage table =
        RunEquilibriumSweep(cases.at(sweep.scenario).scenario_path, {}, ParseSweep(sweep.values), false, 2, 20.0,
                            (out / sweep.folder).string());
    prop1.panels.push_back({sweep.folder, std::string(sweep.caption) + " Scenario: " + sweep.scenario + ".",
                            PagePlots(table), Links(sweep.folder, {"equilibrium.json", "sweep.csv", "sweep.html"})});
    log::Info("reproduce: {} ({:.1f} s)", sweep.folder, elapsed());
  }
  page.sections.push_back(prop1);

  compare::PanelSection stability{
      "Linear stability: where Prop. 2 fails",
      "Bend formation linearised about its equilibrium over mu_tilde, for both damping models (zeta = 0.01): "
      "Re > 0 is flutter; each side of a boundary confirmed by a dynamic run (stability.json).",
      {}};
  const compare::TablePage map =
      RunStabilityMap(cases.at("bend_formation").scenario_path, {},
                      {ParseSweep("control.mu_tilde=10:60:5"), ParseSweep("rod.damping_model=inertia_scaled,paper")},
                      {}, (out / "stability").string());
  stability.panels.push_back({"stability", map.note, PagePlots(map),
                              Links("stability", {"stability.json", "stability.csv", "stability.html"})});
  page.sections.push_back(stability);
  log::Info("reproduce: stability map ({:.1f} s)", elapsed());

  page.provenance = {{"scenarios", scenarios_dir.empty() ? "compiled in (data/scenarios)" : scenarios_dir},
                     {"wall time", fmt::format("{:.1f} s", elapsed())}};
  const fs::path html = out / "reproduce.html";
  io::WriteFileAtomic(html, compare::RenderPanelPageHtml(page));
  std::printf("%s\n", html.string().c_str());
  return kExitSuccess;
}

}  // namespace

int ReproduceMain(int argc, char** argv) {
  CLI::App app(
      "Recompute every simulated figure of the paper (Figs. 3, 4a, 4b, 5c and Sec. IV-C), the Proposition 1 "
      "sweeps and the stability map; writes reproduce.html and one folder per panel (scenario and results) into "
      "--out.",
      "octoarm reproduce");
  CommonOptions common;
  std::string scenarios_dir;
  app.add_option("--scenarios", scenarios_dir,
                 "a folder with bend_formation.json, bend_propagation.json, obstacle.json, hole.json, "
                 "moving_target.json and target_at_infinity.json to use instead of the compiled-in cases");
  SetUpCommand(app, common, "octoarm reproduce --out runs/paper");
  return RunCommand(app, common, argc, argv, [&] { return Reproduce(scenarios_dir, common.out); });
}

}  // namespace octoarm::app
