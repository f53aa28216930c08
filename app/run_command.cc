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
#include "app/fit_run.h"
#include "app/scenario_file.h"
#include "app/session_index.h"
#include "app/session_run.h"
#include "compare/report.h"
#include "core/error.h"
#include "core/io/output_writer.h"
#include "core/io/trajectory_io.h"
#include "core/log/logging.h"
#include "core/parallel.h"
#include "tracking/tracking.h"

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
      "report.html, plus index.html over all sessions. The simulation is the session's scenario, or with "
      "--fit the scenario fitted to each video (as octoarm fit, adding fit.json and scenario.json). A rerun "
      "skips every stage whose output is up to date.",
      "octoarm run");
  CommonOptions common;
  std::vector<std::string> arguments;
  std::vector<std::string> overrides;
  FitCommandLine fit_line;
  app.add_option("sessions", arguments, "session folders, or folders of session folders")->required();
  AddOverrideOption(app, overrides);
  AddFitOptions(app, fit_line, "--fit", /*with_jobs=*/false);
  int jobs = WorkerCount(0);
  app.add_option("--jobs", jobs, "sessions run in parallel (default: the machine's cores)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  bool force = false;
  double band = kDefaultBandLevel;
  AddBandOption(app, band);
  app.add_flag("--force", force,
               "redo every stage; without it a stage whose output records the same inputs (SHA-256), options and "
               "octoarm version is skipped and its files left as they are");
  SetUpCommand(app, common,
               "octoarm run data/sessions --set control.mu_tilde=40 --out runs/all\n"
               "  octoarm run data/sessions/reaching --fit control.mu_tilde,target.position --out runs/fitted");
  return RunCommand(app, common, argc, argv, [&] {
    const std::vector<fs::path> sessions = ExpandSessions(arguments);
    const bool fitting = !fit_line.params.empty();
    // Parallel sessions each fit on one core; one session at a time fits on all.
    fit_line.options.jobs = jobs > 1 ? 1 : 0;
    // With --fit, --set and --scenario describe the fields not fitted.
    const std::optional<FitPlan> fit_plan =
        fitting ? std::optional(PlanFit(MakeFitRequest(fit_line, "--fit", ParseOverrides(overrides)))) : std::nullopt;
    const SimulationSource source{std::nullopt, fitting ? std::vector<io::Override>{} : ParseOverrides(overrides)};
    const fs::path out = common.out;
    const Reuse reuse = force ? Reuse::kNever : Reuse::kIfCurrent;
    // Folder names first, so that parallel sessions write where a sequential run would.
    std::vector<std::string> names;
    std::map<std::string, int> used_names;
    for (const fs::path& session : sessions) {
      std::string name = session.filename().string();
      if (name.empty()) name = "session";
      if (used_names[name]++ > 0) name += "_" + std::to_string(used_names[name]);
      names.push_back(name);
    }
    // Progress lines of parallel sessions would overwrite one another.
    const bool quiet = common.quiet || jobs > 1;
    auto run_session = [&](std::size_t i) {
      const std::string& name = names[i];
      log::Info("session {} / {}: {}", i + 1, sessions.size(), sessions[i].string());
      compare::IndexRow row;
      row.session = name;
      try {
        const SessionInputs inputs = LoadSessionInputs(sessions[i].string());
        // A session without anything to compare with, or a bad --set, fails
        // before its video is tracked.
        if (!fit_plan && !inputs.session.simulation) {
          throw InputError((fs::path(inputs.session.folder) / "session.json").string() + ": simulation",
                           "no scenario to compare with: name one in this field, or fit one with --fit PARAMS "
                           "(e.g. --fit control.mu_tilde,target.position)");
        }
        if (!source.overrides.empty() && inputs.session.simulation && fs::is_regular_file(*inputs.session.simulation)) {
          LoadScenarioFile(*inputs.session.simulation, source.overrides);
        }
        const fs::path folder = out / name;
        std::optional<SessionFit> fit;
        SimulationSource session_source = source;
        // A video without a bend speed has nothing to fit to: it is not
        // compared, as without --fit.
        if (fit_plan &&
            NotComparedReason(io::LoadBend(EnsureReconstruction(inputs, folder, quiet, reuse).string())).empty()) {
          fit = FitSession(inputs, folder, *fit_plan, quiet);
          session_source.sim_dir = folder.string();
          session_source.fit = &fit->report;
          session_source.simulation_start_s = fit->start_s;
        }
        const SessionComparison comparison =
            CompareSession(inputs, folder, session_source, quiet, {reuse, reuse}, band);
        if (!comparison.result) log::Warning("{}: not compared: {}", sessions[i].string(), comparison.not_compared);
        // The row as `index` reads it back from the files.
        row = ReadIndexRow(folder, name, name);
        if (!row.error.empty()) throw std::runtime_error(row.error);
      } catch (const std::exception& e) {
        row.error = e.what();
        std::fprintf(stderr, "error: %s\n", e.what());
      }
      return row;
    };
    if (std::min<std::size_t>(jobs, sessions.size()) > 1) tracking::TrackerThreadsForConcurrentSessions();
    const std::vector<compare::IndexRow> rows = ParallelFor(sessions.size(), jobs, run_session);
    const int failures =
        static_cast<int>(std::count_if(rows.begin(), rows.end(), [](const auto& row) { return !row.error.empty(); }));
    std::printf("%s\n", WriteIndex(out, rows).string().c_str());
    if (failures > 0) {
      std::fprintf(stderr, "error: %d of %zu sessions failed (see above and index.html)\n", failures, sessions.size());
      return kExitFailure;
    }
    return kExitSuccess;
  });
}

}  // namespace octoarm::app
