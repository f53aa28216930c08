// The whole video side on the committed sample sessions against the
// synthetic truth they were rendered from (tests/testing/pipeline_figures.h
// says how each figure is measured).
//
// Set OCTOARM_PIPELINE_TRACK_CACHE=DIR to keep the tracked centerlines in
// DIR/<session>.tracking.json between runs (reconstruction work only),
// OCTOARM_PIPELINE_VERBOSE=1 for per-frame tip errors, the mean curvature
// error of the first nodes and both bend tracks,
// and OCTOARM_PIPELINE_CHI_C=X to reconstruct at chi_c = X N/m instead of
// choosing it (a sweep of the figures by hand; the goldens are then not
// compared).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/analysis/bend.h"
#include "core/camera.h"
#include "core/io/session_io.h"
#include "core/io/tracking_io.h"
#include "core/scenario.h"
#include "core/session.h"
#include "core/statistics.h"
#include "reconstruction/reconstruction.h"
#include "tests/testing/golden.h"
#include "tests/testing/pipeline_figures.h"
#include "tests/testing/truth.h"
#include "tracking/tracking.h"

namespace octoarm {
namespace {

namespace fs = std::filesystem;

using testing::Figures;
using testing::GivenChiC;
using testing::Measure;
using testing::MeasuredSpeed;

// The accuracy the video side is held to, asserted on both tracked samples:
// curvature RMSE within 10 % of the peak, bend point within 5 mm, every
// centerline node within 1.25 mm, bend-speed correlation >= 0.95 and peak
// speed within 10 % of the truth. The node bound is not 1 mm because the base
// tangent may be fitted in every frame (when the data reject it held along
// the lab x axis): these arms are clamped with up to 30 1/m of curvature at
// the base, which a per-frame fit, its elastic term stiffest there, reads
// partly as a turn of the base (theta[0] up to 0.1 rad where the truth holds
// 0), moving the first centimetres by up to 0.6 mm. Missing frames
// (true bend-track frames without a reconstructed bend point in the same
// frame) are counted apart: the reconstructed track may end a frame or two
// apart from the true one as the bend reaches the tip.
void ExpectVideoSideAccuracy(const Figures& a) {
  EXPECT_EQ(a.ok_frames, a.frames);
  EXPECT_LE(a.kappa_rmse, 0.10 * a.peak_abs_kappa);
  EXPECT_LE(a.bend_point_max_error_m, 0.005);
  EXPECT_LE(a.bend_point_missing, 3);
  EXPECT_LE(a.centerline_max_m, 0.00125);
  EXPECT_GE(a.speed_pairs, 40);
  EXPECT_GE(a.speed_r, 0.95);
  EXPECT_LE(a.peak_speed_error, 0.10);
}

// The figures held to tests/golden/<golden>.json, each with a tolerance of
// about a tenth of its value (at least the floor a figure's noise needs).
void ExpectNoWorseThanGolden(const std::string& golden, const Figures& a) {
  auto tolerance = [](double value, double floor) { return std::max(0.1 * std::abs(value), floor); };
  const double kappa_fraction = a.kappa_rmse / a.peak_abs_kappa;
  testing::CheckGolden(
      golden,
      {{"ok_frame_fraction", static_cast<double>(a.ok_frames) / a.frames, false, 0.0},
       {"tracked_mean_px", a.tracked_mean_px, true, tolerance(a.tracked_mean_px, 0.02)},
       {"kappa_rmse_fraction", kappa_fraction, true, tolerance(kappa_fraction, 0.002)},
       {"bend_point_median_error_m", a.bend_point_median_error_m, true, tolerance(a.bend_point_median_error_m, 2e-4)},
       {"bend_point_max_error_m", a.bend_point_max_error_m, true, tolerance(a.bend_point_max_error_m, 2e-4)},
       {"bend_point_missing", static_cast<double>(a.bend_point_missing), true, 1.0},
       {"centerline_mean_m", a.centerline_mean_m, true, tolerance(a.centerline_mean_m, 2e-5)},
       {"centerline_max_m", a.centerline_max_m, true, tolerance(a.centerline_max_m, 5e-5)},
       {"speed_r", a.speed_r, false, std::max(0.1 * (1 - a.speed_r), 0.002)},
       {"peak_speed_error", a.peak_speed_error, true, tolerance(a.peak_speed_error, 0.005)}});
}

Figures MeasureSample(const std::string& name, double true_centerline_noise_m = -1,
                      MeasuredSpeed speed = MeasuredSpeed::kBendPointLab) {
  const Figures a = Measure(name, "data/sessions/" + name, true_centerline_noise_m, speed);
  if (!GivenChiC()) ExpectNoWorseThanGolden(true_centerline_noise_m >= 0 ? name + "_true_centerline" : name, a);
  return a;
}

// clean's arm is clamped with 16-30 1/m of curvature at its base, its
// angle fitted in every frame: within 2.5 % of the peak the free base's
// layer keeps the clamp's curvature (docs/reconstruction.md, "The base
// angle"; 2.8 % with the elastic term to the base).
TEST(Pipeline, CleanSession) {
  const Figures a = MeasureSample("clean");
  ExpectVideoSideAccuracy(a);
  EXPECT_LE(a.kappa_rmse, 0.025 * a.peak_abs_kappa);
}

TEST(Pipeline, NoisySession) { ExpectVideoSideAccuracy(MeasureSample("noisy")); }

// The reconstruction without the tracker: the true centerline and marks,
// each coordinate with 0.1 mm of white noise (about the tracker's 0.2 px),
// reconstructed as the tracked sessions are. The curvature and the
// speed profile meet the same bounds (asserted); the rest is printed:
// the clean sample's marks are exact, these are not, and the bend point
// (4.4 mm, one frame missing) comes out worse than from the tracked video.
TEST(Pipeline, FromTheTrueCenterlineWithWhiteNoise) {
  const Figures a = MeasureSample("clean", 1e-4);
  EXPECT_LE(a.kappa_rmse, 0.10 * a.peak_abs_kappa);
  EXPECT_GE(a.speed_r, 0.95);
}

// How far the true base turns and travels over the session (truth.json's
// first two nodes), so that a sample meant to move its base does.
struct BaseMotionExtent {
  double turn_rad = 0, travel_m = 0;
};
BaseMotionExtent TrueBaseMotion(const std::string& folder) {
  const nlohmann::json truth = testing::LoadTruth(folder);
  BaseMotionExtent extent;
  double first_angle = NAN;
  Eigen::Vector2d first_base = Eigen::Vector2d::Zero();
  for (const auto& f : truth.at("frames")) {
    const std::vector<double> x = f.at("x"), y = f.at("y");
    const double angle = std::atan2(y[1] - y[0], x[1] - x[0]);
    const Eigen::Vector2d base(x[0], y[0]);
    if (std::isnan(first_angle)) first_angle = angle, first_base = base;
    extent.turn_rad = std::max(extent.turn_rad, std::abs(angle - first_angle));
    extent.travel_m = std::max(extent.travel_m, (base - first_base).norm());
  }
  return extent;
}

// A real arm's base turns and moves while the bend travels. The bounds of
// such sessions, the bend point's speed taken relative to the base: tracking >= 95 % of frames ok
// within 1 px on average; curvature RMSE within 10 % of the peak, bend point
// within 5 mm (median over frames), centerline within 1 mm (mean), speed
// r >= 0.97 and peak within 8 % of the truth.
void ExpectMovingBaseAccuracy(const Figures& a) {
  EXPECT_GE(a.ok_frames, 0.95 * a.frames);
  EXPECT_LE(a.tracked_mean_px, 1.0);
  EXPECT_LE(a.kappa_rmse, 0.10 * a.peak_abs_kappa);
  EXPECT_LE(a.bend_point_median_error_m, 0.005);
  EXPECT_LE(a.bend_point_missing, 3);
  EXPECT_LE(a.centerline_mean_m, 0.001);
  EXPECT_GE(a.speed_pairs, 40);
  EXPECT_GE(a.speed_r, 0.97);
  EXPECT_LE(a.peak_speed_error, 0.08);
}

// The base turns by 0.45 rad; background image; no mark at the base.
TEST(Pipeline, TurningBaseSession) {
  EXPECT_GE(TrueBaseMotion("data/sessions/turning_base").turn_rad, 0.4);
  ExpectMovingBaseAccuracy(MeasureSample("turning_base", -1, MeasuredSpeed::kBendPointBaseRelative));
}

// The base shifts by 3.2 cm; no background image; a marked sucker at the
// base, missing in 10 % of frames like every mark.
TEST(Pipeline, MovingBaseSession) {
  EXPECT_GE(TrueBaseMotion("data/sessions/moving_base").travel_m, 0.03);
  ExpectMovingBaseAccuracy(MeasureSample("moving_base", -1, MeasuredSpeed::kBendPointBaseRelative));
}

// 10 fps, half resolution: printed only. At 10 fps the 1 Hz filter has 5
// samples per cycle and the line fit of the bend point spans a third of a
// second, so the bounds of the 30 fps samples do not apply.
TEST(Pipeline, DeepLabCutSequenceAtHalfResolution) { MeasureSample("dlc_sequence"); }

// Any session with a truth.json (e.g. `octoarm synth data/scenarios/
// bend_formation.json --out /tmp/bf`): OCTOARM_PIPELINE_SESSION=/tmp/bf
// prints the same figures; nothing is asserted beyond tracked frames, as
// no bound is known for an arbitrary case.
TEST(PipelineExternal, SessionFromEnvironment) {
  const char* folder = std::getenv("OCTOARM_PIPELINE_SESSION");
  if (folder == nullptr) GTEST_SKIP() << "set OCTOARM_PIPELINE_SESSION to a session folder with a truth.json";
  const Figures a = Measure(fs::path(folder).filename().string(), folder);
  EXPECT_GT(a.ok_frames, 0);
}

}  // namespace
}  // namespace octoarm
