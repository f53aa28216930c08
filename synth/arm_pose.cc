#include <algorithm>
#include <cmath>
#include <optional>

#include "core/analysis/bend.h"
#include "synth/renderer.h"

namespace octoarm::synth {
namespace {

ArmPose PoseOf(const ArmFrame& frame, const std::vector<double>& s_m) {
  ArmPose pose;
  pose.t_s = frame.t_s;
  pose.s_m = s_m;
  pose.x_m = frame.x_m;
  pose.y_m = frame.y_m;
  pose.kappa_per_m = frame.kappa_per_m;
  pose.kappa_per_m.resize(s_m.size(), 0.0);
  return pose;
}

}  // namespace

std::vector<double> VideoFrameTimes(const ArmTrajectory& trajectory, double fps) {
  std::vector<double> times;
  if (trajectory.frames.empty() || !(fps > 0)) return times;
  const double first = trajectory.frames.front().t_s;
  const double last = trajectory.frames.back().t_s;
  // The small slack keeps a last frame that lands on the end up to rounding.
  const int count = static_cast<int>(std::floor((last - first) * fps + 1e-9)) + 1;
  times.reserve(count);
  for (int k = 0; k < count; ++k) times.push_back(first + k / fps);
  return times;
}

ArmPose InterpolatePose(const ArmTrajectory& trajectory, double t_s) {
  return PoseOf(FrameAt(trajectory, t_s), trajectory.s_m);
}

Eigen::Vector2d PointAt(const ArmPose& pose, double s_m) {
  const std::vector<double>& s = pose.s_m;
  if (s_m <= s.front()) return {pose.x_m.front(), pose.y_m.front()};
  if (s_m >= s.back()) return {pose.x_m.back(), pose.y_m.back()};
  const std::size_t i = std::upper_bound(s.begin(), s.end(), s_m) - s.begin() - 1;
  const double w = (s_m - s[i]) / (s[i + 1] - s[i]);
  return {(1 - w) * pose.x_m[i] + w * pose.x_m[i + 1], (1 - w) * pose.y_m[i] + w * pose.y_m[i + 1]};
}

BendPoint FindBendPoint(const ArmPose& pose) {
  BendPoint bend;
  // core/analysis/bend's peak, so truth and the pipeline locate a bend alike.
  if (const std::optional<CurvaturePeak> peak = InteriorCurvaturePeak(pose.s_m, pose.kappa_per_m)) {
    bend.s_m = peak->s_m;
    bend.kappa_per_m = peak->kappa_per_m;
  } else {
    // The largest |kappa| sits at an end node: report that node.
    std::size_t best = 0;
    for (std::size_t i = 1; i < pose.kappa_per_m.size(); ++i) {
      if (std::abs(pose.kappa_per_m[i]) > std::abs(pose.kappa_per_m[best])) best = i;
    }
    bend.s_m = pose.s_m[best];
    bend.kappa_per_m = pose.kappa_per_m[best];
  }
  bend.position_m = PointAt(pose, bend.s_m);
  return bend;
}

}  // namespace octoarm::synth
