#pragma once
// Fitting a session for the commands (`fit`, and `run --fit`): a scenario
// started from the video, the named fields fitted by fit/fit.h with an
// in-process simulation per evaluation, and fit.json, the fitted
// scenario.json and its simulation.json written into the output folder.

#include <CLI/CLI.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "app/session_run.h"
#include "compare/report.h"
#include "core/io/overrides.h"
#include "fit/fit.h"

namespace octoarm::app {

// What the command line asks of a fit.
struct FitRequest {
  std::vector<std::string> parameters;      // field paths, e.g. "control.mu_tilde", "target.position".
  std::vector<std::string> bounds;          // "path=low,high" or "path=[[low...],[high...]]".
  std::string cost = "path,profile,kappa";  // terms, each optionally "=weight".
  std::optional<std::string> scenario;      // the fields not fitted; unset: Table I.
  std::vector<io::Override> overrides;      // --set on that scenario.
  std::optional<double> start_s;            // unset: the video's movement onset.
  fit::FitOptions options;
};

// The fit's command-line options, shared by `fit` (--params) and `run` (--fit).
struct FitCommandLine {
  std::string params;
  std::vector<std::string> bounds;
  std::string cost = "path,profile,kappa";
  std::string scenario;
  std::optional<double> start_s;
  fit::FitOptions options;
};
// Adds `params_flag` (--params or --fit) and the options that tune a fit.
// `with_jobs`: also --jobs for the parallel searches (`run` has its own --jobs for sessions).
void AddFitOptions(CLI::App& app, FitCommandLine& line, const std::string& params_flag, bool with_jobs = true);
// The request of a parsed command line; throws InputError naming the option.
FitRequest MakeFitRequest(const FitCommandLine& line, const std::string& params_flag,
                          const std::vector<io::Override>& overrides);

// A request checked and parsed once, for every session it is run on: the
// cost terms, the bounds as given (field path and JSON value), and the
// scenario of the fields not fitted (its target unset when it must be fitted).
struct FitPlan {
  FitRequest request;
  fit::FitCostWeights weights;
  std::vector<std::pair<std::string, nlohmann::json>> bounds;
  Scenario rest;
};

// Checks what needs no video (names, cost terms, bounds, the scenario file,
// that every field exists and is numeric), so a typo fails before a session
// is tracked. Throws InputError naming the option.
FitPlan PlanFit(const FitRequest& request);

struct SessionFit {
  fit::FitResult result;
  compare::FitReport report;  // the report's fit section.
  double start_s = 0;         // the video time of the simulation's t = 0.
};

// Fits the session (reconstructing first when `out` has no
// reconstruction.json) and writes out/fit.json, out/scenario.json (the
// fitted scenario) and out/simulation.json (its run). Throws InputError for
// a bad request or a video without a movement.
SessionFit FitSession(const SessionInputs& inputs, const std::filesystem::path& out, const FitPlan& plan, bool quiet);

}  // namespace octoarm::app
