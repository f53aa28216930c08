// Tracking accuracy against ground truth. The measurement runs on
// any session folder with a truth.json (octoarm.truth/1); the tests point it
// at sessions the renderer (synth/) films into a temp folder.
// Set OCTOARM_TRACKING_SESSION=DIR to also measure an existing session.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "core/io/session_io.h"
#include "core/scenario.h"
#include "core/trajectory.h"
#include "synth/renderer.h"
#include "tests/testing/bending_arm.h"
#include "tests/testing/truth.h"
#include "tracking/tracking.h"

namespace octoarm::tracking {
namespace {

namespace fs = std::filesystem;

using Accuracy = testing::TrackError;

Accuracy MeasureSession(const std::string& folder, const std::string& label) {
  const Session session = io::LoadSession(folder);
  MarkerTable marks;
  if (session.markers) marks = io::LoadMarkers(*session.markers);
  TrackingOptions options;
  if (const char* inset = std::getenv("OCTOARM_TIP_INSET")) options.centerline.tip_inset_radii = std::atof(inset);
  const TrackingResult result =
      TrackArm(session, session.markers ? &marks : nullptr, options, (fs::path(folder) / "overlay.mp4").string());
  auto report_outlier = [&](const TrackedFrame& frame, const std::vector<Eigen::Vector2d>& true_px,
                            const testing::CenterlineError& e) {
    if (!(e.tip_px > 3.0 || e.base_px > 1.0 || e.MeanPx() > 1.5)) return;
    std::printf(
        "[%s] frame %d: mean %.2f px, tip error %.2f px (tracked (%.1f, %.1f), true (%.1f, %.1f)), base %.2f px\n",
        label.c_str(), frame.index, e.MeanPx(), e.tip_px, frame.centerline_px.back().x(),
        frame.centerline_px.back().y(), true_px.back().x(), true_px.back().y(), e.base_px);
  };
  const Accuracy a = testing::CompareTrack(result.track, testing::LoadTruth(folder), label, report_outlier);
  std::printf("[%s] %s\n", label.c_str(), result.summary.BriefReport().c_str());
  std::printf(
      "[%s] frames ok %d/%d | mean distance %.3f px (worst frame %.3f) | tip mean %.2f max %.2f px | "
      "base mean %.2f max %.2f px | worst uncovered truth point %.2f px | tip along-track bias %+.2f px\n",
      label.c_str(), a.ok_frames, a.frames, a.mean_px, a.worst_frame_mean_px, a.mean_tip_px, a.max_tip_px,
      a.mean_base_px, a.max_base_px, a.max_coverage_px, a.tip_along_px);
  return a;
}

using testing::BaseMotion;
using testing::BendingArm;

class TrackingAccuracy : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = fs::temp_directory_path() / ("octoarm_tracking_accuracy_" + std::to_string(::getpid()));
    fs::create_directories(folder_);
  }
  void TearDown() override {
    if (!std::getenv("OCTOARM_KEEP_TEST_SESSIONS")) fs::remove_all(folder_);
  }
  // Films the bending arm with `render` into folder_/<name> and measures the tracking of it.
  Accuracy FilmAndMeasure(const std::string& name, const synth::RenderParameters& render) const {
    const RodParameters rod;
    RenderSession(BendingArm(rod.length_m, 2.0, 1.0 / 30.0), rod, render, (folder_ / name).string());
    return MeasureSession((folder_ / name).string(), name);
  }

  fs::path folder_;
};

// Every frame tracked, its mean distance to the truth within `mean_px`, the
// tip within 3 px and the base within 1 px.
void ExpectWithinPixelBounds(const Accuracy& a, double mean_px) {
  EXPECT_EQ(a.ok_frames, a.frames);
  EXPECT_GT(a.frames, 50);
  EXPECT_LE(a.mean_px, mean_px);
  EXPECT_LE(a.max_tip_px, 3.0);
  EXPECT_LE(a.max_base_px, 1.0);
}

TEST_F(TrackingAccuracy, ACleanRenderedSessionIsTrackedWithinThePixelBounds) {
  synth::RenderParameters render;  // the renderer's defaults: 640x480 mp4, textured, noise sigma 2, background.png.
  render.seed = 7;
  ExpectWithinPixelBounds(FilmAndMeasure("clean", render), 1.0);
}

TEST_F(TrackingAccuracy, ANoisyFlickeringRenderedSessionWithoutBackgroundIsTrackedWithinThePixelBounds) {
  synth::RenderParameters render;
  render.seed = 11;
  render.sensor_noise_sigma = 6.0;
  render.flicker_amplitude = 0.15;
  render.flicker_frequency_hz = 2.0;
  render.motion_blur_samples = 3;
  render.write_background = false;  // the tracker must estimate it from the video.
  render.marks.noise_px = 1.0;
  render.marks.drop_probability = 0.2;
  render.marks.layout = "deeplabcut";
  ExpectWithinPixelBounds(FilmAndMeasure("noisy", render), 1.5);
}

// A moving, turning base, filmed and tracked: the frames ok, the mean
// distance to the true centerline, and every ok frame's base (base_px and
// the centerline's first point) against the true base.
struct MovingBaseAccuracy {
  Accuracy track;
  double max_base_px = 0;  // TrackedFrame::base_px against the true base, ok frames.
  TrackingSummary summary;
};

MovingBaseAccuracy FilmMovingBase(const fs::path& folder, const synth::RenderParameters& render) {
  const RodParameters rod;
  BaseMotion motion;
  motion.shift_m = Eigen::Vector2d(0.0, 0.03);  // 60 px up the image, across the arm.
  motion.turn_rad = 0.4;
  // 36 frames at 30 fps.
  RenderSession(BendingArm(rod.length_m, 35.0 / 30.0, 1.0 / 30.0, motion), rod, render, folder.string());
  const Session session = io::LoadSession(folder.string());
  MarkerTable marks;
  if (session.markers) marks = io::LoadMarkers(*session.markers);
  MovingBaseAccuracy a;
  const TrackingResult result = TrackArm(session, session.markers ? &marks : nullptr, TrackingOptions{}, "");
  const nlohmann::json truth = testing::LoadTruth(folder.string());
  a.track = testing::CompareTrack(result.track, truth, folder.filename().string());
  a.summary = result.summary;
  for (const TrackedFrame& frame : result.track.frames) {
    if (!frame.ok) continue;
    const Eigen::Vector2d true_base = testing::TrueCenterlinePx(truth.at("frames").at(frame.index)).front();
    const double error = (frame.base_px - true_base).norm();
    a.max_base_px = std::max(a.max_base_px, error);
    EXPECT_EQ(frame.base_px, frame.centerline_px.front()) << "frame " << frame.index;
    if (error > 1.0) {
      std::printf("[%s] frame %d: base (%.2f, %.2f) px, true (%.2f, %.2f), %s\n", folder.filename().c_str(),
                  frame.index, frame.base_px.x(), frame.base_px.y(), true_base.x(), true_base.y(),
                  frame.base_source.c_str());
    }
  }
  std::printf("[%s] %s\n[%s] frames ok %d/%d | mean distance %.3f px | base max %.2f px\n", folder.filename().c_str(),
              result.summary.BriefReport().c_str(), folder.filename().c_str(), a.track.ok_frames, a.track.frames,
              a.track.mean_px, a.max_base_px);
  return a;
}

synth::RenderParameters MovingBaseRender() {
  synth::RenderParameters render;
  render.seed = 5;
  render.base_px = {100, 380};
  render.meters_per_pixel = 0.0005;  // the arm 400 px long, 60 px of travel.
  return render;
}

// At least 95 % of the frames ok, their centerlines within 1 px of the
// truth on average, the base measured per frame, mostly from `base_source`.
void ExpectMovingBaseTracked(const MovingBaseAccuracy& a, const std::string& base_source) {
  EXPECT_GE(a.track.ok_frames, 0.95 * a.track.frames);
  EXPECT_LE(a.track.mean_px, 1.0);
  EXPECT_TRUE(a.summary.base_moves);
  EXPECT_GE(a.summary.base_sources.count(base_source) ? a.summary.base_sources.at(base_source) : 0,
            0.9 * a.track.frames);
}

synth::RenderParameters UnmarkedBaseRender() {
  synth::RenderParameters render = MovingBaseRender();
  render.marks.first_marker_m = 0.04;
  render.marks.marker_spacing_m = 0.04;
  return render;
}

// The base found from the arm's cut end alone: within 3 px in every ok frame.
TEST_F(TrackingAccuracy, AMovingTurningBaseWithoutABaseMarkIsTrackedFromTheArm) {
  const MovingBaseAccuracy a = FilmMovingBase(folder_ / "moving_base", UnmarkedBaseRender());
  ExpectMovingBaseTracked(a, "tracked");
  EXPECT_LE(a.max_base_px, 3.0);
}

TEST_F(TrackingAccuracy, AMovingTurningBaseIsTheMarkAtArcLengthZero) {
  synth::RenderParameters render = MovingBaseRender();
  render.marks.arclengths_m = {0.0, 0.04, 0.08, 0.12, 0.16};
  const MovingBaseAccuracy a = FilmMovingBase(folder_ / "moving_base_marked", render);
  ExpectMovingBaseTracked(a, "mark");
  EXPECT_LE(a.max_base_px, 1.0);
}

TEST(TrackingAccuracyExternal, SessionFromEnvironment) {
  const char* folder = std::getenv("OCTOARM_TRACKING_SESSION");
  if (!folder) GTEST_SKIP() << "set OCTOARM_TRACKING_SESSION to a session folder with a truth.json";
  const Accuracy a = MeasureSession(folder, folder);
  EXPECT_EQ(a.ok_frames, a.frames);
}

}  // namespace
}  // namespace octoarm::tracking
