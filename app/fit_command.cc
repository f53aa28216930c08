// `octoarm fit SESSION --params a,b`: the scenario fields that make the
// simulated arm move like the video's (fit/fit.h), written as fit.json
// with the fitted scenario.json and simulation.json, then compared with the
// video like `compare` (comparison.json, report.html with the fit).

#include <cstdio>
#include <filesystem>

#include "app/cli.h"
#include "app/commands.h"
#include "app/fit_run.h"
#include "app/session_run.h"
#include "core/error.h"
#include "core/log/logging.h"

namespace octoarm::app {

int FitMain(int argc, char** argv) {
  CLI::App app(
      "Fit scenario fields to a session's video: the simulation starts from the video's reconstructed arm "
      "(its curvature at the movement's start, its measured base motion) and the fields are chosen so that the "
      "simulated bend moves like the video's. Writes fit.json (best values, uncertainty, every evaluation), "
      "scenario.json and simulation.json of the best fit, comparison.json and report.html into --out.",
      "octoarm fit");
  CommonOptions common;
  std::string folder;
  FitCommandLine line;
  std::vector<std::string> overrides;
  app.add_option("session", folder, "session folder")->required();
  AddFitOptions(app, line, "--params");
  app.get_option("--params")->required();
  AddOverrideOption(app, overrides);
  SetUpCommand(app, common,
               "octoarm fit data/sessions/reaching --params control.mu_tilde,target.position "
               "--bound control.mu_tilde=5,80 --bound 'target.position=[[0,0],[0.3,0.3]]' --out runs/reaching_fit");
  return RunCommand(app, common, argc, argv, [&] {
    const FitPlan plan = PlanFit(MakeFitRequest(line, "--params", ParseOverrides(overrides)));
    const SessionInputs inputs = LoadSessionInputs(folder);
    const SessionFit fit = FitSession(inputs, common.out, plan, common.quiet);
    SimulationSource source;
    source.sim_dir = common.out;
    source.fit = &fit.report;
    source.simulation_start_s = fit.start_s;
    const SessionComparison comparison = CompareSession(inputs, common.out, source, common.quiet);
    if (!comparison.result) log::Warning("{}: not compared: {}", folder, comparison.not_compared);
    std::printf("%s\n", (std::filesystem::path(common.out) / "fit.json").string().c_str());
    return kExitSuccess;
  });
}

}  // namespace octoarm::app
