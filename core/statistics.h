#pragma once
// Robust location and scale of a sample, shared by the stages that estimate
// noise from their own data (tracking's tip check, reconstruction's weights).

#include <vector>

namespace octoarm {

// 1.4826 x the median absolute deviation is the standard deviation of
// Gaussian data.
inline constexpr double kMadToSigma = 1.4826;

// The median (the mean of the two middle values for an even count); NaN
// for an empty sample.
double Median(std::vector<double> values);

// The q-quantile (q in [0, 1]), linear between order statistics; NaN for
// an empty sample.
double Quantile(std::vector<double> values, double q);

// The median of the steps between successive values (a series' sampling
// interval, robust to a few gaps); 0 for fewer than two values.
double MedianStep(const std::vector<double>& values);

// kMadToSigma x the median absolute deviation about the median: a standard
// deviation that a minority of outliers does not move. NaN when empty.
double MadSigma(const std::vector<double>& values);

// Pearson's correlation coefficient of paired samples; 0 when either has no
// spread or there are fewer than 3 pairs (undefined, and no evidence either way).
double PearsonCorrelation(const std::vector<double>& x, const std::vector<double>& y);

// Generalised cross-validation of a linear smoother of n data (Craven and
// Wahba 1979): n RSS / (n - tr H)^2, H its hat matrix; infinite when
// tr H >= n (nothing is left to cross-validate).
double GeneralisedCrossValidation(double n, double rss, double hat_trace);

}  // namespace octoarm
