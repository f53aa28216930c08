#include "reconstruction/cost_functions/centerline_distance_cost.h"

#include <ceres/dynamic_autodiff_cost_function.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "reconstruction/cost_functions/gradient_check.h"

namespace octoarm::reconstruction {
namespace {

struct Evaluated {
  double r;
  std::vector<double> jacobian;
};

Evaluated Evaluate(const CenterlineDistanceCost& cost, const std::vector<double>& theta) {
  const double* blocks[] = {theta.data()};
  Evaluated e{0.0, std::vector<double>(theta.size())};
  double* jacobians[] = {e.jacobian.data()};
  EXPECT_TRUE(cost.Evaluate(blocks, &e.r, jacobians));
  return e;
}

// h = 1, two elements: (0,0) -> (1,0) -> (1,1); sqrt(w) = 3.
const std::vector<double> kL = {0.0, std::numbers::pi / 2};

TEST(CenterlineDistanceCost, PointBesideTheFirstElement) {
  // (0.5, 0.2): 0.2 above element 0, 0.5 from element 1. r = 3 * 0.2;
  // dr/dtheta_0 = -3 * t_0 . p = -1.5; element 1 does not matter.
  const CenterlineDistanceCost cost({0.5, 0.2}, 1.0, 2, 3.0);
  const Evaluated e = Evaluate(cost, kL);
  EXPECT_NEAR(e.r, 0.6, 1e-12);
  EXPECT_NEAR(e.jacobian[0], -1.5, 1e-12);
  EXPECT_NEAR(e.jacobian[1], 0.0, 1e-12);
}

TEST(CenterlineDistanceCost, PointBesideTheSecondElement) {
  // (0.7, 0.6): 0.3 left of element 1 (normal (-1, 0)): r = 3 * 0.3;
  // dr/dtheta_1 = -3 * t_1 . (p - x_1) = -3 * 0.6; turning element 0 moves
  // element 1 along itself: dr/dtheta_0 = -3 cos(pi/2) = 0.
  const CenterlineDistanceCost cost({0.7, 0.6}, 1.0, 2, 3.0);
  const Evaluated e = Evaluate(cost, kL);
  EXPECT_NEAR(e.r, 0.9, 1e-12);
  EXPECT_NEAR(e.jacobian[0], 0.0, 1e-12);
  EXPECT_NEAR(e.jacobian[1], -1.8, 1e-12);
}

TEST(CenterlineDistanceCost, TrackedLineLongerThanTheArmPullsAlongTheTipDirectionOnly) {
  // (1.2, 1.5) lies beyond the tip (1, 1): distance to the tip element's
  // line, -0.2 along (-1, 0), not the 0.54 to the tip node.
  const CenterlineDistanceCost cost({1.2, 1.5}, 1.0, 2, 3.0);
  EXPECT_NEAR(Evaluate(cost, kL).r, -0.6, 1e-12);
}

TEST(CenterlineDistanceCost, PointBeyondACornerIsAtItsDistanceToTheCorner) {
  // (1.2, -0.1) lies beyond the convex side of the corner (1, 0): both
  // elements' feet clamp to it. The distance to the corner, on the side of
  // both normals (below element 0, right of element 1): r = -3 sqrt(0.05),
  // not the distance to either element's line (0.1 or 0.2), which would jump
  // as the nearest element changes. Only theta_0 moves the corner, by
  // n_0 = (0, 1), away from the point: d|p - x_1|/dtheta_0 = 0.1 / sqrt(0.05),
  // dr/dtheta_0 = -3 times that.
  const CenterlineDistanceCost cost({1.2, -0.1}, 1.0, 2, 3.0);
  const Evaluated e = Evaluate(cost, kL);
  EXPECT_NEAR(e.r, -3 * std::sqrt(0.05), 1e-12);
  EXPECT_NEAR(e.jacobian[0], -0.3 / std::sqrt(0.05), 1e-12);
  EXPECT_NEAR(e.jacobian[1], 0.0, 1e-12);
  const std::vector<const double*> blocks = {kL.data()};
  EXPECT_TRUE(JacobianMatchesNumeric(cost, blocks));
  // Continuous across the corner's bisector, where the nearest element changes.
  for (double offset : {-1e-9, 1e-9}) {
    const Eigen::Vector2d p =
        Eigen::Vector2d(1, 0) + 0.1 * Eigen::Vector2d(1, -1).normalized() + offset * Eigen::Vector2d(1, 1).normalized();
    EXPECT_NEAR(Evaluate(CenterlineDistanceCost(p, 1.0, 2, 1.0), kL).r, -0.1, 1e-8);
  }
}

TEST(CenterlineDistanceCost, AnalyticJacobianMatchesNumericAndAutodiff) {
  const int n = 30;
  const double h = 0.01;
  std::vector<double> theta(n);
  for (int k = 0; k < n; ++k) theta[k] = 0.2 + 0.1 * k;  // an arc of radius 0.1 m
  // A point 3 mm off the middle of element 17 (s = 0.175).
  Eigen::Vector2d node = Eigen::Vector2d::Zero();
  for (int k = 0; k < 17; ++k) node += h * Eigen::Vector2d(std::cos(theta[k]), std::sin(theta[k]));
  const Eigen::Vector2d point = node + 0.5 * h * Eigen::Vector2d(std::cos(theta[17]), std::sin(theta[17])) +
                                0.003 * Eigen::Vector2d(-std::sin(theta[17]), std::cos(theta[17]));
  const CenterlineDistanceCost cost(point, h, n, 40.0);
  const std::vector<const double*> blocks = {theta.data()};
  EXPECT_TRUE(JacobianMatchesNumeric(cost, blocks));

  ceres::DynamicAutoDiffCostFunction<CenterlineDistanceCost, 8> autodiff(
      CenterlineDistanceCost::Create(point, h, n, 40.0));
  autodiff.AddParameterBlock(n);
  autodiff.SetNumResiduals(1);
  std::vector<double> jb(n);
  double* pb[] = {jb.data()};
  double rb = 0;
  ASSERT_TRUE(autodiff.Evaluate(blocks.data(), &rb, pb));
  const Evaluated e = Evaluate(cost, theta);
  EXPECT_NEAR(e.r, 40.0 * 0.003, 1e-12);
  EXPECT_NEAR(e.r, rb, 1e-12);
  int nonzero = 0;
  for (int k = 0; k < n; ++k) {
    EXPECT_NEAR(e.jacobian[k], jb[k], 1e-10) << k;
    nonzero += e.jacobian[k] != 0.0;
  }
  EXPECT_EQ(nonzero, 18);  // theta_0 .. theta_17 move the foot element.
}

}  // namespace
}  // namespace octoarm::reconstruction
