#pragma once
// Which input frames the output holds, and the arm in the frames tracking
// could not use (private to the stage).

#include <vector>

#include "reconstruction/smoother.h"

namespace octoarm::reconstruction {

struct OutputFrames {
  std::vector<int> frames;    // input frame indices, in input order.
  std::vector<bool> bridged;  // per output frame: interpolated, not fitted.
};

// Every fitted frame, and with `bridge` every frame between the first and
// the last fitted one. Frames before the first or after the last fitted one
// are left out either way: there is nothing to interpolate between, and
// holding the nearest fit would show a moving arm standing still (and a
// bend that waits, then jumps).
OutputFrames SelectOutputFrames(const std::vector<bool>& fitted, bool bridge);

// The state of a bridged frame: linear in time between the nearest fitted
// frames before and after it (base angle and element angles); half way when
// the two share a time. t_s and states are per input frame.
void BridgeStates(const OutputFrames& output, const std::vector<double>& t_s, std::vector<FrameState>& states);

}  // namespace octoarm::reconstruction
