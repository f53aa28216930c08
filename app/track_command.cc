// `octoarm track SESSION`: the arm's ordered centerline in every frame
// (tracking/), written as tracking.json with an overlay video to check it.

#include <cstdio>

#include "app/cli.h"
#include "app/commands.h"
#include "app/session_run.h"

namespace octoarm::app {

int TrackMain(int argc, char** argv) {
  CLI::App app(
      "Track the arm's centerline in every frame of a session; writes tracking.json and overlay.mp4 "
      "into --out.",
      "octoarm track");
  CommonOptions common;
  std::string folder;
  bool no_overlay = false;
  app.add_option("session", folder, "session folder (session.json, video, markers.csv)")->required();
  app.add_flag("--no-overlay", no_overlay, "do not write overlay.mp4");
  SetUpCommand(app, common, "octoarm track data/sessions/clean --out runs/clean");
  return RunCommand(app, common, argc, argv, [&] {
    const SessionInputs inputs = LoadSessionInputs(folder);
    TrackSession(inputs, common.out, !no_overlay, common.quiet);
    std::printf("%s\n", (std::filesystem::path(common.out) / "tracking.json").string().c_str());
    return kExitSuccess;
  });
}

}  // namespace octoarm::app
