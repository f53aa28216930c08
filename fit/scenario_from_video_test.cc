// The scenario a video starts, and its start, on an arm whose bend travels
// up at a known speed while its base turns.

#include "fit/scenario_from_video.h"

#include <gtest/gtest.h>

#include <cmath>

#include "fit/testing/travelling_bend.h"
#include "tests/testing/input_error.h"

namespace octoarm::fit {
namespace {

using octoarm::testing::InputErrorOf;
using testing::kFps;
using testing::TravellingBend;

TEST(ScenarioFromVideo, StartsFromTheFramesArmAndPrescribesItsBase) {
  const ArmTrajectory video = TravellingBend(0.06, 1.5, /*base_turn_rad_per_s=*/0.2);
  const Scenario scenario = ScenarioFromVideo(video, 0.31, Scenario{});
  // The first frame at or after 0.31 s is frame 10 (1/3 s).
  const ArmFrame& start = video.frames[10];
  ASSERT_EQ(scenario.initial.curvature.size(), video.s_m.size());
  for (std::size_t j = 0; j < video.s_m.size(); ++j) {
    EXPECT_EQ(scenario.initial.curvature[j].x(), video.s_m[j]);
    EXPECT_EQ(scenario.initial.curvature[j].y(), start.kappa_per_m[j]);
  }
  EXPECT_EQ(scenario.initial.base_angle_rad, start.theta_rad.front());
  ASSERT_TRUE(scenario.base_motion);
  const BaseMotion& motion = *scenario.base_motion;
  ASSERT_EQ(motion.angle.size(), video.frames.size() - 10);
  EXPECT_EQ(motion.angle.front().x(), 0.0);
  EXPECT_EQ(motion.angle.front().y(), start.theta_rad.front());
  // A steady turn of 0.2 rad/s passes the zero-phase low-pass within 3 %
  // (the filter's transient at the record's ends).
  EXPECT_NEAR(motion.AngleAt(1.0), start.theta_rad.front() + 0.2, 0.03 * 0.2);
  EXPECT_EQ(motion.PositionAt(0.5), Eigen::Vector2d::Zero());
  EXPECT_NEAR(scenario.time.duration_s, 1.5 - 1.0 / 3, 1e-12);
  EXPECT_NEAR(scenario.time.output_interval_s, 1 / kFps, 1e-12);
  EXPECT_EQ(StartFrameTime(video, 0.31), start.t_s);
}

TEST(ScenarioFromVideo, NeedsAFrameAfterTheStart) {
  const ArmTrajectory video = TravellingBend(0.06);
  EXPECT_EQ(InputErrorOf([&] { ScenarioFromVideo(video, 2.0, Scenario{}); }),
            "no reconstructed frame at or after the start time 2 s");
  EXPECT_EQ(InputErrorOf([&] { ScenarioFromVideo(video, 1.5, Scenario{}); }),
            "the video has no frame after the start time 1.5 s to fit");
}

TEST(MovementStartTime, IsTheLastFrameBeforeTheOnset) {
  // At rest for 0.6 s, then the bend travels: the filtered speed's onset
  // lies before 0.6 s (the zero-phase filter spreads the start).
  const ArmTrajectory video = TravellingBend(0.06, 2.0, 0, 0.6);
  const BendTrack bend = TrackBend(video);
  const double onset = compare::ExtractProfile(bend)->onset_s;
  const double start = MovementStartTime(video, bend);
  EXPECT_GT(onset, 0.2);
  EXPECT_LE(start, onset);
  EXPECT_GT(start + 1 / kFps, onset);
  EXPECT_NEAR(start * kFps, std::round(start * kFps), 1e-9);
  EXPECT_EQ(InputErrorOf([&] { MovementStartTime(video, BendTrack{}); }),
            "the video has no bend movement to fit (no bend segment of 3 or more frames)");
}

}  // namespace
}  // namespace octoarm::fit
