#include "reconstruction/cost_functions/rod_prior_cost.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "reconstruction/cost_functions/gradient_check.h"

namespace octoarm::reconstruction {
namespace {

TEST(RodPriorCost, CostAndCurvatureOfTheSinglePointTerms) {
  // Base angle 0.1, elements (0.3, 0.8, 1.0) of h = 0.5:
  // elastic at the base, EI 1, spacing/Voronoi 0.25: r = sqrt(0.25) * 0.2 / 0.25 = 0.4,
  //   row (base, t0, t1, t2) = (-2, 2, 0, 0);
  // elastic at node 1, EI 4, h: r = sqrt(2) * 0.5 / 0.5 = sqrt(2), row sqrt(2) (0, -2, 2, 0);
  // smoothness (chi_u 2) on elements 0..2: kappa 1 -> 0.4 over 0.5:
  //   r = sqrt(2 * 0.5) * (-0.6) / 0.5 = -1.2, row (0, 4, -8, 4).
  // Cost 1/2 (0.16 + 2 + 1.44) = 1.8.
  RodPriorCost cost(3);
  cost.AddElastic(ElasticCost(1.0, 0.25, 0.25), -1, 0);
  cost.AddElastic(ElasticCost(4.0, 0.5, 0.5), 0, 1);
  cost.AddSmoothness(SmoothnessCost(2.0, 0.5, 0.5, 0.5), 0, 1, 2);
  cost.Finalize();
  ASSERT_EQ(cost.num_residuals(), 4);
  const double base = 0.1;
  const std::vector<double> theta = {0.3, 0.8, 1.0};
  const double* parameters[] = {&base, theta.data()};
  double r[4], jb[4], jt[12];
  double* jacobians[] = {jb, jt};
  ASSERT_TRUE(cost.Evaluate(parameters, r, jacobians));
  double half_sum = 0;
  for (double v : r) half_sum += 0.5 * v * v;
  EXPECT_NEAR(half_sum, 1.8, 1e-9);

  // J^T J is the Gauss-Newton matrix of the three rows above.
  Eigen::Matrix<double, 3, 4> a;
  a << -2, 2, 0, 0, 0, -2 * std::sqrt(2.0), 2 * std::sqrt(2.0), 0, 0, 4, -8, 4;
  Eigen::Matrix4d j;
  for (int row = 0; row < 4; ++row) {
    j(row, 0) = jb[row];
    for (int c = 0; c < 3; ++c) j(row, c + 1) = jt[row * 3 + c];
  }
  const Eigen::Matrix4d expected = a.transpose() * a;
  EXPECT_LT((j.transpose() * j - expected).norm(), 1e-9 * expected.norm());
  EXPECT_TRUE(JacobianMatchesNumeric(cost, {&base, theta.data()}));
}

}  // namespace
}  // namespace octoarm::reconstruction
