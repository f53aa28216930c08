#include "reconstruction/temporal.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/statistics.h"

namespace octoarm::reconstruction {

namespace {

// The work arrays of the tridiagonal solve, kept between solves: a long
// recording's series are megabytes each, and allocating them anew for every
// candidate lambda costs more than the solve (fresh pages, zeroed by the
// kernel). The off-diagonals are all -lambda, so only the eliminated
// diagonal and right-hand side are stored.
struct WhittakerWork {
  std::vector<double> b, r;
};

// WhittakerSmooth into z.
void WhittakerSmoothInto(const std::vector<double>& y, const std::vector<double>& w, double lambda, WhittakerWork& work,
                         std::vector<double>& z) {
  const std::size_t n = y.size();
  if (n < 2 || lambda <= 0) {
    z = y;
    return;
  }
  std::vector<double>&b = work.b, &r = work.r;
  b.resize(n);
  r.resize(n);
  for (std::size_t t = 0; t < n; ++t) {
    b[t] = w[t] + lambda * ((t > 0) + (t + 1 < n));
    r[t] = w[t] * y[t];
  }
  for (std::size_t t = 1; t < n; ++t) {
    const double m = -lambda / b[t - 1];
    b[t] -= m * -lambda;
    r[t] -= m * r[t - 1];
  }
  z.resize(n);
  z[n - 1] = r[n - 1] / b[n - 1];
  for (std::size_t t = n - 1; t-- > 0;) z[t] = (r[t] + lambda * z[t + 1]) / b[t];
}

}  // namespace

std::vector<double> WhittakerSmooth(const std::vector<double>& y, const std::vector<double>& w, double lambda) {
  WhittakerWork work;
  std::vector<double> z;
  WhittakerSmoothInto(y, w, lambda, work, z);
  return z;
}

double WhittakerHatTrace(int n, double lambda) {
  double trace = 0.0;
  for (int j = 0; j < n; ++j) trace += 1.0 / (1.0 + lambda * (2.0 - 2.0 * std::cos(std::numbers::pi * j / n)));
  return trace;
}

double ChooseSmoothingByGcv(const std::vector<std::vector<double>>& series, const std::vector<double>& w) {
  return ChooseSmoothingByGcv(
      series.size(), [&series](std::size_t k, std::vector<double>& y) { y = series[k]; }, w);
}

double ChooseSmoothingByGcv(std::size_t count, const std::function<void(std::size_t, std::vector<double>&)>& series,
                            const std::vector<double>& w) {
  const int n = static_cast<int>(std::count_if(w.begin(), w.end(), [](double weight) { return weight > 0; }));
  constexpr int kSteps = 40;  // lambda from 10^-2 to 10^2: tau from dt/10 to 10 dt.
  if (n <= 2) return 0.0;
  // Each series is fetched once and smoothed at every candidate; the sums
  // run over the series in order for each candidate.
  std::vector<double> rss(kSteps + 1, 0.0), y, z;
  WhittakerWork work;
  for (std::size_t k = 0; k < count; ++k) {
    series(k, y);
    for (int step = 0; step <= kSteps; ++step) {
      WhittakerSmoothInto(y, w, std::pow(10.0, -2.0 + 4.0 * step / kSteps), work, z);
      for (std::size_t i = 0; i < y.size(); ++i) rss[step] += w[i] * (z[i] - y[i]) * (z[i] - y[i]);
    }
  }
  double best = std::numeric_limits<double>::infinity(), lambda = 0.0;
  int best_step = -1;
  for (int step = 0; step <= kSteps; ++step) {
    const double candidate = std::pow(10.0, -2.0 + 4.0 * step / kSteps);
    const double gcv = GeneralisedCrossValidation(n, rss[step], WhittakerHatTrace(n, candidate));
    if (gcv < best) {
      best = gcv;
      lambda = candidate;
      best_step = step;
    }
  }
  return best_step == 0 ? 0.0 : lambda;
}

}  // namespace octoarm::reconstruction
