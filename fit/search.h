#pragma once
// The multi-start bounded search (docs/fit.md, "The optimiser"): Ceres'
// Levenberg-Marquardt from each start point, in bound units, the starts in
// parallel.

#include <Eigen/Core>
#include <vector>

#include "fit/evaluator.h"
#include "fit/fit.h"

namespace octoarm::fit {

// The start points in bound units: the parameters' initial values (cut to
// the bounds), then points drawn uniformly by options.seed up to
// options.starts.
std::vector<Eigen::VectorXd> StartPoints(const ParameterSpace& space, const FitOptions& options);

// A local search from each start point, in parallel: result.starts in the
// points' order, and every search's evaluations appended to
// result.evaluations in that order.
void SearchFromStarts(Evaluator& evaluator, const std::vector<Eigen::VectorXd>& start_points, FitResult& result);

// The search that ended lowest (the first of equal ones). Throws
// std::runtime_error with the first failure when no search has a cost.
const FitStart& BestStart(const FitResult& result);

}  // namespace octoarm::fit
