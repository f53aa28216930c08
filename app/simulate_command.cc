// `octoarm simulate SCENARIO.json`: the planar arm under the sensory feedback
// law (simulation/), written as simulation.json with its bend track.

#include <cstdio>
#include <filesystem>

#include "app/cli.h"
#include "app/commands.h"
#include "app/scenario_file.h"
#include "app/simulation_run.h"
#include "app/stage_files.h"
#include "core/io/output_writer.h"
#include "core/io/scenario_io.h"

namespace octoarm::app {

int SimulateMain(int argc, char** argv) {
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
    const Scenario scenario = LoadScenarioFile(scenario_path, ParseOverrides(overrides)).scenario;
    const SimulationRun run = RunSimulation(scenario, common.quiet);
    if (run.result.summary.diverged) return ReportDivergence(run.result.summary, "no simulation.json was written");
    const auto out = std::filesystem::path(common.out) / "simulation.json";
    WriteStageOutput(out, "simulation", SimulationBody(scenario, run.options, run.result),
                     {io::DescribeInput(scenario_path)});
    std::printf("%s\n", out.string().c_str());
    return kExitSuccess;
  });
}

}  // namespace octoarm::app
