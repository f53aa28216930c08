// `octoarm index FOLDER`: index.html over the session folders a run (or a
// workflow's per-stage commands) left in FOLDER, with the sweep's plot when
// FOLDER holds a sweep.csv; the page `run` writes for the same folders.

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "app/cli.h"
#include "app/commands.h"
#include "app/session_index.h"
#include "core/error.h"

namespace fs = std::filesystem;

namespace octoarm::app {

int IndexMain(int argc, char** argv) {
  CLI::App app(
      "Write index.html over the session folders in FOLDER (each sub-folder with a tracking.json, "
      "reconstruction.json or comparison.json, by name), read from their files, and plot FOLDER/sweep.csv "
      "below when there is one. index.html goes into FOLDER, whatever --out says.",
      "octoarm index");
  CommonOptions common;
  std::string folder;
  std::string figure = kDefaultSweepFigure;
  app.add_option("folder", folder, "a run's output folder (octoarm run --out, the workflow's out)")->required();
  app.add_option("--sweep-figure", figure, "the column of sweep.csv plotted over the first swept field")
      ->capture_default_str();
  SetUpCommand(app, common, "octoarm index runs/all");
  return RunCommand(app, common, argc, argv, [&] {
    if (!fs::is_directory(folder)) throw InputError(folder, "not a folder");
    std::vector<fs::path> sessions;
    for (const auto& entry : fs::directory_iterator(folder)) {
      const fs::path& path = entry.path();
      if (entry.is_directory() && (fs::exists(path / "tracking.json") || fs::exists(path / "reconstruction.json") ||
                                   fs::exists(path / "comparison.json"))) {
        sessions.push_back(path);
      }
    }
    std::sort(sessions.begin(), sessions.end());
    std::vector<compare::IndexRow> rows;
    for (const fs::path& session : sessions) {
      const std::string name = session.filename().string();
      rows.push_back(ReadIndexRow(session, name, name));
      if (!rows.back().error.empty()) std::fprintf(stderr, "warning: %s\n", rows.back().error.c_str());
    }
    std::printf("%s\n", WriteIndex(folder, rows, figure).string().c_str());
    return kExitSuccess;
  });
}

}  // namespace octoarm::app
