#include "core/trajectory.h"

namespace octoarm {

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
