// The committed sample sessions (data/sessions/, made by
// scripts/make-samples): every frame ok, the distance to the true
// centerline, the tip and the base against truth.json; and the overlay
// video checked frame by frame. Runs with the repository root as working
// directory (octoarm_add_test); the overlay goes to a temp folder so the
// committed sessions are never written.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <thread>
#include <vector>

#include "core/io/session_io.h"
#include "core/polyline.h"
#include "tests/testing/truth.h"
#include "tracking/tracking.h"
#include "tracking/video_source.h"

namespace octoarm::tracking {
namespace {

namespace fs = std::filesystem;

struct Figures : testing::TrackError {
  int tip_over_3px = 0;  // frames whose tip is more than 3 px from the true tip.
  int tips_cut = 0;      // by the in-order tip check.
};

class SampleSessions : public ::testing::Test {
 protected:
  void SetUp() override {
    out_ = fs::temp_directory_path() / ("octoarm_samples_test_" + std::to_string(::getpid()));
    fs::create_directories(out_);
  }
  void TearDown() override { fs::remove_all(out_); }

  // Tracks data/sessions/<name> (overlay into the temp folder) and compares with its truth.json.
  Figures Measure(const std::string& name, TrackingResult* result_out = nullptr) {
    const std::string folder = "data/sessions/" + name;
    const Session session = io::LoadSession(folder);
    MarkerTable marks;
    if (session.markers) marks = io::LoadMarkers(*session.markers);
    TrackingOptions options;
    const TrackingResult result =
        TrackArm(session, session.markers ? &marks : nullptr, options, (out_ / (name + "_overlay.mp4")).string());
    const nlohmann::json truth = testing::LoadTruth(folder);
    EXPECT_EQ(result.track.frames.size(), truth.at("frames").size());
    int tip_over_3px = 0;
    auto report_tip = [&](const TrackedFrame& frame, const std::vector<Eigen::Vector2d>& true_px,
                          const testing::CenterlineError& e) {
      if (e.tip_px <= 3.0) return;
      ++tip_over_3px;
      // Along and across the true tip's direction: short/long or sideways.
      const Eigen::Vector2d axis = (true_px.back() - true_px[true_px.size() - 4]).normalized();
      const Eigen::Vector2d error = frame.centerline_px.back() - true_px.back();
      std::printf("[%s] frame %d: tip %.2f px off (%.2f along the arm, %.2f across)\n", name.c_str(), frame.index,
                  e.tip_px, error.dot(axis), axis.x() * error.y() - axis.y() * error.x());
    };
    const Figures f{testing::CompareTrack(result.track, truth, name, report_tip), tip_over_3px,
                    result.summary.tips_cut};
    std::printf(
        "[%s] frames ok %d/%d | mean distance %.3f px (worst frame %.3f) | tip mean %.2f max %.2f px, "
        "%d frames over 3 px | base max %.2f px | %d tips cut | %.0f frames/s\n",
        name.c_str(), f.ok_frames, f.frames, f.mean_px, f.worst_frame_mean_px, f.mean_tip_px, f.max_tip_px,
        f.tip_over_3px, f.max_base_px, f.tips_cut, result.summary.frames_per_second);
    if (result_out) *result_out = result;
    return f;
  }

  fs::path out_;
};

// The tip: within 3 px of the true tip in every frame. A fast tip can leave
// a compression trail that its own pixels read as arm; the in-order
// TipFilter cuts such a tip back to its neighbours' length, and the summary
// counts the cuts.
constexpr double kMaxTipPx = 3.0;

TEST_F(SampleSessions, TheCleanSessionIsTrackedInEveryFrameWithinThePixelBounds) {
  const Figures f = Measure("clean");
  EXPECT_EQ(f.frames, 61);
  EXPECT_EQ(f.ok_frames, f.frames);
  EXPECT_LE(f.mean_px, 1.0);
  EXPECT_LE(f.max_base_px, 1.0);
  EXPECT_LE(f.max_tip_px, kMaxTipPx);
  EXPECT_EQ(f.tip_over_3px, 0);
  EXPECT_EQ(f.tips_cut, 0);  // the tip check leaves good tracking alone.
}

TEST_F(SampleSessions, TheNoisyFlickeringSessionWithoutBackgroundIsTrackedWithinThePixelBounds) {
  const Figures f = Measure("noisy");
  EXPECT_EQ(f.frames, 61);
  EXPECT_EQ(f.ok_frames, f.frames);
  EXPECT_LE(f.mean_px, 1.5);
  EXPECT_LE(f.max_base_px, 1.0);
  EXPECT_LE(f.max_tip_px, kMaxTipPx);
  EXPECT_EQ(f.tip_over_3px, 0);
  EXPECT_LE(f.tips_cut, 1);
}

// Half resolution (320x240 at 0.001 m/px): the arm is half as many pixels
// across, so in pixels the errors scale down, not up; the bounds are the
// clean sample's in pixels (1.0 px mean = 1 mm here, 3 px tip, 1 px base),
// and there every frame's tip is within 3 px.
TEST_F(SampleSessions, TheHalfResolutionImageSequenceIsTrackedWithinThePixelBounds) {
  const Figures f = Measure("dlc_sequence");
  EXPECT_EQ(f.frames, 21);
  EXPECT_EQ(f.ok_frames, f.frames);
  EXPECT_LE(f.mean_px, 1.0);
  EXPECT_LE(f.max_tip_px, kMaxTipPx);
  EXPECT_LE(f.max_base_px, 1.0);
  EXPECT_EQ(f.tips_cut, 0);
}

// Two sessions tracked side by side, as `octoarm run` does: OpenCV's thread
// count is set to 1 once before the threads start
// (TrackerThreadsForConcurrentSessions) and stays there, since changing it
// rebuilds the process-wide arena another thread's parallel_for_ may be
// running in (the session without a background image estimates one with
// parallel_for_ outside the tracking pass); each session is tracked as it is
// alone. Alone, tracking gives back the count it found.
TEST_F(SampleSessions, TwoSessionsTrackedSideBySideAreEachTrackedAsAlone) {
  const int found = cv::getNumThreads();
  cv::setNumThreads(2);
  TrackingResult noisy_alone;
  Measure("noisy", &noisy_alone);
  EXPECT_EQ(cv::getNumThreads(), 2);
  TrackerThreadsForConcurrentSessions();
  TrackingResult noisy, sequence;
  std::thread other([&] { Measure("dlc_sequence", &sequence); });
  Measure("noisy", &noisy);
  other.join();
  EXPECT_EQ(cv::getNumThreads(), 1);
  ASSERT_EQ(noisy.track.frames.size(), noisy_alone.track.frames.size());
  for (std::size_t i = 0; i < noisy.track.frames.size(); ++i) {
    EXPECT_EQ(noisy.track.frames[i].centerline_px, noisy_alone.track.frames[i].centerline_px) << "frame " << i;
  }
  EXPECT_EQ(sequence.track.frames.size(), 21u);
  cv::setNumThreads(found);
}

// The centerline's first points after the base, over the first 1.5 arm
// radii (the arm, clamped, is curved there): on the arm's axis, each within
// 0.25 px of the true centerline on average over the frames. The skeleton
// forks towards the corners of the cut there and is dropped; a straight
// join from the base to where it is kept leans off the axis by the
// skeleton's error there (0.6 px on these samples).
TEST_F(SampleSessions, TheFirstPointsAfterTheBaseLieOnTheArmsAxis) {
  for (const std::string name : {"clean", "reaching"}) {
    SCOPED_TRACE(name);
    TrackingResult result;
    Measure(name, &result);
    const nlohmann::json truth = testing::LoadTruth("data/sessions/" + name);
    const double radius_px = truth.at("radius").at(0).get<double>() / truth.at("meters_per_pixel").get<double>();
    std::vector<double> sum;
    int frames = 0;
    for (const TrackedFrame& frame : result.track.frames) {
      if (!frame.ok) continue;
      const std::vector<Eigen::Vector2d> true_px = testing::TrueCenterlinePx(truth.at("frames").at(frame.index));
      std::size_t k = 1;
      for (; k < frame.centerline_px.size() && (frame.centerline_px[k] - true_px.front()).norm() < 1.5 * radius_px;
           ++k) {
        if (sum.size() < k) sum.push_back(0.0);
        sum[k - 1] += ProjectOntoPolyline(frame.centerline_px[k], true_px).distance;
      }
      ++frames;
    }
    ASSERT_GE(sum.size(), 3U);
    for (std::size_t k = 0; k < sum.size(); ++k) {
      std::printf("[%s] point %zu after the base: %.3f px from the true centerline on average\n", name.c_str(), k + 1,
                  sum[k] / frames);
      EXPECT_LE(sum[k] / frames, 0.25) << "point " << k + 1;
    }
  }
}

// One overlay frame per input frame, and the centerline drawn in its
// colour (BGR 0, 230, 255: yellow) where the tracker put it.
TEST_F(SampleSessions, OverlayHasEveryFrameAndTheCenterline) {
  TrackingResult result;
  Measure("clean", &result);
  cv::VideoCapture overlay((out_ / "clean_overlay.mp4").string(), cv::CAP_FFMPEG);
  ASSERT_TRUE(overlay.isOpened());
  cv::VideoCapture input("data/sessions/clean/video.mp4", cv::CAP_FFMPEG);
  ASSERT_TRUE(input.isOpened());
  int frames = 0;
  int checked = 0, yellow = 0;
  double input_gain = 0, overlay_gain = 0;  // mean (G + R) / 2 - B along the centerline.
  cv::Mat drawn, original;
  while (overlay.read(drawn)) {
    ASSERT_TRUE(input.read(original)) << "overlay longer than the input at frame " << frames;
    ASSERT_EQ(drawn.size(), original.size());
    const TrackedFrame& frame = result.track.frames.at(frames);
    // Points in the middle of the arm, away from the base dot and the marks' labels.
    for (std::size_t i = 20; i + 10 < frame.centerline_px.size(); i += 10) {
      const cv::Point p(static_cast<int>(std::lround(frame.centerline_px[i].x())),
                        static_cast<int>(std::lround(frame.centerline_px[i].y())));
      const cv::Vec3b a = drawn.at<cv::Vec3b>(p), b = original.at<cv::Vec3b>(p);
      overlay_gain += (a[1] + a[2]) / 2.0 - a[0];
      input_gain += (b[1] + b[2]) / 2.0 - b[0];
      ++checked;
      // Yellow after mp4v compression, in the 3x3 pixels around the point (the
      // anti-aliased 1 px line at a sub-pixel position fills only some of
      // them): red and green high, blue low.
      bool found = false;
      for (int dy = -1; dy <= 1 && !found; ++dy) {
        for (int dx = -1; dx <= 1 && !found; ++dx) {
          const cv::Vec3b c = drawn.at<cv::Vec3b>(p + cv::Point(dx, dy));
          found = c[2] > 150 && c[1] > 130 && c[0] < 110;
        }
      }
      yellow += found ? 1 : 0;
    }
    ++frames;
  }
  EXPECT_EQ(frames, 61);
  EXPECT_FALSE(input.read(original)) << "input longer than the overlay";
  ASSERT_GT(checked, 0);
  input_gain /= checked;
  overlay_gain /= checked;
  std::printf(
      "[overlay] %d frames; along the centerline: %d/%d points yellow, (G+R)/2-B %.0f in the overlay, "
      "%.0f in the input\n",
      frames, yellow, checked, overlay_gain, input_gain);
  EXPECT_GE(yellow, 0.8 * checked);
  EXPECT_GT(overlay_gain, input_gain + 60);
}

}  // namespace
}  // namespace octoarm::tracking
