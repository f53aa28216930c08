#pragma once
// A hand-built arm trajectory for the tests that film it (synth) and track
// it: a bend that forms and travels from base to tip, in the style of the
// paper's bend formation, with the base optionally moving and turning.

#include <Eigen/Core>
#include <cmath>

#include "core/trajectory.h"

namespace octoarm::testing {

// The base's motion over the clip: it translates by `shift_m` (lab frame)
// and its tangent turns by `turn_rad`, both linear in time.
struct BaseMotion {
  Eigen::Vector2d shift_m = Eigen::Vector2d::Zero();
  double turn_rad = 0;
};

// How the bend travels along the arm: at a steady speed, or with the
// bell-shaped speed of the paper's bend propagation (6 p (1 - p) of the mean,
// p the fraction of the clip), which a speed profile's correlation can tell
// from noise.
enum class BendTravel { kSteady, kBellShaped };

// An arm whose curvature grows in time and propagates from base to tip (a
// bend), in the style of the paper's bend formation; lab frame, base at 0
// unless `base` moves it.
// The travelling bump of curvature: its peak [1/m] and its width (the
// Gaussian's 1/e half-width) as a fraction of the arm's length.
struct BendBump {
  double peak_per_m = 14.0;
  double width_fraction = 0.15;
};

inline ArmTrajectory BendingArm(double length_m, double duration_s, double dt_s, const BaseMotion& base = {},
                                BendTravel travel = BendTravel::kSteady, const BendBump& bump = {}) {
  ArmTrajectory trajectory;
  const int nodes = 101;
  for (int i = 0; i < nodes; ++i) trajectory.s_m.push_back(length_m * i / (nodes - 1));
  for (double t = 0; t <= duration_s + 1e-9; t += dt_s) {
    ArmFrame frame;
    frame.t_s = t;
    const double progress = t / duration_s;
    double theta = base.turn_rad * progress, x = base.shift_m.x() * progress, y = base.shift_m.y() * progress;
    const double ds = length_m / (nodes - 1);
    for (int i = 0; i < nodes; ++i) {
      const double s = trajectory.s_m[i];
      // kappa(s, t): a bump of 14 1/m travelling from s = 0.2 L to 0.8 L, plus a mild uniform bend.
      const double p = t / duration_s;
      const double travelled = travel == BendTravel::kSteady ? p : p * p * (3 - 2 * p);
      const double centre = length_m * (0.2 + 0.6 * travelled);
      const double kappa = bump.peak_per_m * std::exp(-std::pow((s - centre) / (bump.width_fraction * length_m), 2)) +
                           2.0 * t / duration_s;
      frame.x_m.push_back(x);
      frame.y_m.push_back(y);
      frame.theta_rad.push_back(theta);
      frame.kappa_per_m.push_back(kappa);
      // Midpoint rule: the next node from the tangent half a step on.
      const double theta_mid = theta + 0.5 * kappa * ds;
      x += ds * std::cos(theta_mid);
      y += ds * std::sin(theta_mid);
      theta += kappa * ds;
    }
    trajectory.frames.push_back(std::move(frame));
  }
  return trajectory;
}

}  // namespace octoarm::testing
