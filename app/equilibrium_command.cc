// `octoarm equilibrium SCENARIO.json`: the static closed loop of the paper
// (eqs. 10-11) solved directly by shooting, no dynamics.

#include <cstdio>
#include <filesystem>

#include "app/cli.h"
#include "app/commands.h"
#include "app/scenario_file.h"
#include "app/stage_files.h"
#include "core/io/output_writer.h"
#include "core/io/scenario_io.h"
#include "core/log/logging.h"
#include "simulation/equilibrium.h"

namespace octoarm::app {

int EquilibriumMain(int argc, char** argv) {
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
    const auto out = std::filesystem::path(common.out) / "equilibrium.json";
    io::WriteJsonOutput(out, "equilibrium", EquilibriumBody(scenario, solution), {io::DescribeInput(scenario_path)});
    std::printf("%s\n", out.string().c_str());
    return kExitSuccess;
  });
}

}  // namespace octoarm::app
