#include "reconstruction/reconstruction.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "reconstruction/testing/accuracy.h"
#include "reconstruction/testing/synthetic_track.h"
#include "tests/testing/input_error.h"

namespace octoarm::reconstruction {
namespace {

using octoarm::testing::InputErrorOf;
using testing::Accuracy;
using testing::CompareToTruth;
using testing::MakeTravellingBendTrack;
using testing::SyntheticTrack;
using testing::TravellingBendOptions;

RodParameters Rod(double length_m = 0.2) {
  RodParameters rod;  // Table I: r 10 mm -> 1 mm, E = 10 kPa.
  rod.length_m = length_m;
  return rod;
}

void Print(const char* name, const Accuracy& a, const ReconstructionSummary& s) {
  std::printf(
      "%s: kappa RMSE %.3f 1/m (%.2f %% of %.1f), bend point max err %.2f mm (%d frames), centerline max %.3f mm "
      "rms %.3f mm, speed r %.4f, peak %.4f vs %.4f m/s (%.2f %%)\n%s\n",
      name, a.curvature_rmse_per_m, 100 * a.curvature_rmse_per_m / a.peak_abs_kappa_per_m, a.peak_abs_kappa_per_m,
      1e3 * a.bend_point_max_error_m, a.bend_point_frames, 1e3 * a.centerline_max_error_m,
      1e3 * a.centerline_rms_error_m, a.speed_correlation, a.peak_speed_m_per_s, a.true_peak_speed_m_per_s,
      100 * a.peak_speed_relative_error, s.BriefReport().c_str());
}

// On synthetic truth: a Gaussian bend (peak 80 1/m) travels
// base to tip of a 0.2 m arm; centerline 1 px noise, marks 2 px noise, 20 %
// missing, one mark 30 px off; marker arc lengths estimated; default
// options (temporal smoothing chosen by GCV).
TEST(Reconstruct, TravellingBendCurvatureBendPointAndSpeedWithinTolerance) {
  const TravellingBendOptions o;
  const SyntheticTrack synth = MakeTravellingBendTrack(o);
  ReconstructionOptions options;
  const ReconstructionResult result = Reconstruct(synth.track, Rod(), {}, o.base_angle_rad, options);
  ASSERT_EQ(result.arm.frames.size(), synth.truth.frames.size());
  const Accuracy a =
      CompareToTruth(synth.truth, result.arm.Trajectory(), o.rest_before_s, o.rest_before_s + o.travel_s);
  Print("travelling bend", a, result.summary);
  EXPECT_NEAR(a.peak_abs_kappa_per_m, 80.0, 0.5);
  EXPECT_LE(a.curvature_rmse_per_m, 0.10 * 80.0);
  EXPECT_LE(a.bend_point_max_error_m, 0.005);
  EXPECT_EQ(a.bend_point_frames, 101);
  // Within 1 mm at every node of every frame (the worst is the tip when the
  // bend sits near it; the moment-free tip keeps it below 1 mm).
  EXPECT_LE(a.centerline_rms_error_m, 0.0005);
  EXPECT_LE(a.centerline_max_error_m, 0.001);
  // GCV's time constant: the frame interval is 20 ms; a half to one frame
  // removes the 1 px noise without lagging the 2 s motion.
  EXPECT_EQ(result.summary.temporal_smoothing_source, WeightSource::kData);
  EXPECT_GE(result.summary.temporal_smoothing_s, 0.005);
  EXPECT_LE(result.summary.temporal_smoothing_s, 0.03);
  EXPECT_GE(a.speed_correlation, 0.95);
  EXPECT_LE(a.peak_speed_relative_error, 0.10);
  EXPECT_EQ(result.summary.frames_fitted, 151);
  EXPECT_EQ(result.summary.frames_unconverged, 0);
  // Noise estimates against the generator's 1 px = 0.5 mm (centerline) and 2 px = 1 mm (marks).
  EXPECT_NEAR(result.summary.centerline_noise_m.value(), 0.0005, 0.0001);
  EXPECT_NEAR(result.summary.mark_noise_m.value(), 0.001, 0.0003);
  // The noise the fits at the chosen chi_c imply (their residuals over
  // their residual degrees of freedom): the generator's, where their RMS
  // alone reads low by sqrt((n - tr H) / n).
  std::printf("fit noise %.4g m, centerline noise %.4g m\n", result.summary.fit_noise_m.value(),
              result.summary.centerline_noise_m.value());
  EXPECT_NEAR(result.summary.fit_noise_m.value(), 0.0005, 0.00005);
  for (const std::optional<double>& rms : result.fit_rms_m) {
    ASSERT_TRUE(rms.has_value());
    EXPECT_LT(*rms, 0.0007);
  }
}

TEST(Reconstruct, EstimatesMarkerArclengthsWithinAMillimetre) {
  const TravellingBendOptions o;
  const SyntheticTrack synth = MakeTravellingBendTrack(o);
  const ReconstructionResult result = Reconstruct(synth.track, Rod(), {}, o.base_angle_rad, {});
  ASSERT_TRUE(result.summary.marker_arclengths_estimated);
  ASSERT_EQ(result.summary.marker_arclengths_m.size(), 10u);
  for (std::size_t id = 0; id < 10; ++id) {
    ASSERT_TRUE(result.summary.marker_arclengths_m[id].has_value()) << id;
    EXPECT_NEAR(*result.summary.marker_arclengths_m[id], o.marker_arclengths_m[id], 0.001) << id;
    EXPECT_GE(result.summary.marker_arclength_samples[id], 20) << id;
  }
  // Given arc lengths are used as given.
  const ReconstructionResult given = Reconstruct(synth.track, Rod(), {0.05, 0.1}, o.base_angle_rad, {});
  EXPECT_FALSE(given.summary.marker_arclengths_estimated);
  EXPECT_EQ(given.summary.marker_arclengths_m, (std::vector<std::optional<double>>{0.05, 0.1}));
}

TEST(Reconstruct, MarkThirtyPixelsOffDoesNotBendTheArm) {
  TravellingBendOptions o;
  o.outlier_frame = 75;  // mid motion; marker 5 at s = 0.12 moved 15 mm.
  const SyntheticTrack synth = MakeTravellingBendTrack(o);
  // Per-frame robustness: temporal smoothing off (it would spread the
  // outlier's pull over the neighbouring frames in both fits).
  ReconstructionOptions robust;
  robust.temporal_smoothing_s = 0.0;
  const ReconstructionResult result = Reconstruct(synth.track, Rod(), o.marker_arclengths_m, o.base_angle_rad, robust);
  const ArmFrame& truth = synth.truth.frames[75];
  const ArmFrame arm = result.arm.Trajectory().frames[75];
  double worst = 0;
  for (std::size_t k = 0; k < truth.x_m.size(); ++k) {
    worst = std::max(worst, std::hypot(truth.x_m[k] - arm.x_m[k], truth.y_m[k] - arm.y_m[k]));
  }
  EXPECT_LT(worst, 0.0015);
  // Without the robust loss the same mark drags the arm further.
  ReconstructionOptions plain = robust;
  plain.mark_loss = RobustLoss::kNone;
  const ReconstructionResult dragged = Reconstruct(synth.track, Rod(), o.marker_arclengths_m, o.base_angle_rad, plain);
  const int node = 60;  // s = 0.12
  const double robust_error = std::hypot(truth.x_m[node] - arm.x_m[node], truth.y_m[node] - arm.y_m[node]);
  const ArmFrame dragged_arm = dragged.arm.Trajectory().frames[75];
  const double plain_error =
      std::hypot(truth.x_m[node] - dragged_arm.x_m[node], truth.y_m[node] - dragged_arm.y_m[node]);
  EXPECT_LT(robust_error, 0.5 * plain_error);
}

TEST(Reconstruct, FramesNotOkAreBridgedNeverFitted) {
  TravellingBendOptions o;
  o.invalid_frames = {60, 61, 62};  // their data sit 9 cm away
  const SyntheticTrack synth = MakeTravellingBendTrack(o);
  const ReconstructionResult result = Reconstruct(synth.track, Rod(), o.marker_arclengths_m, o.base_angle_rad, {});
  ASSERT_EQ(result.arm.frames.size(), 151u);
  EXPECT_EQ(result.summary.frames_bridged, 3);
  EXPECT_EQ(result.summary.frames_fitted, 148);
  const ArmTrajectory fitted = result.arm.Trajectory();
  for (int f : o.invalid_frames) {
    EXPECT_TRUE(result.bridged[f]);
    EXPECT_EQ(result.summary.termination[f], "bridged");
    EXPECT_EQ(result.summary.iterations[f], 0);
    EXPECT_FALSE(result.fit_rms_m[f].has_value());
    EXPECT_FALSE(result.summary.fit_rms_m[f].has_value());
    const ArmFrame& truth = synth.truth.frames[f];
    const ArmFrame& arm = fitted.frames[f];
    // Interpolated over 80 ms of a moving bend: a few mm, not 9 cm.
    EXPECT_LT(std::hypot(truth.x_m.back() - arm.x_m.back(), truth.y_m.back() - arm.y_m.back()), 0.005) << f;
  }
  ReconstructionOptions leave_out;
  leave_out.bridge_invalid_frames = false;
  const ReconstructionResult left = Reconstruct(synth.track, Rod(), o.marker_arclengths_m, o.base_angle_rad, leave_out);
  EXPECT_EQ(left.arm.frames.size(), 148u);
  EXPECT_EQ(left.summary.frames_skipped, 3);
  EXPECT_EQ(left.frame_index[60], 63);
}

TEST(Reconstruct, FramesNotOkAtTheEndsAreLeftOutNotHeld) {
  // The first three and the last two frames unusable (the arm outside the
  // image): nothing to interpolate between, so they are not in the output,
  // and the bend track starts and ends with the fitted frames.
  TravellingBendOptions o;
  o.invalid_frames = {0, 1, 2, 149, 150};
  const SyntheticTrack synth = MakeTravellingBendTrack(o);
  const ReconstructionResult result = Reconstruct(synth.track, Rod(), o.marker_arclengths_m, o.base_angle_rad, {});
  ASSERT_EQ(result.arm.frames.size(), 146u);
  EXPECT_EQ(result.summary.frames_fitted, 146);
  EXPECT_EQ(result.summary.frames_bridged, 0);
  EXPECT_EQ(result.summary.frames_skipped, 5);
  EXPECT_EQ(result.frame_index.front(), 3);
  EXPECT_EQ(result.frame_index.back(), 148);
  EXPECT_EQ(result.summary.termination[0], "skipped");
  EXPECT_EQ(result.summary.termination[150], "skipped");
  ASSERT_FALSE(result.bend.t_s.empty());
  EXPECT_GE(result.bend.t_s.front(), synth.track.frames[3].t_s);
  EXPECT_LE(result.bend.t_s.back(), synth.track.frames[148].t_s);
}

TEST(Reconstruct, FitsTheBaseAngleWhenNotGiven) {
  const TravellingBendOptions o;  // true base angle 0.3 rad
  const SyntheticTrack synth = MakeTravellingBendTrack(o);
  const ReconstructionResult result = Reconstruct(synth.track, Rod(), o.marker_arclengths_m, std::nullopt, {});
  double worst = 0;
  const ArmTrajectory fitted = result.arm.Trajectory();
  for (const ArmFrame& frame : fitted.frames) worst = std::max(worst, std::abs(frame.theta_rad[0] - 0.3));
  EXPECT_LT(worst, 0.15);
  const Accuracy a = CompareToTruth(synth.truth, fitted, o.rest_before_s, o.rest_before_s + o.travel_s);
  EXPECT_LE(a.curvature_rmse_per_m, 0.10 * 80.0);
  EXPECT_LE(a.centerline_rms_error_m, 0.0005);
}

TEST(Reconstruct, ShortTrackedCenterlineFitsTheWholeArm) {
  TravellingBendOptions o;
  o.centerline_length_fraction = 0.9;  // the last 2 cm not segmented
  const SyntheticTrack synth = MakeTravellingBendTrack(o);
  const ReconstructionResult result = Reconstruct(synth.track, Rod(), o.marker_arclengths_m, o.base_angle_rad, {});
  const Accuracy a =
      CompareToTruth(synth.truth, result.arm.Trajectory(), o.rest_before_s, o.rest_before_s + o.travel_s);
  EXPECT_LE(a.curvature_rmse_per_m, 0.10 * 80.0);
  EXPECT_LE(a.centerline_rms_error_m, 0.001);
}

// The tip carries no moment: with the bend resting near the tip (frames
// after the motion, bend centre at 0.17 m of 0.2 m) the fitted curvature
// decays to 0 at s = L instead of holding its last value, and the tip stays
// within 1 mm; the natural end (free_tip false) turns the tip further off.
TEST(Reconstruct, MomentFreeTipKeepsTheTipOnTheArm) {
  const TravellingBendOptions o;
  const SyntheticTrack synth = MakeTravellingBendTrack(o);
  ReconstructionOptions natural;
  natural.free_tip = false;
  const ReconstructionResult free = Reconstruct(synth.track, Rod(), o.marker_arclengths_m, o.base_angle_rad, {});
  const ReconstructionResult held = Reconstruct(synth.track, Rod(), o.marker_arclengths_m, o.base_angle_rad, natural);
  const ArmTrajectory free_arm = free.arm.Trajectory(), held_arm = held.arm.Trajectory();
  double free_worst = 0, held_worst = 0;
  for (std::size_t f = 125; f < synth.truth.frames.size(); ++f) {
    const ArmFrame& t = synth.truth.frames[f];
    free_worst = std::max(free_worst, std::hypot(t.x_m.back() - free_arm.frames[f].x_m.back(),
                                                 t.y_m.back() - free_arm.frames[f].y_m.back()));
    held_worst = std::max(held_worst, std::hypot(t.x_m.back() - held_arm.frames[f].x_m.back(),
                                                 t.y_m.back() - held_arm.frames[f].y_m.back()));
    EXPECT_EQ(free_arm.frames[f].kappa_per_m.back(), 0.0);
    EXPECT_EQ(held_arm.frames[f].kappa_per_m.back(), held_arm.frames[f].kappa_per_m[99]);
  }
  EXPECT_LT(free_worst, 0.001);
  EXPECT_GT(held_worst, free_worst);
}

TEST(Reconstruct, UserWeightsOverrideTheDataChoice) {
  const TravellingBendOptions o;
  const SyntheticTrack synth = MakeTravellingBendTrack(o);
  ReconstructionOptions options;
  options.chi_c_n_per_m = 123.0;
  options.chi_r_n_per_m = 45.0;
  options.chi_u_n_m4 = 6e-9;
  const ReconstructionResult result = Reconstruct(synth.track, Rod(), o.marker_arclengths_m, o.base_angle_rad, options);
  EXPECT_EQ(result.summary.chi_c_n_per_m, 123.0);
  EXPECT_EQ(result.summary.chi_r_n_per_m, 45.0);
  EXPECT_EQ(result.summary.chi_u_n_m4, 6e-9);
  EXPECT_EQ(result.summary.chi_c_source, WeightSource::kUser);
  EXPECT_EQ(result.summary.chi_r_source, WeightSource::kUser);
  EXPECT_EQ(result.summary.chi_u_source, WeightSource::kUser);
  // Temporal smoothing: a given time constant is used as given; 0 is off.
  ReconstructionOptions off;
  off.temporal_smoothing_s = 0.0;
  const ReconstructionResult unsmoothed = Reconstruct(synth.track, Rod(), o.marker_arclengths_m, o.base_angle_rad, off);
  EXPECT_EQ(unsmoothed.summary.temporal_smoothing_s, 0.0);
  EXPECT_EQ(unsmoothed.summary.temporal_smoothing_source, WeightSource::kUser);
  ReconstructionOptions given;
  given.temporal_smoothing_s = 0.04;
  const ReconstructionResult smoothed = Reconstruct(synth.track, Rod(), o.marker_arclengths_m, o.base_angle_rad, given);
  EXPECT_DOUBLE_EQ(smoothed.summary.temporal_smoothing_s, 0.04);
}

TEST(ReconstructionOptions, CheckNamesTheFieldTheValueAndTheRule) {
  ReconstructionOptions options;
  EXPECT_EQ(InputErrorOf([&] { options.Check(); }), "");
  options.elements = 3;
  EXPECT_EQ(InputErrorOf([&] { options.Check(); }), "reconstruction options: elements: must be in [4, 10000], got 3");
  EXPECT_EQ(InputErrorOf([&] { Reconstruct(CenterlineTrack{}, Rod(), {}, 0.0, options); }),
            "reconstruction options: elements: must be in [4, 10000], got 3");
  options = {};
  options.temporal_smoothing_s = -1;
  EXPECT_EQ(InputErrorOf([&] { options.Check(); }), "reconstruction options: temporal_smoothing: must be >= 0, got -1");
  options = {};
  options.solver.max_iterations = 0;
  EXPECT_EQ(InputErrorOf([&] { options.Check(); }),
            "reconstruction options: solver.max_iterations: must be >= 1, got 0");
}

TEST(Reconstruct, RejectsARodWithoutLengthAndArclengthsOffTheArm) {
  EXPECT_EQ(InputErrorOf([] { Reconstruct(CenterlineTrack{}, Rod(0.0), {}, 0.0, {}); }),
            "reconstruction: rod.length_m: must be > 0, got 0");
  EXPECT_EQ(InputErrorOf([] {
              Reconstruct(CenterlineTrack{}, Rod(0.2), {0.1, 0.3}, 0.0, {});
            }),
            "reconstruction: marker_arclengths_m[1]: must be in [0, 0.2], got 0.3");
}

TEST(Reconstruct, NothingUsableIsReportedNotThrown) {
  CenterlineTrack track;
  track.fps = 50;
  track.frames.resize(3);  // all ok == false
  const ReconstructionResult result = Reconstruct(track, Rod(), {}, 0.0, {});
  EXPECT_TRUE(result.arm.frames.empty());
  EXPECT_EQ(result.summary.frames_skipped, 3);
  EXPECT_FALSE(result.summary.message.empty());
  EXPECT_FALSE(result.summary.chi_c_n_per_m.has_value());
  EXPECT_FALSE(result.summary.centerline_noise_m.has_value());
}

// A reconstruction of `synth` and its accuracy over the motion (from 0 to
// travel_s), printed under `name`.
struct Measured {
  ReconstructionResult result;
  Accuracy accuracy;
};
Measured ReconstructAndCompare(const char* name, const SyntheticTrack& synth, double travel_s,
                               std::optional<double> base_angle_rad, const ReconstructionOptions& options = {}) {
  Measured m{Reconstruct(synth.track, Rod(), {}, base_angle_rad, options), {}};
  m.accuracy = CompareToTruth(synth.truth, m.result.arm.Trajectory(), 0.0, travel_s);
  Print(name, m.accuracy, m.result.summary);
  return m;
}

// A short clip: the bend travels for 2 s, filmed at 10 frames/s (21 frames).
TravellingBendOptions ShortClip() {
  TravellingBendOptions o;
  o.fps = 10.0;
  o.rest_before_s = 0.0, o.travel_s = 2.0, o.rest_after_s = 0.0;
  return o;
}

// A short clip of sparse points: 21 frames at 10 frames/s, 34 centerline
// points per frame at 1 mm per pixel, 0.05 px of white noise and tracking
// errors that are smooth along the arm (0.5 px RMS, correlated over 6 mm, as
// a mask's centerline wobbles). GCV takes the wobble for the arm and spends
// nearly every point's degree of freedom on it; its noise estimate then lies
// far below sigma_c, so the floor holds n - tr H at half the points.
TEST(Reconstruct, ShortSparseClipKeepsHalfThePointsDegreesOfFreedomForTheResiduals) {
  TravellingBendOptions o = ShortClip();
  o.meters_per_pixel = 0.001;
  o.centerline_points = 34;
  o.centerline_noise_px = 0.05;
  o.centerline_wobble_px = 0.5;
  o.centerline_wobble_length_m = 0.006;
  const SyntheticTrack synth = MakeTravellingBendTrack(o);
  ReconstructionOptions gcv_alone;
  gcv_alone.min_residual_dof_fraction = 0.0;
  const auto [floored, a] = ReconstructAndCompare("short sparse clip, residual degrees of freedom floored", synth,
                                                  o.travel_s, o.base_angle_rad);
  const auto [interpolating, b] =
      ReconstructAndCompare("short sparse clip, GCV alone", synth, o.travel_s, o.base_angle_rad, gcv_alone);

  const ReconstructionSummary& s = floored.summary;
  const double n = s.chi_c_points.value();
  EXPECT_EQ(n, 4 * 34);
  EXPECT_TRUE(s.residual_dof_floor_applies);
  EXPECT_TRUE(s.residual_dof_floor_bound);
  EXPECT_LT(s.gcv_noise_m.value(), 0.1 * s.centerline_noise_m.value());
  EXPECT_LT(s.chi_c_n_per_m.value(), s.gcv_chi_c_n_per_m.value());
  EXPECT_DOUBLE_EQ(s.residual_dof_floor.value(), 0.5 * n);
  EXPECT_GE(n - s.chi_c_hat_trace.value(), 0.49 * n);
  // GCV alone spends more than 90 % of the points' degrees of freedom.
  EXPECT_GT(interpolating.summary.chi_c_hat_trace.value(), 0.9 * n);

  EXPECT_LE(a.curvature_rmse_per_m, 0.12 * a.peak_abs_kappa_per_m);
  EXPECT_LT(a.curvature_rmse_per_m, 0.2 * b.curvature_rmse_per_m);
  EXPECT_LE(a.bend_point_max_error_m, 0.012);
  EXPECT_GE(a.speed_correlation, 0.99);
  EXPECT_LT(b.speed_correlation, 0.9);
  EXPECT_LE(a.peak_speed_relative_error, 0.05);
  EXPECT_LT(a.peak_speed_relative_error, b.peak_speed_relative_error);
}

// The base turn test (for a rig whose base direction is exact), when the
// base angle is not given: an arm clamped along the lab x axis is held there
// (the held fits explain the pilot frames as well as the per-frame angle
// does), which reads its curvature at the base better than a per-frame
// angle; a base that turns by 0.4 rad is fitted in every frame.
TEST(Reconstruct, TheBaseTurnTestHoldsAClampedBaseAndFitsATurningBaseInEveryFrame) {
  TravellingBendOptions o = ShortClip();
  o.centerline_points = 101;
  o.centerline_noise_px = 0.5;
  o.base_angle_rad = 0.0;
  const SyntheticTrack clamped = MakeTravellingBendTrack(o);
  ReconstructionOptions tested, untested;
  tested.base_turn_test = true;
  const auto [held, a] = ReconstructAndCompare("clamped base", clamped, o.travel_s, std::nullopt, tested);
  const auto [per_frame, b] =
      ReconstructAndCompare("clamped base, angle fitted per frame", clamped, o.travel_s, std::nullopt, untested);
  EXPECT_EQ(held.summary.base_angle_source, BaseAngleSource::kHeld);
  EXPECT_LT(held.summary.base_turn_statistic.value(), held.summary.base_turn_threshold.value());
  EXPECT_EQ(held.summary.base_turn_frames, 4);
  EXPECT_EQ(per_frame.summary.base_angle_source, BaseAngleSource::kFitted);
  EXPECT_FALSE(per_frame.summary.base_turn_statistic.has_value());
  for (const ArmFrame& frame : held.arm.Trajectory().frames) EXPECT_EQ(frame.theta_rad[0], 0.0);
  EXPECT_LT(a.curvature_rmse_per_m, 0.95 * b.curvature_rmse_per_m);

  o.base_turn_rad = 0.4;
  const SyntheticTrack turning = MakeTravellingBendTrack(o);
  const auto [fitted, c] = ReconstructAndCompare("turning base", turning, o.travel_s, std::nullopt, tested);
  const auto [held_wrongly, d] = ReconstructAndCompare("turning base, held at 0", turning, o.travel_s, 0.0);
  EXPECT_EQ(fitted.summary.base_angle_source, BaseAngleSource::kFitted);
  EXPECT_GT(fitted.summary.base_turn_statistic.value(), fitted.summary.base_turn_threshold.value());
  EXPECT_NEAR(fitted.summary.base_angle_max_rad.value() - fitted.summary.base_angle_min_rad.value(), 0.4, 0.1);
  EXPECT_LE(c.curvature_rmse_per_m, 0.05 * c.peak_abs_kappa_per_m);
  EXPECT_LT(c.curvature_rmse_per_m, 0.5 * d.curvature_rmse_per_m);
}

// How weakly the base turn test tells a fixed offset of the base tangent
// from base curvature (docs/reconstruction.md, "The base angle"): a clamp
// 0.03 or 0.05 rad off the lab x axis is held along it, 0.1 rad is told.
TEST(Reconstruct, TheBaseTurnTestHoldsSmallOffsetsOfTheClampAndTellsATenthOfARadian) {
  TravellingBendOptions o = ShortClip();
  o.centerline_points = 101;
  o.centerline_noise_px = 0.5;
  ReconstructionOptions tested;
  tested.base_turn_test = true;
  for (const auto& [offset_rad, source] : std::vector<std::pair<double, BaseAngleSource>>{
           {0.03, BaseAngleSource::kHeld}, {0.05, BaseAngleSource::kHeld}, {0.1, BaseAngleSource::kFitted}}) {
    o.base_angle_rad = offset_rad;
    const SyntheticTrack clamped = MakeTravellingBendTrack(o);
    char name[64];
    std::snprintf(name, sizeof name, "clamp %.2f rad off the axis, tested", offset_rad);
    const auto [result, accuracy] = ReconstructAndCompare(name, clamped, o.travel_s, std::nullopt, tested);
    std::printf("%s: statistic %.2f against %.2f\n", name, result.summary.base_turn_statistic.value(),
                result.summary.base_turn_threshold.value());
    EXPECT_EQ(result.summary.base_angle_source, source) << offset_rad << " rad";
  }
}

}  // namespace
}  // namespace octoarm::reconstruction
