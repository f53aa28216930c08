#pragma once
// A hand-built arm trajectory for the tests that film it (synth) and track
// it: a bend that forms and travels from base to tip, in the style of the
// paper's bend formation, with the base optionally moving and turning.

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <functional>
#include <vector>

#include "core/trajectory.h"

namespace octoarm::testing {

// The base's motion over the clip: it translates by `shift_m` (lab frame)
// and its tangent turns by `turn_rad`, both linear in time.
struct BaseMotion {
  Eigen::Vector2d shift_m = Eigen::Vector2d::Zero();
  double turn_rad = 0;
};

// The arm's frame on the grid `s_m` whose curvature is `kappa_per_m(s)`,
// from a base at (x, y) with tangent angle `theta` (lab frame): the midpoint
// rule, each node from the tangent half a step on.
inline ArmFrame ArmFromCurvature(const std::vector<double>& s_m, const std::function<double(double)>& kappa_per_m,
                                 double x, double y, double theta) {
  ArmFrame frame;
  for (std::size_t i = 0; i < s_m.size(); ++i) {
    const double kappa = kappa_per_m(s_m[i]);
    frame.x_m.push_back(x);
    frame.y_m.push_back(y);
    frame.theta_rad.push_back(theta);
    frame.kappa_per_m.push_back(kappa);
    const double ds = i + 1 < s_m.size() ? s_m[i + 1] - s_m[i] : 0.0;
    const double theta_mid = theta + 0.5 * kappa * ds;
    x += ds * std::cos(theta_mid);
    y += ds * std::sin(theta_mid);
    theta += kappa * ds;
  }
  return frame;
}

// 101 nodes over `length_m`, base to tip.
inline std::vector<double> ArcLengthGrid(double length_m) {
  std::vector<double> s_m;
  for (int i = 0; i <= 100; ++i) s_m.push_back(length_m * i / 100);
  return s_m;
}

// How the bend travels along the arm: at a steady speed, or with the
// bell-shaped speed of the paper's bend propagation (6 p (1 - p) of the mean,
// p the fraction of the clip), which a speed profile's correlation can tell
// from noise.
enum class BendTravel { kSteady, kBellShaped };

// The travelling bump of curvature: its peak [1/m] and its width (the
// Gaussian's 1/e half-width) as a fraction of the arm's length.
struct BendBump {
  double peak_per_m = 14.0;
  double width_fraction = 0.15;
};

// An arm whose curvature grows in time and propagates from base to tip (a
// bend), in the style of the paper's bend formation: kappa(s, t) is the
// bump travelling from s = 0.2 L to 0.8 L plus a mild uniform bend growing
// to 2 1/m; lab frame, base at 0 unless `base` moves it.
inline ArmTrajectory BendingArm(double length_m, double duration_s, double dt_s, const BaseMotion& base = {},
                                BendTravel travel = BendTravel::kSteady, const BendBump& bump = {}) {
  ArmTrajectory trajectory;
  trajectory.s_m = ArcLengthGrid(length_m);
  for (double t = 0; t <= duration_s + 1e-9; t += dt_s) {
    const double p = t / duration_s;
    const double travelled = travel == BendTravel::kSteady ? p : p * p * (3 - 2 * p);
    const double centre = length_m * (0.2 + 0.6 * travelled);
    auto kappa = [&](double s) {
      return bump.peak_per_m * std::exp(-std::pow((s - centre) / (bump.width_fraction * length_m), 2)) + 2.0 * p;
    };
    ArmFrame frame =
        ArmFromCurvature(trajectory.s_m, kappa, base.shift_m.x() * p, base.shift_m.y() * p, base.turn_rad * p);
    frame.t_s = t;
    trajectory.frames.push_back(std::move(frame));
  }
  return trajectory;
}

}  // namespace octoarm::testing
