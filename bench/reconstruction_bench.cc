// Frames per second of the reconstruction stage at 100 elements on the
// synthetic travelling bend (151 frames of 150 centerline
// points and 10 marks): the whole stage with weights chosen from the data,
// and the per-frame smoothing alone with the weights given.
#include <benchmark/benchmark.h>

#include "core/log/logging.h"
#include "reconstruction/reconstruction.h"
#include "reconstruction/testing/synthetic_track.h"

namespace {

using octoarm::reconstruction::Reconstruct;
using octoarm::reconstruction::ReconstructionOptions;
using octoarm::reconstruction::ReconstructionResult;

void Run(benchmark::State& state, bool choose_weights) {
  octoarm::log::SetLevel(octoarm::log::Level::kWarning);
  const octoarm::reconstruction::testing::TravellingBendOptions bend;
  const auto synth = octoarm::reconstruction::testing::MakeTravellingBendTrack(bend);
  octoarm::RodParameters rod;
  rod.length_m = bend.arm_length_m;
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
  std::size_t frames = 0;
  for (auto _ : state) {
    const ReconstructionResult result = Reconstruct(synth.track, rod, arclengths, bend.base_angle_rad, options);
    benchmark::DoNotOptimize(result.arm.frames.data());
    frames += result.arm.frames.size();
  }
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
}

void BM_ReconstructChoosingWeights(benchmark::State& state) { Run(state, true); }
void BM_ReconstructGivenWeights(benchmark::State& state) { Run(state, false); }

BENCHMARK(BM_ReconstructChoosingWeights)->Arg(100)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK(BM_ReconstructGivenWeights)->Arg(100)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

}  // namespace

BENCHMARK_MAIN();
