// `octoarm reconstruct SESSION`: the smooth arm, its curvature, bend point
// and bend speed from the tracked centerlines and marks (reconstruction/),
// written as reconstruction.json. Tracks first when --out has no tracking.json.

#include <cstdio>
#include <filesystem>

#include "app/cli.h"
#include "app/commands.h"
#include "app/session_run.h"
#include "reconstruction/reconstruction.h"

namespace fs = std::filesystem;

namespace octoarm::app {

int ReconstructMain(int argc, char** argv) {
  CLI::App app(
      "Reconstruct the smooth arm (curvature, bend point, bend speed) of a session; writes "
      "reconstruction.json into --out, tracking first when --out has no tracking.json.",
      "octoarm reconstruct");
  CommonOptions common;
  std::string folder;
  reconstruction::ReconstructionOptions options;
  double chi_r = 0, chi_c = 0, chi_u = 0, temporal = -1;
  app.add_option("session", folder, "session folder")->required();
  app.add_option("--chi-r", chi_r, "weight of the marks [N/m] (default: chosen from the data)");
  app.add_option("--chi-c", chi_c, "weight of the tracked centerline [N/m] (default: chosen from the data)");
  app.add_option("--chi-u", chi_u, "weight of the curvature smoothness [N m^4] (default: chosen from the data)");
  app.add_option("--temporal-smoothing", temporal, "temporal smoothing time scale [s] (default: the stage's)");
  app.add_option("--elements", options.elements, "rod elements of the reconstruction")->capture_default_str();
  SetUpCommand(app, common, "octoarm reconstruct data/sessions/clean --out runs/clean");
  return RunCommand(app, common, argc, argv, [&] {
    if (app.count("--chi-r")) options.chi_r_n_per_m = chi_r;
    if (app.count("--chi-c")) options.chi_c_n_per_m = chi_c;
    if (app.count("--chi-u")) options.chi_u_n_m4 = chi_u;
    if (app.count("--temporal-smoothing")) options.temporal_smoothing_s = temporal;
    options.Check();

    const SessionInputs inputs = LoadSessionInputs(folder);
    const fs::path out = common.out;
    ReconstructSession(inputs, out, options, common.quiet);
    std::printf("%s\n", (out / "reconstruction.json").string().c_str());
    return kExitSuccess;
  });
}

}  // namespace octoarm::app
