#pragma once
// A simulated (or reconstructed) arm over time: per-frame arrays sampled at
// the arc lengths `s` (base to tip). This is what simulation/ produces and
// compare/ and the synthetic renderer consume.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/frame_sequence.h"

namespace octoarm {

// One output frame. Every array has one entry per arc length of the owning
// trajectory's `s` grid.
struct ArmFrame {
  double t_s = 0.0;
  std::vector<double> x_m, y_m;                // centerline, lab frame.
  std::vector<double> theta_rad;               // tangent angle.
  std::vector<double> kappa_per_m;             // curvature theta_s.
  std::vector<double> u;                       // control couple u(s) [N m]; empty when passive.
  std::vector<double> vx_m_per_s, vy_m_per_s;  // material velocity r_t; empty when unknown.
  double s_bar_m = 0.0;                        // arc length closest to the target.
  Eigen::Vector2d target_m = Eigen::Vector2d::Zero();
  bool has_target = false;
};

struct ArmTrajectory {
  std::vector<double> s_m;  // arc lengths of every per-frame array, base to tip.
  std::vector<ArmFrame> frames;
};

// An arm over time whose frames need not be in memory: what the writers take.
struct ArmFrames {
  std::vector<double> s_m;
  FrameSequence<ArmFrame> frames;

  // The frames of `trajectory`, which must outlive the result.
  static ArmFrames Of(const ArmTrajectory& trajectory) {
    return {trajectory.s_m, FrameSequence<ArmFrame>::Of(trajectory.frames)};
  }
  // Every frame in memory at once (tests, short runs).
  ArmTrajectory Trajectory() const;
};

// The arm as a camera filming it at `times_s` records it: each frame's
// centerline, tangent angle and curvature linear in time, node by node,
// between the two frames around it (exact at the trajectory's own times,
// held at its first and last outside them), without velocities, so that
// whatever is measured of it comes from positions as a video's does. The
// rest of a frame (target, s_bar) is the earlier frame's. Requires frames.
ArmFrame FrameAt(const ArmTrajectory& trajectory, double t_s);

// The centerline point of `frame` at arc length s, linear between the
// nodes at arc lengths `s_m` (held at the ends).
Eigen::Vector2d PointAtArclength(const std::vector<double>& s_m, const ArmFrame& frame, double s);
ArmTrajectory FilmedAt(const ArmTrajectory& trajectory, const std::vector<double>& times_s);

// Remark 1: the couple u splits into the top and bottom longitudinal muscles,
// u_top = u 1{u >= 0}, u_bottom = u 1{u < 0}.
struct MuscleSplit {
  std::vector<double> top, bottom;
};
MuscleSplit SplitLongitudinalMuscles(const std::vector<double>& u);

}  // namespace octoarm
