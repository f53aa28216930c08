// Speed of writing a simulation's output: simulation.json (its layout, 9
// significant digits in frames and bend) and its three CSV tables, for the
// bend-formation case with target (0.1, 0.08), mu_tilde 20, N = 100, 5 s at
// 0.01 s (501 frames): what `octoarm simulate` spends after the integrator.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "core/analysis/bend.h"
#include "core/io/output_writer.h"
#include "core/io/tables.h"
#include "core/io/trajectory_io.h"
#include "simulation/simulation.h"
#include "simulation/testing_cases.h"

namespace {

namespace fs = std::filesystem;

const octoarm::ArmTrajectory& FiveSecondRun() {
  static const octoarm::ArmTrajectory trajectory = [] {
    octoarm::Scenario scenario = octoarm::simulation::testing::BendFormation();
    scenario.time.duration_s = 5.0;
    scenario.control->mu_tilde_per_m = 20.0;
    scenario.target->position_m = Eigen::Vector2d(0.1, 0.08);
    return octoarm::simulation::Simulate(scenario).trajectory;
  }();
  return trajectory;
}

fs::path Scratch() {
  static const fs::path folder = [] {
    fs::path path = fs::temp_directory_path() / "octoarm_output_bench";
    fs::create_directories(path);
    return path;
  }();
  return folder;
}

constexpr int kDigits = 9;

void BM_WriteSimulationJson(benchmark::State& state) {
  const octoarm::ArmTrajectory& trajectory = FiveSecondRun();
  const nlohmann::json bend = octoarm::io::BendToJson(octoarm::TrackBend(trajectory));
  const auto frames = octoarm::FrameSequence<octoarm::ArmFrame>::Of(trajectory.frames);
  for (auto _ : state) {
    nlohmann::json body = {{"s", trajectory.s_m}, {"bend", bend}};
    octoarm::io::WriteJsonOutput(
        Scratch() / "simulation.json", "simulation", std::move(body), {}, kDigits,
        {{"frames", [&](octoarm::io::TextSink& out) { octoarm::io::WriteFramesJson(frames, kDigits, {}, out); }}});
  }
  state.counters["bytes"] = static_cast<double>(fs::file_size(Scratch() / "simulation.json"));
}
BENCHMARK(BM_WriteSimulationJson)->Unit(benchmark::kMillisecond);

void BM_WriteSimulationTables(benchmark::State& state) {
  const octoarm::ArmTrajectory& trajectory = FiveSecondRun();
  const nlohmann::json body = {{"bend", octoarm::io::BendToJson(octoarm::TrackBend(trajectory))}};
  const octoarm::ArmFrames frames = octoarm::ArmFrames::Of(trajectory);
  for (auto _ : state) octoarm::io::WriteTables(Scratch() / "simulation.json", body, kDigits, &frames);
}
BENCHMARK(BM_WriteSimulationTables)->Unit(benchmark::kMillisecond);

// The bend track (curvature peaks, their speeds, the 1 Hz filter) that both write.
void BM_TrackBend(benchmark::State& state) {
  const octoarm::ArmTrajectory& trajectory = FiveSecondRun();
  for (auto _ : state) benchmark::DoNotOptimize(octoarm::TrackBend(trajectory).t_s.data());
}
BENCHMARK(BM_TrackBend)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
