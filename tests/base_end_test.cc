// The base decision on the end shapes users film: a cut, a round cap, a
// mantle the arm leaves, an image edge the arm enters through. Each session
// is filmed (synth) from a bend that travels while the root turns, tracked
// and reconstructed with default options, and held to its truth.json.
// Marks lie along the arm without marker_arclengths, so no mark is a base
// mark and the base is decided from the video alone.
//
// OCTOARM_KEEP_TEST_SESSIONS=1 keeps the rendered sessions in the temporary
// directory (their paths are printed).

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/io/session_io.h"
#include "core/scenario.h"
#include "synth/renderer.h"
#include "tests/testing/bending_arm.h"
#include "tests/testing/pipeline_figures.h"
#include "tests/testing/truth.h"
#include "tracking/tracking.h"

namespace octoarm {
namespace {

namespace fs = std::filesystem;

using testing::BaseMotion;
using testing::BendingArm;
using testing::Figures;
using testing::MeasuredSpeed;

// 640x480 at 0.53 mm/px: the rod's 1 cm base radius is 19 px, its 20 cm 380 px.
constexpr double kMetersPerPixel = 0.01 / 19;

synth::RenderParameters Render(const std::string& base_end, bool background, unsigned seed) {
  synth::RenderParameters render;
  render.seed = seed;
  render.base_end = base_end;
  render.meters_per_pixel = kMetersPerPixel;
  render.base_px = base_end == "edge" ? Eigen::Vector2d(0, 330) : Eigen::Vector2d(150, 330);
  // A mantle wider than the arm (b = 2 base radii), its outline at the base
  // as round as a disc 1.6 base radii across.
  render.body_radii_m = {0.025, 0.02};
  render.write_background = background;
  return render;
}

// session.json changed by `edit`.
void EditSession(const fs::path& folder, const std::function<void(nlohmann::json&)>& edit) {
  const fs::path file = folder / "session.json";
  nlohmann::json session;
  std::ifstream(file) >> session;
  edit(session);
  std::ofstream(file) << session.dump(2);
}

struct Outcome {
  tracking::TrackingSummary summary;
  testing::TrackError track;
  double max_base_px = 0;  // every ok frame's base against the true base.
  Figures figures;
};

class BaseEnd : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = fs::temp_directory_path() / ("octoarm_base_end_" + std::to_string(::getpid()));
    fs::create_directories(folder_);
  }
  void TearDown() override {
    if (std::getenv("OCTOARM_KEEP_TEST_SESSIONS")) {
      std::printf("sessions kept in %s\n", folder_.c_str());
    } else {
      fs::remove_all(folder_);
    }
  }

  fs::path Film(const std::string& name, const BaseMotion& motion, const synth::RenderParameters& render) const {
    const RodParameters rod;
    const fs::path folder = folder_ / name;
    // A bend as sharp as the paper's (30 1/m over 2 cm), so that its point is well defined.
    const testing::BendBump bump{30.0, 0.1};
    RenderSession(BendingArm(rod.length_m, 2.0, 1.0 / 30.0, motion, testing::BendTravel::kBellShaped, bump), rod,
                  render, folder.string());
    // Marks along the arm, none known to be the base's.
    EditSession(folder, [](nlohmann::json& session) { session.erase("marker_arclengths"); });
    return folder;
  }

  // Tracks and reconstructs the session, each figure against its truth.
  static Outcome Measure(const fs::path& folder, MeasuredSpeed speed) {
    const std::string name = folder.filename().string();
    const Session session = io::LoadSession(folder.string());
    MarkerTable marks;
    if (session.markers) marks = io::LoadMarkers(*session.markers);
    Outcome outcome;
    const tracking::TrackingResult result =
        tracking::TrackArm(session, session.markers ? &marks : nullptr, tracking::TrackingOptions{}, "");
    outcome.summary = result.summary;
    const nlohmann::json truth = testing::LoadTruth(folder.string());
    outcome.track = testing::CompareTrack(result.track, truth, name);
    for (const TrackedFrame& frame : result.track.frames) {
      if (!frame.ok) continue;
      const Eigen::Vector2d true_base = testing::TrueCenterlinePx(truth.at("frames").at(frame.index)).front();
      outcome.max_base_px = std::max(outcome.max_base_px, (frame.base_px - true_base).norm());
    }
    const tracking::BaseDecision& decision = result.summary.base_decision;
    std::printf(
        "[%s] %s\n[%s] base: %s, moves %d by %s, %.2f px (%.2f radii) | frames ok %d/%d | mean %.3f px | "
        "base max %.2f px\n",
        name.c_str(), result.summary.BriefReport().c_str(), name.c_str(), BaseModeName(decision.mode), decision.moves,
        tracking::BaseEvidenceName(decision.test), decision.displacement_px, decision.displacement_radii,
        outcome.track.ok_frames, outcome.track.frames, outcome.track.mean_px, outcome.max_base_px);
    if (outcome.track.ok_frames > 0) {
      outcome.figures = testing::MeasureTrack(name, folder.string(), result.track, speed);
    }
    return outcome;
  }

  // A base that holds still while the root turns by 0.4 rad: with and
  // without a background image, three seeds each. The base is kept
  // (base_moves false, from the axis), at least 98 % of the frames are ok,
  // the centerline lies within 0.6 px of the truth on average, and the bend
  // point's speed has r >= 0.99 and its peak within 5 % of the truth.
  void ExpectAFixedBaseStaysFixed(const std::string& base_end) const {
    BaseMotion motion;
    motion.turn_rad = 0.4;
    for (const bool background : {true, false}) {
      for (const unsigned seed : {1u, 2u, 3u}) {
        const std::string name = base_end + (background ? "_background_" : "_estimated_") + std::to_string(seed);
        SCOPED_TRACE(name);
        const Outcome o = Measure(Film(name, motion, Render(base_end, background, seed)), MeasuredSpeed::kBendPointLab);
        EXPECT_FALSE(o.summary.base_moves);
        EXPECT_EQ(o.summary.base_decision.test, tracking::BaseEvidence::kAxis);
        EXPECT_EQ(o.summary.passes, 1);
        EXPECT_GE(o.track.ok_frames, 0.98 * o.track.frames);
        EXPECT_LE(o.track.mean_px, 0.6);
        EXPECT_GE(o.figures.speed_r, 0.99);
        EXPECT_LE(o.figures.peak_speed_error, 0.05);
      }
    }
  }

  // A base that moves 3 cm across the arm (57 px) and turns by 0.4 rad,
  // without any mark: the base is found in every frame, within 3 px of the
  // truth in every ok frame, with at least 95 % of the frames ok, and the
  // bend point's speed relative to the base has r >= 0.98.
  void ExpectAnUnmarkedMovingBaseIsFound(const std::string& base_end) const {
    BaseMotion motion;
    motion.shift_m = Eigen::Vector2d(0.0, 0.03);
    motion.turn_rad = 0.4;
    for (const unsigned seed : {1u, 2u, 3u}) {
      const std::string name = base_end + "_moving_" + std::to_string(seed);
      SCOPED_TRACE(name);
      synth::RenderParameters render = Render(base_end, true, seed);
      render.marks.first_marker_m = 1.0;  // past the tip: no marks.
      const Outcome o = Measure(Film(name, motion, render), MeasuredSpeed::kBendPointBaseRelative);
      EXPECT_TRUE(o.summary.base_moves);
      EXPECT_GE(o.track.ok_frames, 0.95 * o.track.frames);
      EXPECT_LE(o.max_base_px, 3.0);
      EXPECT_GE(o.figures.speed_r, 0.98);
    }
  }

  fs::path folder_;
};

TEST_F(BaseEnd, AFixedCutBaseStaysFixed) { ExpectAFixedBaseStaysFixed("cut"); }
TEST_F(BaseEnd, AFixedRoundBaseStaysFixed) { ExpectAFixedBaseStaysFixed("round"); }
TEST_F(BaseEnd, AnArmLeavingAStillMantleKeepsItsBase) { ExpectAFixedBaseStaysFixed("body"); }
TEST_F(BaseEnd, AnArmEnteringThroughTheImageEdgeKeepsItsBase) { ExpectAFixedBaseStaysFixed("edge"); }

TEST_F(BaseEnd, AnUnmarkedMovingRoundBaseIsFound) { ExpectAnUnmarkedMovingBaseIsFound("round"); }
TEST_F(BaseEnd, AnUnmarkedMovingMantleIsFollowed) { ExpectAnUnmarkedMovingBaseIsFound("body"); }

// session.json says the base is fixed, but it slides 8 cm back along the
// arm (8 base radii): the frames whose arm's axis ends more than 3 radii
// (base_motion_radii) from base_px are not ok, with the reason that says so,
// and the base stays.
TEST_F(BaseEnd, ABaseSaidToBeFixedThatMovesLosesTheFramesItLeaves) {
  BaseMotion motion;
  motion.shift_m = Eigen::Vector2d(-0.08, 0.0);
  synth::RenderParameters render = Render("round", true, 1);
  render.base_px = Eigen::Vector2d(240, 330);
  const fs::path folder = Film("fixed_but_moving", motion, render);
  EditSession(folder, [](nlohmann::json& session) { session["base"] = "fixed"; });
  const Outcome o = Measure(folder, MeasuredSpeed::kBendPointLab);
  EXPECT_FALSE(o.summary.base_moves);
  EXPECT_EQ(o.summary.base_decision.mode, BaseMode::kFixed);
  EXPECT_EQ(o.summary.base_decision.test, tracking::BaseEvidence::kUser);
  EXPECT_GT(o.summary.base_decision.displacement_radii, 3.0);
  ASSERT_TRUE(o.summary.reasons.count("base away from base_px"));
  EXPECT_GE(o.summary.reasons.at("base away from base_px"), 5);  // the last frames, 3.6 to 4.5 radii off.
  EXPECT_EQ(o.summary.base_sources.at("session"), o.summary.frames);
}

}  // namespace
}  // namespace octoarm
