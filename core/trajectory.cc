#include "core/trajectory.h"

#include <algorithm>

#include "core/polyline.h"

namespace octoarm {

ArmTrajectory ArmFrames::Trajectory() const {
  ArmTrajectory trajectory{s_m, {}};
  trajectory.frames.reserve(frames.size());
  frames.ForEach([&](std::size_t, const ArmFrame& frame) { trajectory.frames.push_back(frame); });
  return trajectory;
}

ArmFrame FrameAt(const ArmTrajectory& trajectory, double t_s) {
  const std::vector<ArmFrame>& frames = trajectory.frames;
  const auto after = std::upper_bound(frames.begin(), frames.end(), t_s,
                                      [](double t, const ArmFrame& frame) { return t < frame.t_s; });
  ArmFrame frame = after == frames.begin() ? frames.front() : *(after - 1);
  frame.vx_m_per_s.clear();
  frame.vy_m_per_s.clear();
  frame.u.clear();
  frame.kappa_per_m.resize(trajectory.s_m.size(), 0.0);
  frame.t_s = t_s;
  if (after == frames.begin() || after == frames.end()) return frame;
  const ArmFrame& b = *after;
  const double w = (t_s - (after - 1)->t_s) / (b.t_s - (after - 1)->t_s);
  if (w == 0) return frame;
  auto blend = [w](std::vector<double>& into, const std::vector<double>& other) {
    for (std::size_t i = 0; i < into.size() && i < other.size(); ++i) into[i] = (1 - w) * into[i] + w * other[i];
  };
  blend(frame.x_m, b.x_m);
  blend(frame.y_m, b.y_m);
  blend(frame.theta_rad, b.theta_rad);
  blend(frame.kappa_per_m, b.kappa_per_m);
  return frame;
}

ArmTrajectory FilmedAt(const ArmTrajectory& trajectory, const std::vector<double>& times_s) {
  ArmTrajectory filmed{trajectory.s_m, {}};
  filmed.frames.reserve(times_s.size());
  for (double t : times_s) filmed.frames.push_back(FrameAt(trajectory, t));
  return filmed;
}

MuscleSplit SplitLongitudinalMuscles(const std::vector<double>& u) {
  MuscleSplit split;
  split.top.reserve(u.size());
  split.bottom.reserve(u.size());
  for (double value : u) {
    split.top.push_back(value >= 0.0 ? value : 0.0);
    split.bottom.push_back(value < 0.0 ? value : 0.0);
  }
  return split;
}

Eigen::Vector2d PointAtArclength(const std::vector<double>& s_m, const ArmFrame& frame, double s) {
  return {InterpolateLinear(s_m, frame.x_m, s), InterpolateLinear(s_m, frame.y_m, s)};
}

}  // namespace octoarm
