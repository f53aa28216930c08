#include "reconstruction/cost_functions/rod_prior_cost.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <random>
#include <vector>

#include "core/error.h"
#include "core/random.h"
#include "reconstruction/cost_functions/gradient_check.h"

namespace octoarm::reconstruction {
namespace {

// The elastic term at the base and at node 1 and one smoothness term, on
// 3 elements of h = 0.5; finalised.
void AddThreeTerms(RodPriorCost& cost) {
  cost.AddElastic(ElasticCost(1.0, 0.25, 0.25), -1, 0);
  cost.AddElastic(ElasticCost(4.0, 0.5, 0.5), 0, 1);
  cost.AddSmoothness(SmoothnessCost(2.0, 0.5, 0.5, 0.5), 0, 1, 2);
  cost.Finalize();
}

TEST(RodPriorCost, CostAndCurvatureOfTheSinglePointTerms) {
  // Base angle 0.1, elements (0.3, 0.8, 1.0) of h = 0.5:
  // elastic at the base, EI 1, spacing/Voronoi 0.25: r = sqrt(0.25) * 0.2 / 0.25 = 0.4,
  //   row (base, t0, t1, t2) = (-2, 2, 0, 0);
  // elastic at node 1, EI 4, h: r = sqrt(2) * 0.5 / 0.5 = sqrt(2), row sqrt(2) (0, -2, 2, 0);
  // smoothness (chi_u 2) on elements 0..2: kappa 1 -> 0.4 over 0.5:
  //   r = sqrt(2 * 0.5) * (-0.6) / 0.5 = -1.2, row (0, 4, -8, 4).
  // Cost 1/2 (0.16 + 2 + 1.44) = 1.8.
  RodPriorCost cost(3);
  AddThreeTerms(cost);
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

// The three terms above on a rest shape: the residuals measure the
// departure from it, so the rest shape itself costs nothing and a state
// rotated rigidly from it costs what the angles' differences cost.
TEST(RodPriorCost, MeasuresTheDepartureFromTheRestShape) {
  RodPriorCost cost(3);
  AddThreeTerms(cost);
  // The state of the test above as the rest shape, less 0.1 everywhere.
  cost.SetRest({0.0, 0.2, 0.7, 0.9});
  const double base = 0.1;
  const std::vector<double> theta = {0.3, 0.8, 1.0};
  const double* parameters[] = {&base, theta.data()};
  double r[4];
  ASSERT_TRUE(cost.Evaluate(parameters, r, nullptr));
  double half_sum = 0;
  for (double v : r) half_sum += 0.5 * v * v;
  // Only the ridge sees a rotation: 1/2 1e-12 x 72 (the largest diagonal)
  // x 4 x 0.1^2 = 1.4e-12, against 1.8 for the same state on a straight rest.
  EXPECT_LT(half_sum, 1e-11);
  EXPECT_TRUE(JacobianMatchesNumeric(cost, {&base, theta.data()}));
  EXPECT_THROW(cost.SetRest({0.0, 0.2}), InputError);
}

// Rest shapes drawn at temperature tau^2 are draws from the prior's
// Gaussian exp(-J / tau^2): their cost J is tau^2 / 2 times a chi-square
// with one degree of freedom per residual but the rigid rotation's (N of
// N + 1). Over 4000 draws of a 40-element rod the mean of J / tau^2 is
// N / 2 = 20 within 4 standard errors (sqrt(N / 2 / 4000) = 0.07), and
// its variance N / 2 = 20 within 10 %.
TEST(RodPriorCost, RestShapesDrawnFromItsResidualsFollowThePrior) {
  constexpr int kElements = 40, kDraws = 4000;
  const double h = 0.005, tau = 0.03;
  RodPriorCost prior(kElements);
  prior.AddElastic(ElasticCost(2e-4, 0.5 * h, 0.5 * h), -1, 0);
  for (int k = 1; k < kElements; ++k) prior.AddElastic(ElasticCost(2e-4 * (1 - 0.01 * k), h, h), k - 1, k);
  for (int k = 1; k + 1 < kElements; ++k) prior.AddSmoothness(SmoothnessCost(1e-7, h, h, h), k - 1, k, k + 1);
  prior.Finalize();
  std::mt19937_64 rng(3);
  double sum = 0, squares = 0;
  for (int d = 0; d < kDraws; ++d) {
    Eigen::VectorXd white(kElements + 1);
    for (Eigen::Index i = 0; i < white.size(); ++i) white(i) = tau * GaussianDraw(rng);
    const Eigen::VectorXd x = prior.AnglesOfResiduals(white);
    EXPECT_NEAR(x.mean(), 0.0, 1e-9);
    const double base = x(0);
    const std::vector<double> theta(x.data() + 1, x.data() + x.size());
    const double* parameters[] = {&base, theta.data()};
    std::vector<double> r(kElements + 1);
    ASSERT_TRUE(prior.Evaluate(parameters, r.data(), nullptr));
    double j = 0;
    for (double v : r) j += 0.5 * v * v;
    sum += j / (tau * tau);
    squares += (j / (tau * tau)) * (j / (tau * tau));
  }
  const double mean = sum / kDraws, variance = squares / kDraws - mean * mean;
  EXPECT_NEAR(mean, 0.5 * kElements, 4 * std::sqrt(0.5 * kElements / kDraws));
  EXPECT_NEAR(variance, 0.5 * kElements, 0.1 * 0.5 * kElements);
}

}  // namespace
}  // namespace octoarm::reconstruction
