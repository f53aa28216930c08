#include "core/trajectory.h"

namespace octoarm {

ArmTrajectory ArmFrames::Trajectory() const {
  ArmTrajectory trajectory{s_m, {}};
  trajectory.frames.reserve(frames.size());
  frames.ForEach([&](std::size_t, const ArmFrame& frame) { trajectory.frames.push_back(frame); });
  return trajectory;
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

}  // namespace octoarm
