// `octoarm compare SESSION`: the video's bend-speed profile against the
// simulation's (compare/), written as comparison.json and report.html.

#include <cstdio>
#include <filesystem>

#include "app/cli.h"
#include "app/commands.h"
#include "app/session_run.h"
#include "core/error.h"

namespace octoarm::app {

int CompareMain(int argc, char** argv) {
  CLI::App app(
      "Compare a session's reconstructed bend movement with a simulation; writes comparison.json and "
      "report.html into --out (reconstructing and simulating first when needed).",
      "octoarm compare");
  CommonOptions common;
  std::string folder, sim_dir;
  app.add_option("session", folder, "session folder")->required();
  app.add_option("--sim", sim_dir, "a folder with simulation.json (default: the session's simulation field)");
  double band = kDefaultBandLevel;
  AddBandOption(app, band);
  SetUpCommand(app, common, "octoarm compare data/sessions/clean --out runs/clean --band 0.9");
  return RunCommand(app, common, argc, argv, [&] {
    const SessionInputs inputs = LoadSessionInputs(folder);
    const SessionComparison comparison = CompareSession(
        inputs, common.out, {sim_dir.empty() ? std::nullopt : std::optional(sim_dir), {}}, common.quiet, {}, band);
    if (!comparison.result) {
      throw InputError(inputs.session.folder,
                       "nothing to compare: " + comparison.not_compared +
                           " (video: " + (std::filesystem::path(common.out) / "reconstruction.json").string() + ")");
    }
    std::printf("%s\n", (std::filesystem::path(common.out) / "report.html").string().c_str());
    return kExitSuccess;
  });
}

}  // namespace octoarm::app
