#include "reconstruction/bridging.h"

#include <gtest/gtest.h>

#include <vector>

namespace octoarm::reconstruction {
namespace {

FrameState State(double base, std::vector<double> theta) { return {base, std::move(theta)}; }

TEST(SelectOutputFrames, LeavesOutUnfittedFramesAtTheEndsAndBridgesThoseBetween) {
  const std::vector<bool> fitted = {false, false, true, true, false, false, true, false};
  const OutputFrames bridged = SelectOutputFrames(fitted, /*bridge=*/true);
  EXPECT_EQ(bridged.frames, (std::vector<int>{2, 3, 4, 5, 6}));
  EXPECT_EQ(bridged.bridged, (std::vector<bool>{false, false, true, true, false}));

  const OutputFrames left_out = SelectOutputFrames(fitted, /*bridge=*/false);
  EXPECT_EQ(left_out.frames, (std::vector<int>{2, 3, 6}));
  EXPECT_EQ(left_out.bridged, (std::vector<bool>{false, false, false}));
}

TEST(SelectOutputFrames, NothingFittedIsNothingOut) {
  EXPECT_TRUE(SelectOutputFrames({false, false, false}, true).frames.empty());
  EXPECT_TRUE(SelectOutputFrames({}, true).frames.empty());
}

TEST(BridgeStates, InterpolatesLinearlyInTimeBetweenTheNearestFittedFrames) {
  // Frames 1 and 2 not fitted, at uneven times: a quarter and three quarters
  // of the way from frame 0 (t = 0) to frame 3 (t = 0.4).
  const std::vector<double> t_s = {0.0, 0.1, 0.3, 0.4};
  const OutputFrames output = SelectOutputFrames({true, false, false, true}, true);
  ASSERT_EQ(output.bridged, (std::vector<bool>{false, true, true, false}));
  std::vector<FrameState> states = {State(0.0, {0.0, 1.0}), State(9.0, {9.0, 9.0}), State(9.0, {9.0, 9.0}),
                                    State(0.4, {2.0, -1.0})};
  BridgeStates(output, t_s, states);
  EXPECT_DOUBLE_EQ(states[1].base_angle_rad, 0.1);
  EXPECT_DOUBLE_EQ(states[1].theta_rad[0], 0.5);
  EXPECT_DOUBLE_EQ(states[1].theta_rad[1], 0.5);
  EXPECT_DOUBLE_EQ(states[2].base_angle_rad, 0.3);
  EXPECT_DOUBLE_EQ(states[2].theta_rad[0], 1.5);
  EXPECT_DOUBLE_EQ(states[2].theta_rad[1], -0.5);
  // The fitted frames are kept as fitted.
  EXPECT_EQ(states[0].theta_rad, (std::vector<double>{0.0, 1.0}));
  EXPECT_EQ(states[3].theta_rad, (std::vector<double>{2.0, -1.0}));
}

TEST(BridgeStates, EachGapUsesItsOwnNeighboursAndEqualTimesMeetHalfWay) {
  const std::vector<double> t_s = {0.0, 0.5, 1.0, 2.0, 2.0, 2.0};
  const OutputFrames output = SelectOutputFrames({true, false, true, true, false, true}, true);
  std::vector<FrameState> states = {State(0.0, {0.0}), State(0.0, {0.0}), State(1.0, {2.0}),
                                    State(3.0, {4.0}), State(0.0, {0.0}), State(5.0, {8.0})};
  BridgeStates(output, t_s, states);
  EXPECT_DOUBLE_EQ(states[1].base_angle_rad, 0.5);
  EXPECT_DOUBLE_EQ(states[1].theta_rad[0], 1.0);
  EXPECT_DOUBLE_EQ(states[4].base_angle_rad, 4.0);
  EXPECT_DOUBLE_EQ(states[4].theta_rad[0], 6.0);
}

}  // namespace
}  // namespace octoarm::reconstruction
