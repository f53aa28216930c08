// `octoarm equilibrium SCENARIO.json`: the static closed loop of the paper
// (eqs. 10-11) solved directly by shooting, no dynamics.

#include <cstdio>
#include <filesystem>

#include "app/cli.h"
#include "app/scenario_file.h"
#include "app/commands.h"
#include "core/io/output_writer.h"
#include "core/io/scenario_io.h"
#include "core/log/logging.h"
#include "simulation/equilibrium.h"

namespace octoarm::app {

int RunEquilibrium(int argc, char** argv) {
  CLI::App app("Solve the static equilibrium of the closed loop (eqs. 10-11); writes equilibrium.json into --out.",
               "octoarm equilibrium");
  CommonOptions common;
  std::string scenario_path;
  std::vector<std::string> overrides;
  bool sharp = false;
  app.add_option("scenario", scenario_path, "scenario file (octoarm.scenario/1)")->required();
  AddOverrideOption(app, overrides);
  app.add_flag("--sharp", sharp, "use the sharp indicator 1{s <= s_bar} instead of the smooth one");
  SetUpCommand(app, common, "octoarm equilibrium data/scenarios/target_at_infinity.json --out runs/eq");
  return RunCommand(app, common, argc, argv, [&] {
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
    nlohmann::json body = {
        {"s", solution.s_m},
        {"x", solution.x_m},
        {"y", solution.y_m},
        {"theta", solution.theta_rad},
        {"kappa", solution.kappa_per_m},
        {"s_bar", solution.s_bar_m},
        {"distance_to_target",
         solution.distance_to_target_m ? nlohmann::json(*solution.distance_to_target_m) : nlohmann::json(nullptr)},
        {"tip_alignment", solution.tip_alignment.value_or(0.0)},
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
    const auto out = std::filesystem::path(common.out) / "equilibrium.json";
    io::WriteJsonOutput(out, "equilibrium", std::move(body), {io::DescribeInput(scenario_path)});
    std::printf("%s\n", out.string().c_str());
    return kExitSuccess;
  });
}

}  // namespace octoarm::app
