#pragma once
// Running a scenario's simulation for a command: progress on the terminal,
// the one-line report, and the divergence message of SPEC.md. Shared by
// `simulate`, `synth`, `compare` and `run`.

#include <nlohmann/json.hpp>
#include <string>

#include "core/scenario.h"
#include "simulation/simulation.h"

namespace octoarm::app {

struct SimulationRun {
  simulation::SimulationOptions options;
  simulation::SimulationResult result;
};

// Simulates with a progress line (unless quiet or not a terminal) and logs
// the summary.
SimulationRun RunSimulation(const Scenario& scenario, bool quiet);

// Prints "error: simulation diverged at t = ... s (...)" with a hint and
// what was not written; returns the failure exit code.
int ReportDivergence(const simulation::SimulationSummary& summary, const std::string& not_written);

}  // namespace octoarm::app
