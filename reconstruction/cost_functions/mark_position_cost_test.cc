#include "reconstruction/cost_functions/mark_position_cost.h"

#include <ceres/dynamic_autodiff_cost_function.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "reconstruction/cost_functions/gradient_check.h"

namespace octoarm::reconstruction {
namespace {

TEST(MarkPositionCost, HandValueAndJacobianOnAnL) {
  // h = 1, theta = (0, pi/2, *): the mark at s = 1.5 sits at (1, 0.5).
  // Seen at (1, 0) with sqrt(chi_r) = 2: r = (0, 1);
  // dr/dtheta_0 = 2 * 1 * (0, 1), dr/dtheta_1 = 2 * 0.5 * (-1, 0).
  std::unique_ptr<MarkPositionCost> cost(MarkPositionCost::Create({1.0, 0.0}, 1.5, 1.0, 3, 2.0));
  ASSERT_EQ(cost->element(), 1);
  ASSERT_EQ(cost->parameter_block_sizes().size(), 1u);
  ASSERT_EQ(cost->parameter_block_sizes()[0], 3);
  const double theta[] = {0.0, std::numbers::pi / 2, 1.0};
  const double* parameters[] = {theta};
  double r[2], j[6];  // 2 x 3, row-major
  double* jacobians[] = {j};
  ASSERT_TRUE(cost->Evaluate(parameters, r, jacobians));
  EXPECT_NEAR(r[0], 0.0, 1e-12);
  EXPECT_NEAR(r[1], 1.0, 1e-12);
  EXPECT_NEAR(j[0], 0.0, 1e-12);   // d r_x / d theta_0
  EXPECT_NEAR(j[3], 2.0, 1e-12);   // d r_y / d theta_0
  EXPECT_NEAR(j[1], -1.0, 1e-12);  // d r_x / d theta_1
  EXPECT_NEAR(j[4], 0.0, 1e-12);
  EXPECT_EQ(j[2], 0.0);  // theta_2 lies beyond the mark
  EXPECT_EQ(j[5], 0.0);
}

TEST(MarkPositionCost, AnalyticJacobianMatchesNumericAndAutodiff) {
  const int n = 20;
  const double h = 0.01;
  std::vector<double> theta(n);
  for (int k = 0; k < n; ++k) theta[k] = 0.3 + 0.15 * k - 0.004 * k * k;
  std::unique_ptr<MarkPositionCost> cost(MarkPositionCost::Create({0.05, 0.08}, 0.137, h, n, 30.0));
  ASSERT_EQ(cost->element(), 13);
  const std::vector<const double*> blocks = {theta.data()};
  EXPECT_TRUE(JacobianMatchesNumeric(*cost, blocks));

  // The templated functor through DynamicAutoDiffCostFunction: same values.
  ceres::DynamicAutoDiffCostFunction<MarkPositionCost, 4> autodiff(
      MarkPositionCost::Create({0.05, 0.08}, 0.137, h, n, 30.0));
  autodiff.AddParameterBlock(n);
  autodiff.SetNumResiduals(2);
  std::vector<double> ja(2 * n), jb(2 * n);
  double* pa[] = {ja.data()};
  double* pb[] = {jb.data()};
  double ra[2], rb[2];
  ASSERT_TRUE(cost->Evaluate(blocks.data(), ra, pa));
  ASSERT_TRUE(autodiff.Evaluate(blocks.data(), rb, pb));
  EXPECT_NEAR(ra[0], rb[0], 1e-12);
  EXPECT_NEAR(ra[1], rb[1], 1e-12);
  for (std::size_t i = 0; i < ja.size(); ++i) EXPECT_NEAR(ja[i], jb[i], 1e-10) << i;
}

TEST(MarkPositionCost, MarkBeyondTheTipUsesTheLastElement) {
  // s = 2.5 on a rod of 2 elements of 1 m: the last element extended.
  std::unique_ptr<MarkPositionCost> cost(MarkPositionCost::Create({0.0, 0.0}, 2.5, 1.0, 2, 1.0));
  EXPECT_EQ(cost->element(), 1);
  const double theta[] = {0.0, 0.0};
  const double* parameters[] = {theta};
  double r[2];
  ASSERT_TRUE(cost->Evaluate(parameters, r, nullptr));
  EXPECT_NEAR(r[0], 2.5, 1e-12);
  EXPECT_NEAR(r[1], 0.0, 1e-12);
}

}  // namespace
}  // namespace octoarm::reconstruction
