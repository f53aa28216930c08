// Tracking accuracy against ground truth. The measurement runs on
// any session folder with a truth.json (octoarm.truth/1); the tests point it
// at sessions the renderer (synth/) films into a temp folder.
// Set OCTOARM_TRACKING_SESSION=DIR to also measure an existing session.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/io/session_io.h"
#include "core/polyline.h"
#include "core/scenario.h"
#include "core/trajectory.h"
#include "synth/renderer.h"
#include "tracking/tracking.h"

namespace octoarm::tracking {
namespace {

namespace fs = std::filesystem;

struct Accuracy {
  int frames = 0;
  int ok_frames = 0;
  double mean_px = 0;       // mean over frames and tracked points of the distance to the true centerline.
  double max_mean_px = 0;   // worst frame's mean.
  double mean_tip_px = 0, max_tip_px = 0;
  double mean_base_px = 0, max_base_px = 0;
  double max_coverage_px = 0;  // worst distance from a true point to the tracked centerline (catches short tracks).
  double tip_along_px = 0;     // mean signed tip error along the true tangent (+: beyond the true tip).
};

Accuracy MeasureSession(const std::string& folder, const std::string& label) {
  const Session session = io::LoadSession(folder);
  MarkerTable marks;
  if (session.markers) marks = io::LoadMarkers(*session.markers);
  TrackingOptions options;
  if (const char* inset = std::getenv("OCTOARM_TIP_INSET")) options.centerline.tip_inset_radii = std::atof(inset);
  const TrackingResult result = TrackArm(session, session.markers ? &marks : nullptr, options,
                                         (fs::path(folder) / "overlay.mp4").string());
  std::ifstream in(fs::path(folder) / "truth.json");
  const nlohmann::json truth = nlohmann::json::parse(in);
  EXPECT_EQ(truth.at("schema"), "octoarm.truth/1");
  const nlohmann::json& true_frames = truth.at("frames");
  Accuracy a;
  double mean_sum = 0;
  int mean_count = 0;
  for (const TrackedFrame& frame : result.track.frames) {
    ++a.frames;
    if (!frame.ok) {
      std::printf("[%s] frame %d not ok: %s\n", label.c_str(), frame.index, frame.reason.c_str());
      continue;
    }
    ++a.ok_frames;
    std::vector<Eigen::Vector2d> true_px;
    for (const auto& p : true_frames.at(frame.index).at("centerline_px")) true_px.emplace_back(p[0], p[1]);
    double sum = 0;
    for (const Eigen::Vector2d& p : frame.centerline_px) sum += ProjectOntoPolyline(p, true_px).distance;
    const double frame_mean = sum / frame.centerline_px.size();
    mean_sum += sum;
    mean_count += static_cast<int>(frame.centerline_px.size());
    a.max_mean_px = std::max(a.max_mean_px, frame_mean);
    for (const Eigen::Vector2d& p : true_px) a.max_coverage_px = std::max(a.max_coverage_px, ProjectOntoPolyline(p, frame.centerline_px).distance);
    const double tip = (frame.centerline_px.back() - true_px.back()).norm();
    const double base = (frame.centerline_px.front() - true_px.front()).norm();
    if (tip > 3.0 || base > 1.0 || frame_mean > 1.5) {
      std::printf("[%s] frame %d: mean %.2f px, tip error %.2f px (tracked (%.1f, %.1f), true (%.1f, %.1f)), base %.2f px\n",
                  label.c_str(), frame.index, frame_mean, tip, frame.centerline_px.back().x(),
                  frame.centerline_px.back().y(), true_px.back().x(), true_px.back().y(), base);
    }
    a.mean_tip_px += tip;
    const Eigen::Vector2d tangent = (true_px.back() - true_px[true_px.size() - 2]).normalized();
    a.tip_along_px += (frame.centerline_px.back() - true_px.back()).dot(tangent);
    a.mean_base_px += base;
    a.max_tip_px = std::max(a.max_tip_px, tip);
    a.max_base_px = std::max(a.max_base_px, base);
  }
  if (a.ok_frames > 0) {
    a.mean_px = mean_sum / mean_count;
    a.mean_tip_px /= a.ok_frames;
    a.mean_base_px /= a.ok_frames;
    a.tip_along_px /= a.ok_frames;
  }
  std::printf("[%s] %s\n", label.c_str(), result.summary.BriefReport().c_str());
  std::printf("[%s] frames ok %d/%d | mean distance %.3f px (worst frame %.3f) | tip mean %.2f max %.2f px | "
              "base mean %.2f max %.2f px | worst uncovered truth point %.2f px | tip along-track bias %+.2f px\n",
              label.c_str(), a.ok_frames, a.frames, a.mean_px, a.max_mean_px, a.mean_tip_px, a.max_tip_px,
              a.mean_base_px, a.max_base_px, a.max_coverage_px, a.tip_along_px);
  return a;
}

// An arm whose curvature grows in time and propagates from base to tip (a
// bend), in the style of the paper's bend formation; lab frame, base at 0.
ArmTrajectory BendingArm(double length_m, double duration_s, double dt_s) {
  ArmTrajectory trajectory;
  const int nodes = 101;
  for (int i = 0; i < nodes; ++i) trajectory.s_m.push_back(length_m * i / (nodes - 1));
  for (double t = 0; t <= duration_s + 1e-9; t += dt_s) {
    ArmFrame frame;
    frame.t_s = t;
    double theta = 0, x = 0, y = 0;
    const double ds = length_m / (nodes - 1);
    for (int i = 0; i < nodes; ++i) {
      const double s = trajectory.s_m[i];
      // kappa(s, t): a bump of 14 1/m travelling from s = 0.2 L to 0.8 L, plus a mild uniform bend.
      const double centre = length_m * (0.2 + 0.6 * t / duration_s);
      const double kappa = 14.0 * std::exp(-std::pow((s - centre) / (0.15 * length_m), 2)) + 2.0 * t / duration_s;
      frame.x_m.push_back(x);
      frame.y_m.push_back(y);
      frame.theta_rad.push_back(theta);
      frame.kappa_per_m.push_back(kappa);
      // Midpoint rule: the next node from the tangent half a step on.
      const double theta_mid = theta + 0.5 * kappa * ds;
      x += ds * std::cos(theta_mid);
      y += ds * std::sin(theta_mid);
      theta += kappa * ds;
    }
    trajectory.frames.push_back(std::move(frame));
  }
  return trajectory;
}

class TrackingAccuracy : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = fs::temp_directory_path() / ("octoarm_tracking_accuracy_" + std::to_string(::getpid()));
    fs::create_directories(folder_);
  }
  void TearDown() override {
    if (!std::getenv("OCTOARM_KEEP_TEST_SESSIONS")) fs::remove_all(folder_);
  }
  fs::path folder_;
};

TEST_F(TrackingAccuracy, ACleanRenderedSessionIsTrackedWithinThePixelBounds) {
  RodParameters rod;
  synth::RenderParameters render;  // the renderer's defaults: 640x480 mp4, textured, noise sigma 2, background.png.
  render.seed = 7;
  const ArmTrajectory arm = BendingArm(rod.length_m, 2.0, 1.0 / 30.0);
  RenderSession(arm, rod, render, (folder_ / "clean").string());
  const Accuracy a = MeasureSession((folder_ / "clean").string(), "clean");
  EXPECT_EQ(a.ok_frames, a.frames);
  EXPECT_GT(a.frames, 50);
  EXPECT_LE(a.mean_px, 1.0);
  EXPECT_LE(a.max_tip_px, 3.0);
  EXPECT_LE(a.max_base_px, 1.0);
}

TEST_F(TrackingAccuracy, ANoisyFlickeringRenderedSessionWithoutBackgroundIsTrackedWithinThePixelBounds) {
  RodParameters rod;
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
  const ArmTrajectory arm = BendingArm(rod.length_m, 2.0, 1.0 / 30.0);
  RenderSession(arm, rod, render, (folder_ / "noisy").string());
  const Accuracy a = MeasureSession((folder_ / "noisy").string(), "noisy");
  EXPECT_EQ(a.ok_frames, a.frames);
  EXPECT_GT(a.frames, 50);
  EXPECT_LE(a.mean_px, 1.5);
  EXPECT_LE(a.max_tip_px, 3.0);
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
