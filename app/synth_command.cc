// `octoarm synth SCENARIO.json --out SESSION`: simulates the scenario and
// films the arm into a complete session folder with ground truth
// (synth/), the video side's only source of truth.

#include <fmt/format.h>

#include <cstdio>
#include <filesystem>

#include "app/cli.h"
#include "app/commands.h"
#include "app/progress.h"
#include "app/scenario_file.h"
#include "app/simulation_run.h"
#include "core/io/output_writer.h"
#include "core/io/scenario_io.h"
#include "core/log/logging.h"
#include "synth/renderer.h"

namespace octoarm::app {

int SynthMain(int argc, char** argv) {
  CLI::App app(
      "Simulate a scenario and render it into a session folder (video, markers.csv, session.json, "
      "truth.json) in --out.",
      "octoarm synth");
  CommonOptions common;
  std::string scenario_path;
  std::vector<std::string> overrides;
  app.add_option("scenario", scenario_path, "scenario file (octoarm.scenario/1), its `render` section optional")
      ->required();
  AddOverrideOption(app, overrides);
  SetUpCommand(app, common,
               "octoarm synth data/scenarios/bend_propagation.json --set render.marks.noise_px=2 --out sessions/bp");
  return RunCommand(app, common, argc, argv, [&] {
    const ScenarioFile file = LoadScenarioFile(scenario_path, ParseOverrides(overrides));
    const Scenario& scenario = file.scenario;
    const std::filesystem::path folder = common.out;
    const SimulationRun run = RunSimulation(scenario, common.quiet);
    if (run.result.summary.diverged) return ReportDivergence(run.result.summary, "no session was written");

    // The resolved scenario travels with the session: `compare` re-simulates it.
    io::WriteFileAtomic(folder / "scenario.json", ScenarioFileToJson(file).dump(2) + "\n");
    ProgressLine progress(!common.quiet);
    synth::SynthOptions options;
    options.simulation = "scenario.json";
    options.inputs = {io::DescribeInput(scenario_path)};
    options.obstacles = scenario.obstacles;  // part of the scene: filmed, and inside the picture.
    options.progress = [&](int done, int total) {
      progress.Update(fmt::format("synth {}: frame {} / {}", scenario.name, done, total));
    };
    const synth::SynthSummary summary = synth::RenderSession(
        run.result.trajectory, scenario.rod, file.render.value_or(synth::RenderParameters{}), folder.string(), options);
    progress.Finish();
    log::Info("synth {}: {} frames ({}), {} marks written, {} dropped, {:.2f} s", scenario.name, summary.frames,
              summary.codec, summary.marks_written, summary.marks_dropped, summary.wall_seconds);
    std::printf("%s\n", summary.files.session_json.c_str());
    return kExitSuccess;
  });
}

}  // namespace octoarm::app
