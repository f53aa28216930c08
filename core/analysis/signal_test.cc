#include "core/analysis/signal.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/units.h"
#include "tests/testing/input_error.h"

namespace octoarm {
namespace {

std::vector<double> Sine(double frequency_hz, double rate_hz, int n) {
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) x[i] = std::sin(2 * kPi * frequency_hz * i / rate_hz);
  return x;
}

// Amplitude and phase of `y` against sin/cos at `frequency_hz`, over the middle half.
std::pair<double, double> Fit(const std::vector<double>& y, double frequency_hz, double rate_hz) {
  double s = 0, c = 0;
  const int n = static_cast<int>(y.size());
  const int begin = n / 4, end = begin + n / 2;
  for (int i = begin; i < end; ++i) {
    s += y[i] * std::sin(2 * kPi * frequency_hz * i / rate_hz);
    c += y[i] * std::cos(2 * kPi * frequency_hz * i / rate_hz);
  }
  s *= 2.0 / (end - begin);
  c *= 2.0 / (end - begin);
  return {std::hypot(s, c), std::atan2(c, s)};
}

TEST(Butterworth, MagnitudeIsTheButterworthResponse) {
  // Analogue Butterworth at the pre-warped frequency: |H| = 1 / sqrt(1 + (w/wc)^(2N)).
  for (int order : {1, 2, 3, 4}) {
    const ButterworthLowPass filter({1.0, order}, 100.0);
    EXPECT_NEAR(filter.Magnitude(0.0), 1.0, 1e-12);
    EXPECT_NEAR(filter.Magnitude(1.0), 1 / std::sqrt(2.0), 1e-12);
    for (double f : {0.3, 2.0, 5.0}) {
      const double ratio = std::tan(kPi * f / 100) / std::tan(kPi * 1.0 / 100);
      EXPECT_NEAR(filter.Magnitude(f), 1 / std::sqrt(1 + std::pow(ratio, 2 * order)), 1e-12) << order << " " << f;
    }
  }
}

TEST(Butterworth, FiltFiltHasZeroPhaseAndSquaredGain) {
  const double rate = 100;
  const ButterworthLowPass filter({1.0, 2}, rate);
  for (double f : {0.2, 1.0, 3.0}) {
    const auto [amplitude, phase] = Fit(filter.FiltFilt(Sine(f, rate, 4000)), f, rate);
    EXPECT_NEAR(amplitude, std::pow(filter.Magnitude(f), 2), 2e-3) << f;
    EXPECT_NEAR(phase, 0.0, 2e-3) << f;
  }
  // At the cutoff: two passes of -3 dB each, half the amplitude.
  EXPECT_NEAR(Fit(filter.FiltFilt(Sine(1.0, rate, 4000)), 1.0, rate).first, 0.5, 2e-3);
}

TEST(Butterworth, ConstantsPassUnchangedAndRampsAwayFromTheEnds) {
  // Steady-state start: a constant passes exactly, with no start-up transient.
  const std::vector<double> constant(40, 2.5);
  for (double value : LowPassZeroPhase(constant, 60.0)) EXPECT_NEAR(value, 2.5, 1e-12);
  // The forward lag of a line is undone by the backward pass: exact away from the ends.
  std::vector<double> ramp(600);
  for (int i = 0; i < 600; ++i) ramp[i] = 3.0 + 0.1 * i;
  const std::vector<double> filtered = LowPassZeroPhase(ramp, 60.0);
  for (int i = 200; i < 400; ++i) EXPECT_NEAR(filtered[i], ramp[i], 1e-6) << i;
}

TEST(Butterworth, BellStaysBellAndPeakStaysPut) {
  // A Gaussian bell of 0.3 s width at 100 Hz keeps its peak time under filtfilt.
  std::vector<double> bell(200);
  for (int i = 0; i < 200; ++i) bell[i] = std::exp(-0.5 * std::pow((i / 100.0 - 0.8) / 0.3, 2));
  const std::vector<double> filtered = LowPassZeroPhase(bell, 100.0);
  const auto peak = std::max_element(filtered.begin(), filtered.end()) - filtered.begin();
  EXPECT_NEAR(peak / 100.0, 0.8, 0.011);
}

TEST(Butterworth, RejectsCutoffAboveNyquist) {
  EXPECT_EQ(testing::InputErrorOf([] {
              ButterworthLowPass({30.0, 2}, 50.0);
            }),
            "low-pass: cutoff_hz: must be in (0, 25), got 30");
  EXPECT_EQ(testing::InputErrorOf([] { ButterworthLowPass({1.0, 0}, 50.0); }), "low-pass: order: must be >= 1, got 0");
}

}  // namespace
}  // namespace octoarm
