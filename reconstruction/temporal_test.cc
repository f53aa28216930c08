#include "reconstruction/temporal.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

namespace octoarm::reconstruction {
namespace {

// (W + lambda D^T D)^-1 W, D the first-difference matrix: the smoother as a
// dense matrix, to check the fast paths against.
Eigen::MatrixXd DenseHat(const std::vector<double>& w, double lambda) {
  const int n = static_cast<int>(w.size());
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(n - 1, n);
  for (int t = 0; t + 1 < n; ++t) d(t, t) = -1, d(t, t + 1) = 1;
  const Eigen::MatrixXd weight = Eigen::Map<const Eigen::VectorXd>(w.data(), n).asDiagonal();
  return (weight + lambda * d.transpose() * d).inverse() * weight;
}

TEST(WhittakerSmooth, SolvesTheWeightedFirstDifferenceProblem) {
  std::mt19937 rng(3);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<double> y(12), w(12, 1.0);
  for (double& v : y) v = gauss(rng);
  w[4] = 0.0;
  w[7] = 0.5;
  const double lambda = 2.5;
  const std::vector<double> z = WhittakerSmooth(y, w, lambda);
  const Eigen::VectorXd expected = DenseHat(w, lambda) * Eigen::Map<const Eigen::VectorXd>(y.data(), 12);
  for (int t = 0; t < 12; ++t) EXPECT_NEAR(z[t], expected(t), 1e-12) << t;
  // A sample of weight 0 is the mean of its neighbours.
  EXPECT_NEAR(z[4], 0.5 * (z[3] + z[5]), 1e-12);
  // No smoothing returns the data.
  EXPECT_EQ(WhittakerSmooth(y, w, 0.0), y);
}

TEST(WhittakerHatTrace, EqualsTheTraceOfTheHatMatrix) {
  for (double lambda : {0.01, 0.3, 3.0, 100.0}) {
    EXPECT_NEAR(WhittakerHatTrace(9, lambda), DenseHat(std::vector<double>(9, 1.0), lambda).trace(), 1e-10) << lambda;
  }
}

// GCV evaluated with the dense hat matrix, over the same grid: the chosen
// lambda must be this brute-force minimum.
double BruteForceGcv(const std::vector<std::vector<double>>& series, int n) {
  double best = std::numeric_limits<double>::infinity(), best_lambda = 0.0;
  for (int step = 0; step <= 40; ++step) {
    const double lambda = std::pow(10.0, -2.0 + 4.0 * step / 40.0);
    const Eigen::MatrixXd hat = DenseHat(std::vector<double>(n, 1.0), lambda);
    double rss = 0.0;
    for (const std::vector<double>& y : series) {
      const Eigen::Map<const Eigen::VectorXd> v(y.data(), n);
      rss += (hat * v - v).squaredNorm();
    }
    const double gcv = n * rss / std::pow(n - hat.trace(), 2);
    if (gcv < best) best = gcv, best_lambda = lambda;
  }
  return best_lambda;
}

TEST(ChooseSmoothingByGcv, PicksTheMinimumOfGeneralisedCrossValidation) {
  std::mt19937 rng(5);
  std::normal_distribution<double> gauss(0.0, 0.05);
  const int n = 80;
  std::vector<std::vector<double>> series(3, std::vector<double>(n));
  for (int k = 0; k < 3; ++k) {
    for (int t = 0; t < n; ++t) series[k][t] = std::sin(2 * std::numbers::pi * t / 40.0 + k) + gauss(rng);
  }
  const double lambda = ChooseSmoothingByGcv(series, std::vector<double>(n, 1.0));
  EXPECT_GT(lambda, 0.01);
  EXPECT_LT(lambda, 100.0);
  EXPECT_DOUBLE_EQ(lambda, BruteForceGcv(series, n));
}

TEST(ChooseSmoothingByGcv, NoiseAroundAConstantIsSmoothedMoreThanASignal) {
  // The same noise on a constant and on a sinusoid of 40 samples' period:
  // the constant has nothing to lose by smoothing.
  std::mt19937 rng(7);
  std::normal_distribution<double> gauss(0.0, 0.05);
  const int n = 80;
  std::vector<std::vector<double>> constant(3, std::vector<double>(n)), signal = constant;
  for (int k = 0; k < 3; ++k) {
    for (int t = 0; t < n; ++t) {
      const double noise = gauss(rng);
      constant[k][t] = 1.0 + noise;
      signal[k][t] = std::sin(2 * std::numbers::pi * t / 40.0 + k) + noise;
    }
  }
  const std::vector<double> w(n, 1.0);
  const double smooth = ChooseSmoothingByGcv(constant, w);
  EXPECT_GE(smooth, 10.0);
  EXPECT_GT(smooth, 4 * ChooseSmoothingByGcv(signal, w));
  EXPECT_DOUBLE_EQ(smooth, BruteForceGcv(constant, n));
}

TEST(ChooseSmoothingByGcv, NoiseFreeDataAreNotSmoothed) {
  std::vector<double> y(60);
  for (int t = 0; t < 60; ++t) y[t] = std::sin(2 * std::numbers::pi * t / 30.0);
  EXPECT_EQ(ChooseSmoothingByGcv({y}, std::vector<double>(60, 1.0)), 0.0);
}

TEST(ChooseSmoothingByGcv, FewerThanThreeWeightedSamplesAreNotSmoothed) {
  EXPECT_EQ(ChooseSmoothingByGcv({{0.0, 1.0, 0.5, 2.0}}, {1.0, 0.0, 0.0, 1.0}), 0.0);
}

}  // namespace
}  // namespace octoarm::reconstruction
