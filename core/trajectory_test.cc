#include "core/trajectory.h"

#include <gtest/gtest.h>

namespace octoarm {
namespace {

// Two frames of a three-node arm, 0.1 s apart, that shifts by 2 cm in x and
// doubles its curvature; with velocities and a couple, as a simulation has.
ArmTrajectory TwoFrames() {
  ArmTrajectory trajectory;
  trajectory.s_m = {0.0, 0.1, 0.2};
  for (int k = 0; k < 2; ++k) {
    ArmFrame frame;
    frame.t_s = 1.0 + 0.1 * k;
    frame.x_m = {0.02 * k, 0.1 + 0.02 * k, 0.2 + 0.02 * k};
    frame.y_m = {0.0, 0.0, 0.01};
    frame.theta_rad = {0.0, 0.05, 0.1 * (1 + k)};
    frame.kappa_per_m = {1.0 + k, 2.0 + 2 * k, 0.0};
    frame.vx_m_per_s = {0.2, 0.2, 0.2};
    frame.vy_m_per_s = {0.0, 0.0, 0.0};
    frame.u = {0.1, 0.0, 0.0};
    trajectory.frames.push_back(frame);
  }
  return trajectory;
}

TEST(FrameAt, IsExactAtTheFramesAndLinearBetweenThem) {
  const ArmTrajectory trajectory = TwoFrames();
  const ArmFrame at_second = FrameAt(trajectory, 1.1);
  EXPECT_EQ(at_second.x_m, trajectory.frames[1].x_m);
  EXPECT_EQ(at_second.kappa_per_m, trajectory.frames[1].kappa_per_m);
  const ArmFrame quarter = FrameAt(trajectory, 1.025);
  EXPECT_DOUBLE_EQ(quarter.t_s, 1.025);
  EXPECT_NEAR(quarter.x_m[1], 0.105, 1e-12);
  EXPECT_NEAR(quarter.theta_rad[2], 0.125, 1e-12);
  EXPECT_NEAR(quarter.kappa_per_m[1], 2.5, 1e-12);
}

TEST(FrameAt, HoldsTheEndsOutsideTheTrajectory) {
  const ArmTrajectory trajectory = TwoFrames();
  const ArmFrame before = FrameAt(trajectory, 0.5), after = FrameAt(trajectory, 2.0);
  EXPECT_EQ(before.x_m, trajectory.frames[0].x_m);
  EXPECT_EQ(after.x_m, trajectory.frames[1].x_m);
  EXPECT_DOUBLE_EQ(after.t_s, 2.0);
}

// A video records positions: what is measured of the filmed arm comes from
// them, not from the simulation's velocities or couple.
TEST(FilmedAt, RecordsPositionsOnly) {
  const ArmTrajectory filmed = FilmedAt(TwoFrames(), {1.0, 1.05, 1.1});
  ASSERT_EQ(filmed.frames.size(), 3u);
  EXPECT_EQ(filmed.s_m, TwoFrames().s_m);
  for (const ArmFrame& frame : filmed.frames) {
    EXPECT_TRUE(frame.vx_m_per_s.empty());
    EXPECT_TRUE(frame.vy_m_per_s.empty());
    EXPECT_TRUE(frame.u.empty());
  }
  EXPECT_NEAR(filmed.frames[1].x_m[0], 0.01, 1e-12);
}

}  // namespace
}  // namespace octoarm
