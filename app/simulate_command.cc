// `octoarm simulate SCENARIO.json`: the planar arm under the sensory feedback
// law (simulation/), written as simulation.json with its bend track.

#include <cstdio>
#include <filesystem>

#include "app/cli.h"
#include "app/commands.h"
#include "app/scenario_file.h"
#include "app/session_simulation.h"
#include "app/simulation_run.h"
#include "app/stage_files.h"
#include "core/error.h"
#include "core/io/output_writer.h"
#include "core/io/scenario_io.h"
#include "core/io/session_io.h"

namespace octoarm::app {

int SimulateMain(int argc, char** argv) {
  CLI::App app("Simulate the arm under the sensory feedback law; writes simulation.json into --out.",
               "octoarm simulate");
  CommonOptions common;
  std::string scenario_path;
  std::vector<std::string> overrides;
  std::string session_folder;
  CLI::Option* scenario_option = app.add_option("scenario", scenario_path, "scenario file (octoarm.scenario/1)");
  app.add_option("--session", session_folder,
                 "simulate the scenario a session's `simulation` field names, as `run` does for that session "
                 "(its simulation.json records the resolved scenario, so compare and run reuse it)")
      ->excludes(scenario_option);
  AddOverrideOption(app, overrides);
  SetUpCommand(app, common,
               "octoarm simulate data/scenarios/bend_formation.json --set control.mu_tilde=40 --out runs/bend\n"
               "  octoarm simulate --session data/sessions/clean --out runs/clean");
  return RunCommand(app, common, argc, argv, [&] {
    if (!session_folder.empty()) {
      const Session session = io::LoadSession(session_folder);
      if (session.simulation && std::filesystem::is_directory(*session.simulation)) {
        throw InputError((std::filesystem::path(session.folder) / "session.json").string() + ": simulation",
                         "names a simulation folder (" + *session.simulation + "), not a scenario to simulate");
      }
      const std::filesystem::path out =
          EnsureSessionSimulation(session, common.out, ParseOverrides(overrides), common.quiet, Reuse::kNever,
                                  session.fps ? std::optional(1 / *session.fps) : std::nullopt);
      std::printf("%s\n", out.string().c_str());
      return kExitSuccess;
    }
    if (scenario_path.empty()) {
      std::fprintf(stderr, "error: a scenario file or --session SESSION is required\n");
      return kExitUsage;
    }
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
