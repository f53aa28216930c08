// Reconstruction over tracked frames read back from a file (as `octoarm
// reconstruct` reads a long recording) against the same track in memory.

#include <gtest/gtest.h>

#include <optional>
#include <vector>

#include "core/frame_spool.h"
#include "reconstruction/reconstruction.h"
#include "reconstruction/testing/synthetic_track.h"

namespace octoarm {
namespace {

using reconstruction::ReconstructionResult;

void ExpectSameFrame(const ArmFrame& a, const ArmFrame& b, std::size_t k) {
  EXPECT_EQ(a.t_s, b.t_s) << k;
  EXPECT_EQ(a.x_m, b.x_m) << k;
  EXPECT_EQ(a.y_m, b.y_m) << k;
  EXPECT_EQ(a.theta_rad, b.theta_rad) << k;
  EXPECT_EQ(a.kappa_per_m, b.kappa_per_m) << k;
}

// The travelling bend with frames to bridge, marker arc lengths to estimate
// and the temporal smoothing chosen by GCV: every step of the stage runs.
reconstruction::testing::SyntheticTrack Synth() {
  reconstruction::testing::TravellingBendOptions o;
  o.invalid_frames = {0, 60, 61, 62, 150};
  return reconstruction::testing::MakeTravellingBendTrack(o);
}

RodParameters Rod() {
  RodParameters rod;
  rod.length_m = 0.2;
  return rod;
}

TEST(ReconstructionStream, FramesFromASpoolFileGiveTheResultOfTheTrackInMemory) {
  const auto synth = Synth();
  const ReconstructionResult in_memory = reconstruction::Reconstruct(synth.track, Rod(), {}, std::nullopt);
  std::optional<ReconstructionResult> spooled;
  {
    TrackedFrameSpool spool;
    for (const TrackedFrame& frame : synth.track.frames) spool.Add(frame);
    spooled = reconstruction::Reconstruct(spool.Frames(), Rod(), {}, std::nullopt);
  }  // the spool is gone: the result holds what its frames are made of.
  const ReconstructionResult& result = *spooled;
  EXPECT_EQ(result.summary.frames_fitted, 146);
  EXPECT_EQ(result.summary.frames_bridged, 3);
  EXPECT_EQ(result.summary.frames_skipped, 2);
  EXPECT_EQ(result.summary.chi_c_n_per_m, in_memory.summary.chi_c_n_per_m);
  EXPECT_EQ(result.summary.chi_r_n_per_m, in_memory.summary.chi_r_n_per_m);
  EXPECT_EQ(result.summary.centerline_noise_m, in_memory.summary.centerline_noise_m);
  EXPECT_EQ(result.summary.mark_noise_m, in_memory.summary.mark_noise_m);
  EXPECT_EQ(result.summary.marker_arclengths_m, in_memory.summary.marker_arclengths_m);
  EXPECT_GT(result.summary.temporal_smoothing_s, 0.0);
  EXPECT_EQ(result.summary.temporal_smoothing_s, in_memory.summary.temporal_smoothing_s);
  EXPECT_EQ(result.summary.fit_rms_m, in_memory.summary.fit_rms_m);
  EXPECT_EQ(result.summary.termination, in_memory.summary.termination);
  EXPECT_EQ(result.frame_index, in_memory.frame_index);
  EXPECT_EQ(result.bridged, in_memory.bridged);
  EXPECT_EQ(result.bend.s_m, in_memory.bend.s_m);
  EXPECT_EQ(result.bend.speed_filtered_m_per_s, in_memory.bend.speed_filtered_m_per_s);
  EXPECT_EQ(result.bend.material_speed_m_per_s, in_memory.bend.material_speed_m_per_s);
  EXPECT_EQ(result.bend.peak_speed_m_per_s, in_memory.bend.peak_speed_m_per_s);
  EXPECT_EQ(result.arm.s_m, in_memory.arm.s_m);
  const ArmTrajectory expected = in_memory.arm.Trajectory();
  ASSERT_EQ(result.arm.frames.size(), 149u);
  ASSERT_EQ(expected.frames.size(), 149u);
  std::size_t visited = 0;
  result.arm.frames.ForEach([&](std::size_t k, const ArmFrame& frame) {
    ExpectSameFrame(frame, expected.frames[k], k);
    ++visited;
  });
  EXPECT_EQ(visited, 149u);
}

TEST(ReconstructionStream, TheOutputFramesReplayAlikeAndOutliveMovesAndCopies) {
  const auto synth = Synth();
  ReconstructionResult result = reconstruction::Reconstruct(synth.track, Rod(), {}, std::nullopt);
  const ArmTrajectory first = result.arm.Trajectory();
  const ArmFrames copy = result.arm;
  const ReconstructionResult moved = std::move(result);
  const ArmTrajectory second = moved.arm.Trajectory(), third = copy.Trajectory();
  ASSERT_EQ(first.frames.size(), 149u);
  ASSERT_EQ(second.frames.size(), first.frames.size());
  ASSERT_EQ(third.frames.size(), first.frames.size());
  for (std::size_t k = 0; k < first.frames.size(); ++k) {
    ExpectSameFrame(second.frames[k], first.frames[k], k);
    ExpectSameFrame(third.frames[k], first.frames[k], k);
  }
  // The frames are the fitted arm: the first output frame is input frame 1,
  // at its time, with N + 1 nodes from its tracked base.
  EXPECT_EQ(moved.frame_index.front(), 1);
  EXPECT_EQ(first.frames.front().t_s, synth.track.frames[1].t_s);
  EXPECT_EQ(first.frames.front().x_m.size(), 101u);
  EXPECT_NEAR(first.frames.front().x_m.front(), synth.track.frames[1].centerline_m.front().x(), 0.002);
}

}  // namespace
}  // namespace octoarm
