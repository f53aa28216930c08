#include "reconstruction/cost_functions/elastic_cost.h"

#include <gtest/gtest.h>

#include <memory>

#include "reconstruction/cost_functions/gradient_check.h"

namespace octoarm::reconstruction {
namespace {

TEST(ElasticCost, HandValueAndJacobian) {
  // EI 2 N m^2 over a Voronoi length 0.5 m, angles 0.25 m apart:
  // r = sqrt(2 * 0.5) * (0.6 - 0.1) / 0.25 = 2; dr/dtheta_a = -4, dr/dtheta_b = 4.
  std::unique_ptr<ceres::CostFunction> cost(ElasticCost::Create(2.0, 0.5, 0.25));
  const double a = 0.1, b = 0.6;
  const double* parameters[] = {&a, &b};
  double r = 0, ja = 0, jb = 0;
  double* jacobians[] = {&ja, &jb};
  ASSERT_TRUE(cost->Evaluate(parameters, &r, jacobians));
  EXPECT_NEAR(r, 2.0, 1e-12);
  EXPECT_NEAR(ja, -4.0, 1e-12);
  EXPECT_NEAR(jb, 4.0, 1e-12);
  EXPECT_TRUE(JacobianMatchesNumeric(*cost, {&a, &b}));
}

TEST(ElasticCost, ZeroForAStraightElementPair) {
  std::unique_ptr<ceres::CostFunction> cost(ElasticCost::Create(3.0, 0.01, 0.01));
  const double a = 1.3, b = 1.3;
  const double* parameters[] = {&a, &b};
  double r = 1;
  ASSERT_TRUE(cost->Evaluate(parameters, &r, nullptr));
  EXPECT_EQ(r, 0.0);
}

}  // namespace
}  // namespace octoarm::reconstruction
