#pragma once
// The uncertainty of the search's optimum (docs/fit.md, "Uncertainty"): the
// Gauss-Newton covariance, the 2-sigma intervals widened to the evaluated
// points within the likelihood-ratio region, and the cost along each
// component through the optimum. kFitUncertaintyMethod (fit.h) says it in
// one paragraph.

#include <Eigen/Core>

#include "fit/evaluator.h"
#include "fit/fit.h"

namespace octoarm::fit {

// At the optimum z_best (bound units) of result.best: the residuals and the
// Jacobian by central differences (in parallel, appended to
// result.evaluations), and from them result.term_costs,
// effective_residuals, covariance, region_threshold, sigma and the
// intervals best -+ 2 sigma cut to the bounds.
void EstimateUncertainty(Evaluator& evaluator, const Eigen::VectorXd& z_best, FitResult& result);

// result.profiles: the cost along each component through z_best, the
// others held, at options.profile_points evenly over its bounds and at the
// optimum (in parallel, appended to result.evaluations).
void ProfileCost(Evaluator& evaluator, const Eigen::VectorXd& z_best, FitResult& result);

// result's intervals widened to every evaluated point whose cost is within
// region_threshold (when it is set).
void WidenToRegion(FitResult& result);

}  // namespace octoarm::fit
