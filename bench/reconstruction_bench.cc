// Frames per second of the reconstruction stage at 100 elements on the
// synthetic travelling bend (151 frames of 150 centerline points and 10
// marks): the whole stage with weights chosen from the data (and the share
// of its time spent choosing them), the stage with the weights given, and
// the per-frame fits alone (each frame warm-started from the previous one,
// as the stage fits them) with either frame solver.
#include <benchmark/benchmark.h>

#include <cmath>
#include <optional>

#include "core/log/logging.h"
#include "reconstruction/reconstruction.h"
#include "reconstruction/smoother.h"
#include "reconstruction/testing/synthetic_track.h"

namespace {

using octoarm::reconstruction::Reconstruct;
using octoarm::reconstruction::ReconstructionOptions;
using octoarm::reconstruction::ReconstructionResult;

// The synthetic travelling bend every benchmark here runs on, and its rod
// (logging quiet).
struct BenchTrack {
  octoarm::reconstruction::testing::TravellingBendOptions bend;
  octoarm::reconstruction::testing::SyntheticTrack synth;
  octoarm::RodParameters rod;
  BenchTrack() : synth(octoarm::reconstruction::testing::MakeTravellingBendTrack(bend)) {
    octoarm::log::SetLevel(octoarm::log::Level::kWarning);
    rod.length_m = bend.arm_length_m;
  }
};

// choose_weights: the weights from the data (else the ones a first run
// chose); base_given: the base angle given, as for an arm clamped in a rig
// (else decided from the data, as `octoarm` runs).
void Run(benchmark::State& state, bool choose_weights, bool base_given = true) {
  const BenchTrack track;
  const auto& [bend, synth, rod] = track;
  ReconstructionOptions options;
  options.elements = static_cast<int>(state.range(0));
  if (!choose_weights) {
    const ReconstructionResult first =
        Reconstruct(synth.track, rod, synth.marker_arclengths_m, bend.base_angle_rad, options);
    options.chi_c_n_per_m = first.summary.chi_c_n_per_m;
    options.chi_r_n_per_m = first.summary.chi_r_n_per_m;
    options.chi_u_n_m4 = first.summary.chi_u_n_m4;
  }
  const std::vector<double> arclengths = choose_weights ? std::vector<double>{} : synth.marker_arclengths_m;
  const std::optional<double> base_angle = base_given ? std::optional<double>(bend.base_angle_rad) : std::nullopt;
  std::size_t frames = 0, runs = 0;
  double pilot_s = 0.0, wall_s = 0.0;
  for (auto _ : state) {
    const ReconstructionResult result = Reconstruct(synth.track, rod, arclengths, base_angle, options);
    // The output frames as a writer reads them (once).
    result.arm.frames.ForEach(
        [](std::size_t, const octoarm::ArmFrame& frame) { benchmark::DoNotOptimize(frame.x_m.data()); });
    frames += result.arm.frames.size();
    pilot_s += result.summary.pilot_seconds;
    wall_s += result.summary.wall_seconds;
    ++runs;
  }
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
  state.counters["weights_share"] = pilot_s / wall_s;
  state.counters["weights_ms"] = 1e3 * pilot_s / static_cast<double>(runs);
}

// The per-frame fits of the stage with the weights it chooses: what
// FitFrames does, without the weight choice, smoothing and output.
void BM_FitFrames(benchmark::State& state) {
  namespace rc = octoarm::reconstruction;
  const BenchTrack track;
  const auto& [bend, synth, rod] = track;
  const ReconstructionOptions options;
  const ReconstructionResult first =
      Reconstruct(synth.track, rod, synth.marker_arclengths_m, bend.base_angle_rad, options);
  const rc::RodGrid grid = rc::RodGrid::Make(rod, static_cast<int>(state.range(0)));
  rc::FrameWeights weights;
  weights.chi_c_n_per_m = *first.summary.chi_c_n_per_m;
  weights.chi_r_n_per_m = *first.summary.chi_r_n_per_m;
  weights.chi_u_n_m4 = *first.summary.chi_u_n_m4;
  weights.free_tip = options.free_tip;
  weights.centerline_loss_m = options.centerline_loss_scale_sigma * *first.summary.centerline_noise_m;
  weights.mark_loss_m = options.mark_loss_scale_sigma * *first.summary.mark_noise_m;
  const std::vector<std::optional<double>> arclengths(synth.marker_arclengths_m.begin(),
                                                      synth.marker_arclengths_m.end());
  std::vector<rc::FrameData> data;
  for (const octoarm::TrackedFrame& frame : synth.track.frames) {
    data.push_back(rc::CenterlineData(frame, options.max_centerline_points));
    data.back().marks = rc::MarkObservations(frame, arclengths);
  }
  rc::SolverOptions solver;
  solver.method = state.range(1) == 0 ? rc::FrameSolver::kChain : rc::FrameSolver::kCeres;
  state.SetLabel(state.range(1) == 0 ? "chain" : "ceres");
  std::size_t frames = 0, iterations = 0;
  for (auto _ : state) {
    rc::FrameState start = rc::StateFromPolyline(grid, synth.track.frames[0].centerline_m);
    start.base_angle_rad = bend.base_angle_rad;
    for (const rc::FrameData& d : data) {
      const rc::FrameSolve solve = rc::SolveFrame(grid, d, weights, start, false, solver);
      start = solve.state;
      iterations += solve.iterations;
    }
    frames += data.size();
  }
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
  state.counters["iterations_per_frame"] = static_cast<double>(iterations) / static_cast<double>(frames);
}

// The stage at a given chi_c (N/m, the argument; marker arc lengths given,
// no temporal smoothing): the arm's RMS node error against the truth over
// every frame, which the weight choice's cross-validation should find near
// its least, and the pilot fits' discrepancy ratio (docs/reconstruction.md,
// chi_c).
void BM_ReconstructAtChiC(benchmark::State& state) {
  const BenchTrack track;
  const auto& [bend, synth, rod] = track;
  ReconstructionOptions options;
  options.chi_c_n_per_m = static_cast<double>(state.range(0));
  options.temporal_smoothing_s = 0.0;
  std::optional<ReconstructionResult> result;
  for (auto _ : state) result = Reconstruct(synth.track, rod, synth.marker_arclengths_m, bend.base_angle_rad, options);
  double sum = 0.0;
  std::size_t nodes = 0;
  result->arm.frames.ForEach([&](std::size_t k, const octoarm::ArmFrame& frame) {
    const octoarm::ArmFrame& truth = synth.truth.frames[k];
    for (std::size_t i = 0; i < frame.x_m.size(); ++i, ++nodes) {
      sum += std::pow(frame.x_m[i] - truth.x_m[i], 2) + std::pow(frame.y_m[i] - truth.y_m[i], 2);
    }
  });
  state.counters["rms_error_mm"] = 1e3 * std::sqrt(sum / static_cast<double>(nodes));
  state.counters["discrepancy_ratio"] = *result->summary.discrepancy_ratio;
}

void BM_ReconstructChoosingWeights(benchmark::State& state) { Run(state, true); }
void BM_ReconstructGivenWeights(benchmark::State& state) { Run(state, false); }
void BM_ReconstructChoosingWeightsAndBaseAngle(benchmark::State& state) { Run(state, true, false); }

BENCHMARK(BM_ReconstructChoosingWeights)->Arg(100)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK(BM_ReconstructGivenWeights)->Arg(100)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK(BM_ReconstructChoosingWeightsAndBaseAngle)->Arg(100)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK(BM_ReconstructAtChiC)
    ->Arg(15)
    ->Arg(30)
    ->Arg(60)
    ->Arg(120)
    ->Arg(240)
    ->Arg(480)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime();
BENCHMARK(BM_FitFrames)->Args({100, 0})->Args({100, 1})->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

}  // namespace

BENCHMARK_MAIN();
