#pragma once
// Test helper: ceres::GradientChecker on a cost function at given parameters.

#include <ceres/gradient_checker.h>
#include <ceres/manifold.h>
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

namespace octoarm::reconstruction {

// True when the analytic (or autodiff) Jacobian matches (Ceres default) numeric
// differences to `precision` (relative).
inline ::testing::AssertionResult JacobianMatchesNumeric(const ceres::CostFunction& cost,
                                                         const std::vector<const double*>& parameters,
                                                         double precision = 1e-7) {
  ceres::NumericDiffOptions numeric;
  const std::vector<const ceres::Manifold*>* no_manifolds = nullptr;
  ceres::GradientChecker checker(&cost, no_manifolds, numeric);
  ceres::GradientChecker::ProbeResults results;
  if (checker.Probe(parameters.data(), precision, &results)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << results.error_log;
}

}  // namespace octoarm::reconstruction
