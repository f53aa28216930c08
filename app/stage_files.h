#pragma once
// Each stage's result as the body of its output file (SPEC.md "Outputs",
// docs/formats.md): the one place where the stages' results become file
// fields. An undefined value is written as null.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/stage_body.h"
#include "compare/compare.h"
#include "core/io/output_writer.h"
#include "core/scenario.h"
#include "fit/fit.h"
#include "reconstruction/reconstruction.h"
#include "simulation/equilibrium.h"
#include "simulation/pursuit.h"
#include "simulation/simulation.h"
#include "tracking/tracking.h"

namespace octoarm::app {

// An unset value is "not defined" inside a stage; files say it with null.
nlohmann::json NumberOrNull(std::optional<double> value);
nlohmann::json NumbersOrNull(const std::vector<std::optional<double>>& values);

// The video side's (video_files.cc).
// tracking.json: frames, summary, stage.
StageBody TrackingBody(const tracking::TrackedVideo& result);
// reconstruction.json: s, frames (with index, bridged, fit_rms), bend, summary, stage.
StageBody ReconstructionBody(const reconstruction::ReconstructionResult& result);
// comparison.json: quantity, both profiles, metrics.
nlohmann::json ComparisonBody(const compare::ComparisonResult& result);
// simulation.json: s, frames, bend (with s_bar_speed), summary, the resolved
// scenario and solver settings, stage. The body refers to `result`.
StageBody SimulationBody(const Scenario& scenario, const simulation::SimulationOptions& options,
                         const simulation::SimulationResult& result);
// Records an analysis that could not run on the primary result (the frame
// rate too low for the bend's filter): body.skipped gets {analysis, reason}
// and a warning names the stage and the analysis. The primary result is written all the same.
void RecordSkipped(nlohmann::json& body, const std::string& stage, const std::string& analysis,
                   const std::string& reason);
// What fit.json is made of.
struct FitFileInputs {
  const std::vector<fit::FitParameter>* parameters = nullptr;
  const std::vector<bool>* scalar = nullptr;  // per parameter: one number (not an array) in the scenario.
  const fit::FitResult* result = nullptr;
  fit::FitCostWeights weights;
  const fit::FitOptions* options = nullptr;
  double start_s = 0;
  std::string start_rule;
  double wall_seconds = 0;
};
// fit.json: parameters, best, cost, cost_terms, uncertainty, start, options,
// starts, profiles, evaluations, summary, stage.
nlohmann::json FitBody(const FitFileInputs& fit);
// pursuit.json: the s_bar and target paths, the two pursuers with their
// agreement, which is closer at equal times and by the Frechet distance.
nlohmann::json PursuitBody(const simulation::PursuitAnalysis& analysis, const simulation::PursuitOptions& options);
// A stage's settings as recorded in its output's `stage_options` (stage_cache.h):
// those a command line can change.
nlohmann::json ReconstructionOptionsJson(const reconstruction::ReconstructionOptions& options);
nlohmann::json ComparisonOptionsJson(const compare::ComparisonOptions& options);
// Writes a stage's JSON output (io::WriteJsonOutput) after the tables of
// io/tables.h beside it, so a file that reads as current has its tables.
void WriteStageOutput(const std::filesystem::path& path, const std::string& kind, StageBody body,
                      const std::vector<io::InputRecord>& inputs);
// equilibrium.json.
nlohmann::json EquilibriumBody(const Scenario& scenario, const simulation::EquilibriumSolution& solution);

}  // namespace octoarm::app
