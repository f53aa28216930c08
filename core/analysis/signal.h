#pragma once
// Zero-phase low-pass filtering of sampled profiles (bend speeds of the
// simulation and of the video), one implementation for both sides so their
// profiles are comparable. The paper low-passes bend velocities at 1 Hz; the
// authors' code uses a 2nd-order Butterworth run forward and backward
// (scipy's filtfilt), reproduced here.

#include <vector>

namespace octoarm {

struct LowPassOptions {
  double cutoff_hz = 1.0;  // -3 dB frequency of one pass (the paper's 1 Hz).
  int order = 2;           // Butterworth order (the authors' 2).
};

// A digital Butterworth low-pass (bilinear transform with pre-warping) as a
// cascade of second-order sections.
class ButterworthLowPass {
 public:
  // Throws InputError unless 0 < cutoff < sample_rate / 2 and order >= 1.
  ButterworthLowPass(const LowPassOptions& options, double sample_rate_hz);

  // One causal pass, starting from the steady state of the first sample.
  std::vector<double> Forward(const std::vector<double>& signal) const;
  // Forward and backward passes over an odd extension of the ends (as
  // scipy.signal.filtfilt with its default padding): zero phase, gain |H|^2.
  std::vector<double> FiltFilt(const std::vector<double>& signal) const;

  // |H(f)| of one pass.
  double Magnitude(double frequency_hz) const;

 private:
  struct Section {
    double b0, b1, b2, a1, a2;  // y = b0 x + b1 x' + b2 x'' - a1 y' - a2 y''
  };
  std::vector<Section> sections_;
  double sample_rate_hz_;
  int order_;
};

// Zero-phase low-pass of a uniformly sampled signal; returns the signal
// unchanged when it has fewer than 2 samples.
std::vector<double> LowPassZeroPhase(const std::vector<double>& signal, double sample_rate_hz,
                                     const LowPassOptions& options = {});

}  // namespace octoarm
