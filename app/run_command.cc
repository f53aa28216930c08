// `octoarm run SESSION...`: every stage for each session (track,
// reconstruct, simulate, compare, report), one sub-folder of --out per
// session, and index.html over all of them. A session that fails is
// reported and the others go on.

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>

#include "app/cli.h"
#include "app/commands.h"
#include "app/scenario_file.h"
#include "app/session_run.h"
#include "compare/report.h"
#include "core/error.h"
#include "core/io/output_writer.h"
#include "core/log/logging.h"

namespace fs = std::filesystem;

namespace octoarm::app {
namespace {

// Session folders named on the command line: a folder with a session.json,
// or a folder whose sub-folders are sessions (sorted by name).
std::vector<fs::path> ExpandSessions(const std::vector<std::string>& arguments) {
  std::vector<fs::path> sessions;
  for (const std::string& argument : arguments) {
    const fs::path path = argument;
    if (fs::exists(path / "session.json")) {
      sessions.push_back(path);
      continue;
    }
    if (!fs::is_directory(path)) throw InputError(argument, "not a session folder (no such directory)");
    std::vector<fs::path> found;
    for (const auto& entry : fs::directory_iterator(path)) {
      if (entry.is_directory() && fs::exists(entry.path() / "session.json")) found.push_back(entry.path());
    }
    if (found.empty())
      throw InputError(argument, "neither a session folder nor a folder of sessions (no session.json)");
    std::sort(found.begin(), found.end());
    sessions.insert(sessions.end(), found.begin(), found.end());
  }
  return sessions;
}

}  // namespace

int RunMain(int argc, char** argv) {
  CLI::App app(
      "Run every stage on one or more sessions (or folders of sessions): one sub-folder of --out per "
      "session with tracking.json, overlay.mp4, reconstruction.json, simulation.json, comparison.json and "
      "report.html, plus index.html over all sessions.",
      "octoarm run");
  CommonOptions common;
  std::vector<std::string> arguments;
  std::vector<std::string> overrides;
  app.add_option("sessions", arguments, "session folders, or folders of session folders")->required();
  AddOverrideOption(app, overrides);
  SetUpCommand(app, common, "octoarm run data/sessions --set control.mu_tilde=40 --out runs/all");
  return RunCommand(app, common, argc, argv, [&] {
    const std::vector<fs::path> sessions = ExpandSessions(arguments);
    const SimulationSource source{std::nullopt, ParseOverrides(overrides)};
    const fs::path out = common.out;
    std::vector<compare::IndexRow> rows;
    std::map<std::string, int> used_names;
    int failures = 0;
    for (std::size_t i = 0; i < sessions.size(); ++i) {
      std::string name = sessions[i].filename().string();
      if (name.empty()) name = "session";
      if (used_names[name]++ > 0) name += "_" + std::to_string(used_names[name]);
      log::Info("session {} / {}: {}", i + 1, sessions.size(), sessions[i].string());
      compare::IndexRow row;
      row.session = name;
      try {
        const SessionInputs inputs = LoadSessionInputs(sessions[i].string());
        // A bad --set fails the session before its video is tracked.
        if (!source.overrides.empty() && inputs.session.simulation && fs::is_regular_file(*inputs.session.simulation)) {
          LoadScenarioFile(*inputs.session.simulation, source.overrides);
        }
        const fs::path folder = out / name;
        TrackSession(inputs, folder, /*overlay=*/true, common.quiet);
        ReconstructSession(inputs, folder, {}, common.quiet);
        const SessionComparison comparison = CompareSession(inputs, folder, source, common.quiet);
        if (!comparison.result) {  // an outcome, not a failure
          row.not_compared = comparison.not_compared;
          log::Warning("{}: not compared: {}", sessions[i].string(), row.not_compared);
          rows.push_back(row);
          continue;
        }
        const compare::ComparisonResult& result = *comparison.result;
        row.report_link = name + "/report.html";
        row.metrics = result.metrics;
        row.experiment_peak_speed_m_per_s = result.experiment.peak_speed_m_per_s;
        row.simulation_peak_speed_m_per_s = result.simulation.peak_speed_m_per_s;
      } catch (const std::exception& e) {
        row.error = e.what();
        ++failures;
        std::fprintf(stderr, "error: %s\n", e.what());
      }
      rows.push_back(row);
    }
    io::WriteFileAtomic(out / "index.html",
                        compare::RenderIndexHtml("octoarm: " + std::to_string(sessions.size()) + " sessions", rows));
    std::printf("%s\n", (out / "index.html").string().c_str());
    if (failures > 0) {
      std::fprintf(stderr, "error: %d of %zu sessions failed (see above and index.html)\n", failures, sessions.size());
      return kExitFailure;
    }
    return kExitSuccess;
  });
}

}  // namespace octoarm::app
