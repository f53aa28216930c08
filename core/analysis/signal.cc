#include "core/analysis/signal.h"

#include <algorithm>
#include <cmath>
#include <complex>

#include "core/check.h"
#include "core/units.h"

namespace octoarm {

ButterworthLowPass::ButterworthLowPass(const LowPassOptions& options, double sample_rate_hz)
    : sample_rate_hz_(sample_rate_hz), order_(options.order) {
  const OptionsCheck check("low-pass");
  check.Positive("sample_rate_hz", sample_rate_hz)
      .Between("cutoff_hz", options.cutoff_hz, 0, sample_rate_hz / 2)
      .AtLeast("order", options.order, 1);
  // Pre-warped analogue cutoff: the digital filter is -3 dB exactly at cutoff_hz.
  const double k = std::tan(kPi * options.cutoff_hz / sample_rate_hz);
  for (int pair = 0; pair < options.order / 2; ++pair) {
    // Analogue pole pair at angle (2 pair + 1) pi / (2 order) from the imaginary axis.
    const double q = 1.0 / (2.0 * std::sin((2 * pair + 1) * kPi / (2.0 * options.order)));
    const double norm = 1.0 / (1.0 + k / q + k * k);
    const double b0 = k * k * norm;
    sections_.push_back({b0, 2 * b0, b0, 2 * (k * k - 1) * norm, (1 - k / q + k * k) * norm});
  }
  if (options.order % 2 == 1) {
    const double b0 = k / (1 + k);
    sections_.push_back({b0, b0, 0.0, (k - 1) / (k + 1), 0.0});
  }
}

std::vector<double> ButterworthLowPass::Forward(const std::vector<double>& signal) const {
  std::vector<double> y = signal;
  if (y.empty()) return y;
  for (const Section& s : sections_) {
    // Transposed direct form II, started in its steady state for a constant
    // input equal to the first sample (scipy's lfilter_zi); DC gain is 1.
    double z1 = (1 - s.b0) * y[0];
    double z2 = (s.b2 - s.a2) * y[0];
    for (double& value : y) {
      const double x = value;
      const double out = s.b0 * x + z1;
      z1 = s.b1 * x - s.a1 * out + z2;
      z2 = s.b2 * x - s.a2 * out;
      value = out;
    }
  }
  return y;
}

std::vector<double> ButterworthLowPass::FiltFilt(const std::vector<double>& signal) const {
  const int n = static_cast<int>(signal.size());
  if (n < 2) return signal;
  // scipy's default padding: 3 (order + 1) samples, at most n - 1.
  const int pad = std::min(3 * (order_ + 1), n - 1);
  std::vector<double> extended;
  extended.reserve(n + 2 * pad);
  for (int i = pad; i >= 1; --i) extended.push_back(2 * signal[0] - signal[i]);
  extended.insert(extended.end(), signal.begin(), signal.end());
  for (int i = n - 2; i >= n - 1 - pad; --i) extended.push_back(2 * signal[n - 1] - signal[i]);
  std::vector<double> y = Forward(extended);
  std::reverse(y.begin(), y.end());
  y = Forward(y);
  std::reverse(y.begin(), y.end());
  return std::vector<double>(y.begin() + pad, y.begin() + pad + n);
}

double ButterworthLowPass::Magnitude(double frequency_hz) const {
  const std::complex<double> z = std::polar(1.0, 2 * kPi * frequency_hz / sample_rate_hz_);
  const std::complex<double> zi = 1.0 / z;
  std::complex<double> h = 1.0;
  for (const Section& s : sections_) {
    h *= (s.b0 + s.b1 * zi + s.b2 * zi * zi) / (1.0 + s.a1 * zi + s.a2 * zi * zi);
  }
  return std::abs(h);
}

std::vector<double> LowPassZeroPhase(const std::vector<double>& signal, double sample_rate_hz,
                                     const LowPassOptions& options) {
  if (signal.size() < 2) return signal;
  return ButterworthLowPass(options, sample_rate_hz).FiltFilt(signal);
}

}  // namespace octoarm
