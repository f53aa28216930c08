#include "reconstruction/cost_functions/smoothness_cost.h"

#include <gtest/gtest.h>

#include <memory>

#include "reconstruction/cost_functions/gradient_check.h"

namespace octoarm::reconstruction {
namespace {

TEST(SmoothnessCost, ConstantCurvatureCostsNothing) {
  // kappa_left = (1 - 0) / 0.5 = 2, kappa_right = (3 - 1) / 1 = 2.
  std::unique_ptr<ceres::CostFunction> cost(SmoothnessCost::Create(4.0, 0.5, 1.0, 1.0));
  const double a = 0, b = 1, c = 3;
  const double* parameters[] = {&a, &b, &c};
  double r = 1;
  ASSERT_TRUE(cost->Evaluate(parameters, &r, nullptr));
  EXPECT_NEAR(r, 0.0, 1e-12);
}

TEST(SmoothnessCost, HandValueAndJacobian) {
  // kappa 2 -> 3 over ds = 1: r = sqrt(4 * 1) * 1 / 1 = 2;
  // dr/da = 2 * (1/0.5) = 4, dr/db = -2 * (1/1 + 1/0.5) = -6, dr/dc = 2.
  std::unique_ptr<ceres::CostFunction> cost(SmoothnessCost::Create(4.0, 0.5, 1.0, 1.0));
  const double a = 0, b = 1, c = 4;
  const double* parameters[] = {&a, &b, &c};
  double r = 0, ja = 0, jb = 0, jc = 0;
  double* jacobians[] = {&ja, &jb, &jc};
  ASSERT_TRUE(cost->Evaluate(parameters, &r, jacobians));
  EXPECT_NEAR(r, 2.0, 1e-12);
  EXPECT_NEAR(ja, 4.0, 1e-12);
  EXPECT_NEAR(jb, -6.0, 1e-12);
  EXPECT_NEAR(jc, 2.0, 1e-12);
  EXPECT_TRUE(JacobianMatchesNumeric(*cost, {&a, &b, &c}));
}

}  // namespace
}  // namespace octoarm::reconstruction
