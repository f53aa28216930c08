#include "app/session_simulation.h"

#include <stdexcept>

#include "app/scenario_file.h"
#include "app/simulation_run.h"
#include "app/stage_files.h"
#include "core/error.h"
#include "core/io/scenario_io.h"
#include "core/log/logging.h"

namespace fs = std::filesystem;

namespace octoarm::app {

fs::path EnsureSessionSimulation(const Session& session, const fs::path& out,
                                 const std::vector<io::Override>& overrides, bool quiet, Reuse reuse,
                                 std::optional<double> frame_interval_s) {
  const std::string where = (fs::path(session.folder) / "session.json").string() + ": simulation";
  if (!session.simulation) throw InputError(where, kNoSimulationRemedy);
  if (fs::is_directory(*session.simulation)) {
    if (!overrides.empty()) throw InputError(where, "--set applies to a scenario, and this names a simulation folder");
    const fs::path file = fs::path(*session.simulation) / "simulation.json";
    if (!fs::exists(file)) throw InputError(where, "no simulation.json in " + *session.simulation);
    return file;
  }
  Scenario scenario = LoadScenarioFile(*session.simulation, overrides).scenario;
  if (frame_interval_s) scenario.time.output_interval_s = *frame_interval_s;
  const fs::path file = out / "simulation.json";
  const StageKey key{{io::DescribeInput(*session.simulation)}, {{"scenario", io::ScenarioToJson(scenario)}}};
  if (IsCurrent(file, key, reuse)) {
    log::Info("{} is up to date", file.string());
    return file;
  }
  const SimulationRun run = RunSimulation(scenario, quiet);
  if (run.result.summary.diverged) {
    ReportDivergence(run.result.summary, "nothing was compared");
    throw std::runtime_error(*session.simulation + ": the simulation diverged");
  }
  WriteStageOutput(file, "simulation", WithStageOptions(SimulationBody(scenario, run.options, run.result), key),
                   key.inputs);
  return file;
}

}  // namespace octoarm::app
