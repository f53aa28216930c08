#include "core/statistics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace octoarm {
namespace {

TEST(Median, OddEvenAndEmpty) {
  EXPECT_EQ(Median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_EQ(Median({4.0, 1.0, 3.0, 2.0}), 2.5);
  EXPECT_EQ(Median({7.0}), 7.0);
  EXPECT_TRUE(std::isnan(Median({})));
}

TEST(MadSigma, IsTheStandardDeviationOfGaussianQuantilesAndIgnoresAnOutlier) {
  // The quartiles of N(0, 1) are +-0.6745: a sample of them and 0 has MAD 0.6745.
  EXPECT_NEAR(MadSigma({-0.6745, 0.0, 0.6745}), 1.0, 1e-4);
  // Deviations 1, 1, 0, 1, 1 about the median 10, whatever the outlier's size.
  EXPECT_NEAR(MadSigma({9.0, 11.0, 10.0, 9.0, 1e6}), kMadToSigma, 1e-12);
  EXPECT_TRUE(std::isnan(MadSigma({})));
}

TEST(PearsonCorrelation, LinearTiesAreOneAndMinusOneAndUndefinedIsZero) {
  EXPECT_NEAR(PearsonCorrelation({1, 2, 3, 4}, {3, 5, 7, 9}), 1.0, 1e-15);
  EXPECT_NEAR(PearsonCorrelation({1, 2, 3, 4}, {4, 3, 2, 1}), -1.0, 1e-15);
  // Deviations (-1, 0, 1) against (1, -2, 1): orthogonal.
  EXPECT_NEAR(PearsonCorrelation({1, 2, 3}, {1, -2, 1}), 0.0, 1e-15);
  EXPECT_EQ(PearsonCorrelation({1, 2, 3}, {5, 5, 5}), 0.0);  // no spread
  EXPECT_EQ(PearsonCorrelation({1, 2}, {1, 2}), 0.0);        // too few pairs
}

TEST(GeneralisedCrossValidation, IsLeaveOneOutForAProjectionOntoTheMean) {
  // The mean of n data is a projection with tr H = 1 and equal leverages
  // 1/n, where GCV equals leave-one-out cross-validation: each datum
  // predicted by the mean of the others misses by n/(n-1) times its
  // residual, so the mean squared miss is n RSS / (n-1)^2.
  const std::vector<double> y = {1.0, 4.0, 2.0, 7.0, 6.0};
  const double n = 5.0, mean = 4.0;
  double rss = 0.0, leave_one_out = 0.0;
  for (double v : y) {
    rss += (v - mean) * (v - mean);
    const double others = (n * mean - v) / (n - 1);
    leave_one_out += (v - others) * (v - others) / n;
  }
  EXPECT_NEAR(GeneralisedCrossValidation(n, rss, 1.0), leave_one_out, 1e-12);
  // An interpolating smoother leaves nothing to cross-validate.
  EXPECT_TRUE(std::isinf(GeneralisedCrossValidation(n, 0.0, n)));
}

}  // namespace
}  // namespace octoarm
