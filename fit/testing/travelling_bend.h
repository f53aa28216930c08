#pragma once
// Test helper: arms whose fit is known, a curvature bump that travels up
// the arm at a speed (the "parameter"), measured by the same bend tracking
// as the video.

#include <algorithm>
#include <cmath>

#include "core/trajectory.h"
#include "fit/cost.h"

namespace octoarm::fit::testing {

constexpr double kLength = 0.2;
constexpr int kNodes = 41;
constexpr double kFps = 30;

// kappa(s, t) = 60 exp(-(s - c(t))^2 / (2 0.015^2)), c = 0.05 + speed t,
// centerline integrated from the base at `base` with base angle
// `base_angle(t)`.
inline ArmTrajectory TravellingBend(double speed_m_per_s, double duration_s = 1.5, double base_turn_rad_per_s = 0,
                                    double rest_s = 0) {
  ArmTrajectory arm;
  for (int i = 0; i < kNodes; ++i) arm.s_m.push_back(kLength * i / (kNodes - 1));
  const double ds = kLength / (kNodes - 1);
  for (int k = 0; k <= static_cast<int>(duration_s * kFps); ++k) {
    ArmFrame frame;
    frame.t_s = k / kFps;
    const double center = 0.05 + speed_m_per_s * std::max(0.0, frame.t_s - rest_s);
    double theta = base_turn_rad_per_s * frame.t_s, x = 0, y = 0;
    for (int i = 0; i < kNodes; ++i) {
      const double s = arm.s_m[static_cast<std::size_t>(i)];
      const double kappa = 60 * std::exp(-std::pow(s - center, 2) / (2 * 0.015 * 0.015));
      if (i > 0) {
        const double previous = frame.kappa_per_m.back();
        const double next_theta = theta + 0.5 * (previous + kappa) * ds;
        x += std::cos(0.5 * (theta + next_theta)) * ds;
        y += std::sin(0.5 * (theta + next_theta)) * ds;
        theta = next_theta;
      }
      frame.kappa_per_m.push_back(kappa);
      frame.theta_rad.push_back(theta);
      frame.x_m.push_back(x);
      frame.y_m.push_back(y);
    }
    arm.frames.push_back(frame);
  }
  return arm;
}

inline FitCostOptions Weights(double path, double profile, double kappa, double centerline) {
  FitCostOptions options;
  options.weights = {path, profile, kappa, centerline};
  return options;
}

}  // namespace octoarm::fit::testing
