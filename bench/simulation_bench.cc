// Speed of the dynamic simulation: the bend-formation case,
// 2 s simulated, at N = 50, 100, 200 elements, with the default automatic
// step (time.tolerance 1e-6 m). Counters: simulated seconds per wall second
// (real_time_factor), accepted and rejected steps, Newton iterations.
#include <benchmark/benchmark.h>

#include "simulation/equilibrium.h"
#include "simulation/simulation.h"
#include "simulation/testing_cases.h"

namespace {

void BM_BendFormation(benchmark::State& state) {
  octoarm::Scenario scenario = octoarm::simulation::testing::BendFormation();
  scenario.rod.elements = static_cast<int>(state.range(0));
  scenario.time.duration_s = 2.0;
  octoarm::simulation::SimulationSummary summary;
  for (auto _ : state) {
    const octoarm::simulation::SimulationResult result = octoarm::simulation::Simulate(scenario);
    summary = result.summary;
    benchmark::DoNotOptimize(result.trajectory.frames.data());
  }
  if (summary.diverged) state.SkipWithError(summary.divergence_reason.c_str());
  state.counters["simulated_s"] = summary.simulated_s;
  state.counters["steps"] = static_cast<double>(summary.steps);
  state.counters["rejected_steps"] = static_cast<double>(summary.rejected_steps);
  state.counters["newton_iterations"] = static_cast<double>(summary.newton_iterations);
  state.counters["wall_s_per_run"] =
      benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["real_time_factor"] =
      benchmark::Counter(summary.simulated_s, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_BendFormation)->Arg(50)->Arg(100)->Arg(200)->Unit(benchmark::kMillisecond);

// The static solve of the same case (`octoarm equilibrium`): shooting with the
// self-consistent s_bar, at N output elements.
void BM_Equilibrium(benchmark::State& state) {
  octoarm::Scenario scenario = octoarm::simulation::testing::BendFormation();
  scenario.rod.elements = static_cast<int>(state.range(0));
  for (auto _ : state) {
    const octoarm::simulation::EquilibriumSolution solution = octoarm::simulation::SolveEquilibrium(scenario);
    if (!solution.converged) state.SkipWithError(solution.message.c_str());
    benchmark::DoNotOptimize(solution.x_m.data());
  }
}
BENCHMARK(BM_Equilibrium)->Arg(100)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
