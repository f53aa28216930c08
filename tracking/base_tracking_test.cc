// Base tracking (tracking/base_tracking.h) on made-up passes: the line in
// time through noisy bases, the filled and extrapolated track, the base
// jumps and their reason, the axis evidence, the first pass's frames kept
// and the decision that drives the passes.

#include "tracking/base_tracking.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace octoarm::tracking {
namespace {

// A base moving at constant velocity [px per frame].
Eigen::Vector2d Line(int index) { return Eigen::Vector2d(200.0 + 1.5 * index, 100.0 - 0.5 * index); }

TEST(LineInTime, RecoversTheLineThroughNoisyBases) {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.3);
  std::vector<std::pair<int, Eigen::Vector2d>> points;
  for (int index = 0; index <= 20; ++index)
    points.emplace_back(index, Line(index) + Eigen::Vector2d(noise(rng), noise(rng)));
  // 21 points of 0.3 px scatter: the line within 0.3 px at their middle
  // (its standard error there is 0.07 px), within 0.6 px 10 frames beyond.
  EXPECT_LT((*LineInTime(points, 10) - Line(10)).norm(), 0.3);
  EXPECT_LT((*LineInTime(points, 30) - Line(30)).norm(), 0.6);
  // One frame gives no line.
  EXPECT_FALSE(LineInTime({{4, Line(4)}, {4, Line(5)}}, 4).has_value());
}

TEST(BaseTrack, LinearBetweenMeasuredFramesHeldOrExtrapolatedBeyond) {
  BaseTrack track;
  for (int index = 10; index <= 30; index += 4) track.Add(index, Line(index));
  EXPECT_LT((track.At(12) - Line(12)).norm(), 1e-9);
  EXPECT_LT((track.At(13) - Line(13)).norm(), 1e-9);
  EXPECT_EQ(track.At(2), Line(10));
  EXPECT_EQ(track.At(40), Line(30));
  EXPECT_LT((track.Extrapolated(2) - Line(2)).norm(), 1e-9);
  EXPECT_LT((track.Extrapolated(40) - Line(40)).norm(), 1e-9);
  EXPECT_EQ(track.size(), 6u);
}

// `count` frames ok with their tracked base ends on Line(), in a pass whose
// counts say so.
Pass TrackedPass(int count) {
  Pass pass;
  for (int index = 0; index < count; ++index) {
    FrameFacts facts;
    facts.index = index;
    facts.ok = true;
    facts.base_px = Line(index);
    facts.tracked_base_px = facts.base_px;
    facts.base_source = "tracked";
    pass.facts.push_back(facts);
  }
  pass.summary.frames = pass.summary.ok_frames = count;
  return pass;
}

// On a clean path the limit is its floor, a pixel: a base end 5 px off
// is flagged with its distance and the limit; the frames around it, whose
// lines it pulls by a sixth of that, are not.
TEST(BaseJumps, FlagsAJumpBeyondTheLimitWithItsReason) {
  Pass pass = TrackedPass(40);
  pass.facts[20].base_px += Eigen::Vector2d(3.0, 4.0);
  pass.facts[20].tip_cut = true;
  pass.summary.tips_cut = 1;
  const std::map<std::size_t, std::string> jumps = BaseJumps(pass.facts);
  ASSERT_EQ(jumps.size(), 1u);
  ASSERT_EQ(jumps.count(20), 1u);
  EXPECT_EQ(jumps.at(20),
            std::string(kBaseJumpReason) +
                ": 5.0 px from the line through the 6 frames around (limit 1.0 px, 6 times their scatter)");
  MarkBaseJumps(jumps, pass);
  EXPECT_FALSE(pass.facts[20].ok);
  EXPECT_EQ(pass.facts[20].reason_key, kBaseJumpReason);
  EXPECT_EQ(pass.summary.ok_frames, 39);
  EXPECT_EQ(pass.summary.reasons.at(kBaseJumpReason), 1);
  EXPECT_EQ(pass.summary.tips_cut, 0);
}

TEST(BaseJumps, NoneWithinTheLimit) {
  Pass pass = TrackedPass(40);
  pass.facts[20].base_px += Eigen::Vector2d(0.6, 0.7);  // 0.92 px, under the 1-px floor.
  EXPECT_TRUE(BaseJumps(pass.facts).empty());
  // Frames not ok or seeded elsewhere are no tracked ends.
  pass.facts[20].base_px += Eigen::Vector2d(30.0, 0.0);
  pass.facts[20].base_source = "mark";
  EXPECT_TRUE(BaseJumps(pass.facts).empty());
}

// Noisy ends of 0.3 px per axis: the limit is 6 scatters, a jump of 10 px
// is flagged, and every frame not next to it passes.
TEST(BaseJumps, TheLimitFollowsTheScatter) {
  Pass pass = TrackedPass(60);
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.3);
  for (FrameFacts& frame : pass.facts) frame.base_px += Eigen::Vector2d(noise(rng), noise(rng));
  pass.facts[30].base_px += Eigen::Vector2d(0.0, 10.0);
  const std::map<std::size_t, std::string> jumps = BaseJumps(pass.facts);
  ASSERT_EQ(jumps.count(30), 1u);
  for (const auto& [position, reason] : jumps) EXPECT_LE(std::abs(static_cast<int>(position) - 30), 3) << reason;
  const std::string& reason = jumps.at(30);
  const double limit = std::stod(reason.substr(reason.find("limit ") + 6));
  EXPECT_GT(limit, 1.0);
  EXPECT_LT(limit, 4.0);
}

// Facts of frames seeded at base_px whose arm's axis passes `offset_px`
// from it, the arm's radius there 5 px.
std::vector<FrameFacts> AxisFacts(const std::vector<double>& offsets_px) {
  std::vector<FrameFacts> facts;
  for (std::size_t k = 0; k < offsets_px.size(); ++k) {
    FrameFacts frame;
    frame.index = static_cast<int>(k);
    frame.ok = true;
    frame.base_axis_offset_px = offsets_px[k];
    frame.tracked_base_radius_px = 5.0;
    frame.base_source = "session";
    facts.push_back(frame);
  }
  return facts;
}

TEST(AxisEvidence, MotionWhenFiveFramesInARowLieOffTheArm) {
  Pass still;
  still.facts = AxisFacts({1, 2, 9, 1, 2, 9, 1, 2, 9, 1});  // single frames off the axis: noise.
  const AxisEvidence on_axis = AxisEvidenceOf(still);
  EXPECT_EQ(on_axis.frames, 10);
  EXPECT_EQ(on_axis.radius_px, 5.0);
  EXPECT_EQ(on_axis.displacement_px, 2.0);
  EXPECT_FALSE(AxisShowsMotion(on_axis));

  Pass moving;
  moving.facts = AxisFacts({1, 2, 6, 7, 8, 9, 8, 2, 1, 1});
  const AxisEvidence off_axis = AxisEvidenceOf(moving);
  EXPECT_EQ(off_axis.displacement_px, 8.0);
  EXPECT_TRUE(AxisShowsMotion(off_axis));

  // No arm measured at base_px: motion only when some frame lost it.
  AxisEvidence none;
  EXPECT_FALSE(AxisShowsMotion(none));
  none.lost = true;
  EXPECT_TRUE(AxisShowsMotion(none));
}

TEST(FillBases, UnmeasuredBasesFilledFromTheMeasuredOnes) {
  std::vector<FrameFacts> facts = TrackedPass(6).facts;
  facts[1].ok = false;  // its tracked end is not a measurement.
  facts[4].base_source = "mark";
  facts[5].base_source = "filled";
  const BaseTrack measured = FillBases(facts);
  EXPECT_EQ(facts[1].base_source, "filled");
  EXPECT_EQ(facts[0].base_source, "tracked");
  EXPECT_EQ(measured.size(), 4u);  // frames 0, 2, 3, 4.
  EXPECT_LT((measured.At(1) - Line(1)).norm(), 1e-9);
  EXPECT_EQ(measured.At(5), Line(4));
}

// The pass at base_px and a later pass: where the first tracked a frame ok
// with the arm's axis within a radius of base_px and the later did not, the
// first's frame takes its place, with its facts and counts.
TEST(KeepFramesOfTheFirstPass, FramesThePassAtBasePxTrackedAndTheLaterLost) {
  Pass first;
  first.facts = AxisFacts({1, 1, 1, 8, 1, 1});  // frame 3: the axis 8 px off, beyond the radius.
  first.facts[5].ok = false;
  first.summary.ok_frames = 5;
  for (const FrameFacts& facts : first.facts) {
    TrackedFrame frame;
    frame.index = facts.index;
    frame.ok = facts.ok;
    frame.base_source = "session";
    first.frames->Add(frame);
  }
  Pass later = TrackedPass(6);
  for (std::size_t k : {2, 3, 5}) {
    later.facts[k].ok = false;
    later.facts[k].reason_key = "arm not found";
  }
  later.facts[2].decode_error = true;
  later.summary.ok_frames = 3;
  later.summary.reasons["arm not found"] = 3;
  later.summary.decode_errors = 1;
  const std::map<std::size_t, TrackedFrame> kept = KeepFramesOfTheFirstPass(first, later);
  ASSERT_EQ(kept.size(), 1u);
  ASSERT_EQ(kept.count(2), 1u);
  EXPECT_EQ(kept.at(2).index, 2);
  EXPECT_EQ(kept.at(2).base_source, "session");
  EXPECT_TRUE(later.facts[2].ok);
  EXPECT_EQ(later.facts[2].base_source, "session");
  EXPECT_FALSE(later.facts[3].ok);
  EXPECT_EQ(later.summary.ok_frames, 4);
  EXPECT_EQ(later.summary.reasons.at("arm not found"), 2);
  EXPECT_EQ(later.summary.decode_errors, 0);
}

// A made-up video of `count` frames: the pass seeded at base_px finds the
// arm's axis `offset_px` off it and tracks `still_ok` frames; a pass seeded
// at tracked ends tracks `tracked_ok` frames (the first ones). Counts the
// passes and their seeds.
struct MadeUpVideo {
  int count = 10;
  double offset_px = 8;
  int still_ok = 6;
  int tracked_ok = 10;
  std::vector<std::string> seeds;  // the source of each pass's seed at frame 0: "session" or "tracked".

  Pass Run(const std::function<BaseSeed(int)>& seed_of) {
    const bool track = seed_of(0).track;
    seeds.push_back(track ? "tracked" : seed_of(0).source);
    Pass pass;
    for (int index = 0; index < count; ++index) {
      const BaseSeed seed = seed_of(index);
      TrackedFrame frame;
      frame.index = index;
      frame.ok = index < (track ? tracked_ok : still_ok);
      frame.reason = frame.ok ? "" : "arm not found";
      frame.base_px = track ? Line(index) : seed.px;
      frame.base_source = track ? "tracked" : seed.source;
      frame.centerline_px = {frame.base_px, frame.base_px + Eigen::Vector2d(50, 0)};
      pass.frames->Add(frame);
      FrameFacts facts{index,
                       frame.ok,
                       !frame.ok,
                       Line(index),
                       5.0,
                       offset_px,
                       frame.base_px,
                       frame.base_source,
                       frame.ok ? "" : "arm not found"};
      pass.facts.push_back(facts);
      ++pass.summary.frames;
      if (frame.ok) {
        ++pass.summary.ok_frames;
      } else {
        ++pass.summary.reasons["arm not found"];
      }
    }
    return pass;
  }
};

Session MadeUpSession(BaseMode base) {
  Session session;
  session.meters_per_pixel = 0.001;
  session.base_px = Line(0) + Eigen::Vector2d(0, 8);
  session.base = base;
  return session;
}

TrackedVideo TrackMadeUp(const Session& session, MadeUpVideo& video) {
  return TrackBase(session, nullptr, {}, TrackingOptions{}, cv::Size(640, 480), "",
                   [&](const std::function<BaseSeed(int)>& seed_of, const std::string&) { return video.Run(seed_of); });
}

// Under auto, base_px off the arm's axis: a second pass from the tracked
// ends, chosen since it tracks more; its frames start at their tracked base
// ends, in lab metres.
TEST(TrackBase, TheBaseMovesWhenTheAxisSaysSoAndTheTrackedPassTracksMore) {
  MadeUpVideo video;
  const TrackedVideo tracked = TrackMadeUp(MadeUpSession(BaseMode::kAuto), video);
  EXPECT_EQ(video.seeds, (std::vector<std::string>{"session", "tracked"}));
  const TrackingSummary& summary = tracked.summary;
  EXPECT_TRUE(summary.base_moves);
  EXPECT_EQ(summary.base_decision.test, BaseEvidence::kAxis);
  EXPECT_EQ(summary.base_decision.displacement_px, 8.0);
  EXPECT_EQ(summary.base_decision.displacement_radii, 8.0 / 5.0);
  EXPECT_EQ(summary.ok_frames, 10);
  EXPECT_EQ(summary.base_sources.at("tracked"), 10);
  EXPECT_EQ(summary.base_direction_source, "image +x");
  ASSERT_EQ(tracked.frames.size(), 10u);
  tracked.frames.ForEach([&](std::size_t k, const TrackedFrame& frame) {
    EXPECT_EQ(frame.base_px, Line(static_cast<int>(k)));
    ASSERT_EQ(frame.centerline_m.size(), 2u);
    EXPECT_NEAR((frame.centerline_m[1] - frame.centerline_m[0]).norm(), 0.05, 1e-12);
  });
}

// The pass at base_px is chosen: under auto when a moving base would track
// less than the still one did (after a second pass) or base_px lies on the
// arm's axis (no second pass); for a fixed base whatever the axis says.
TEST(TrackBase, ThePassAtBasePxChosen) {
  struct Case {
    const char* what;
    BaseMode mode;
    double offset_px;
    int tracked_ok;
    std::size_t passes;
    BaseEvidence test;
  };
  for (const Case& c : {Case{"the tracked pass tracks less", BaseMode::kAuto, 8.0, 5, 2, BaseEvidence::kAxis},
                        Case{"on the axis", BaseMode::kAuto, 1.0, 10, 1, BaseEvidence::kAxis},
                        Case{"fixed", BaseMode::kFixed, 8.0, 10, 1, BaseEvidence::kUser}}) {
    SCOPED_TRACE(c.what);
    MadeUpVideo video;
    video.offset_px = c.offset_px;
    video.tracked_ok = c.tracked_ok;
    const TrackedVideo tracked = TrackMadeUp(MadeUpSession(c.mode), video);
    EXPECT_EQ(video.seeds.size(), c.passes);
    EXPECT_FALSE(tracked.summary.base_moves);
    EXPECT_EQ(tracked.summary.base_decision.test, c.test);
    EXPECT_EQ(tracked.summary.ok_frames, 6);
    EXPECT_EQ(tracked.summary.base_sources.at("session"), 10);
  }
}

}  // namespace
}  // namespace octoarm::tracking
