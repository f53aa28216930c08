#include "reconstruction/bridging.h"

#include <algorithm>

namespace octoarm::reconstruction {
namespace {

// a + fraction (b - a), angle by angle, and the base position.
FrameState Interpolate(const FrameState& a, const FrameState& b, double fraction) {
  FrameState state = a;
  state.base_angle_rad += fraction * (b.base_angle_rad - a.base_angle_rad);
  state.base_m += fraction * (b.base_m - a.base_m);
  for (std::size_t k = 0; k < state.theta_rad.size(); ++k) {
    state.theta_rad[k] += fraction * (b.theta_rad[k] - a.theta_rad[k]);
  }
  return state;
}

}  // namespace

OutputFrames SelectOutputFrames(const std::vector<bool>& fitted, bool bridge) {
  OutputFrames output;
  const auto first = std::find(fitted.begin(), fitted.end(), true);
  if (first == fitted.end()) return output;
  const int begin = static_cast<int>(first - fitted.begin());
  const int end = static_cast<int>(fitted.rend() - std::find(fitted.rbegin(), fitted.rend(), true));
  for (int f = begin; f < end; ++f) {
    if (!fitted[f] && !bridge) continue;
    output.frames.push_back(f);
    output.bridged.push_back(!fitted[f]);
  }
  return output;
}

void BridgeStates(const OutputFrames& output, const std::vector<double>& t_s, std::vector<FrameState>& states) {
  const int n = static_cast<int>(output.frames.size());
  for (int i = 0; i < n; ++i) {
    if (!output.bridged[i]) continue;
    // The output holds every fitted frame, and bridged ones only between two.
    int before = i - 1, after = i + 1;
    while (output.bridged[before]) --before;
    while (output.bridged[after]) ++after;
    const int f = output.frames[i], f0 = output.frames[before], f1 = output.frames[after];
    const double t0 = t_s[f0], t1 = t_s[f1];
    const double fraction = t1 > t0 ? (t_s[f] - t0) / (t1 - t0) : 0.5;
    states[f] = Interpolate(states[f0], states[f1], fraction);
  }
}

}  // namespace octoarm::reconstruction
