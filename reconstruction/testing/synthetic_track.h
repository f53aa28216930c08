#pragma once
// Synthetic ground truth for the reconstruction stage (and for the
// cross-stage tests): an arm whose curvature is a Gaussian bend travelling
// from base to tip with a minimum-jerk (bell-shaped) speed profile, like the
// paper's bend propagation; its exact centerline; and a CenterlineTrack of
// noisy centerline points and marks as tracking would hand it over, with
// missing marks, an outlying mark and frames flagged not ok.
//
// Uses core types only, so tests anywhere can link it.

#include <cstdint>
#include <vector>

#include "core/centerline.h"
#include "core/trajectory.h"

namespace octoarm::reconstruction::testing {

struct TravellingBendOptions {
  double arm_length_m = 0.2;
  double base_angle_rad = 0.3;
  // The base turns by this much during the motion, with the bend's
  // minimum-jerk profile (0: a clamped base).
  double base_turn_rad = 0.0;
  // kappa(s, t) = peak * exp(-(s - c(t))^2 / (2 width^2)).
  double peak_kappa_per_m = 80.0;
  double bend_width_m = 0.015;
  double start_center_m = 0.03;  // c before the motion.
  double end_center_m = 0.17;    // c after it.
  double fps = 50.0;
  double rest_before_s = 0.5, travel_s = 2.0, rest_after_s = 0.5;

  double meters_per_pixel = 0.0005;
  int centerline_points = 150;
  // Tracked centerline as a fraction of the arm (< 1: tip lost).
  double centerline_length_fraction = 1.0;
  double centerline_noise_px = 1.0;  // per coordinate, Gaussian.
  // Errors correlated along the arm, as a mask's centerline wobbles: each
  // frame's points move along the arm's normal by white noise smoothed with
  // a Gaussian of this standard deviation in arc length, scaled to an RMS
  // of centerline_wobble_px. 0: none.
  double centerline_wobble_px = 0.0;
  double centerline_wobble_length_m = 0.005;

  // Marks at these arc lengths (ids 0, 1, ... base to tip).
  std::vector<double> marker_arclengths_m = {0.02, 0.04, 0.06, 0.08, 0.10, 0.12, 0.14, 0.16, 0.18, 0.195};
  double mark_noise_px = 2.0;
  double mark_missing_fraction = 0.2;
  // One mark moved this far (x direction) in one frame; frame -1 = the middle frame.
  int outlier_frame = -1;
  int outlier_marker = 5;
  double outlier_offset_px = 30.0;

  // Frames flagged ok = false (their data are garbage: a far-off centerline).
  std::vector<int> invalid_frames;

  int truth_elements = 100;  // truth sampled on the same node grid as the reconstruction.
  std::uint32_t seed = 1;
};

struct SyntheticTrack {
  CenterlineTrack track;
  ArmTrajectory truth;  // exact x, y, theta, kappa at truth_elements + 1 nodes per frame.
  std::vector<double> marker_arclengths_m;
};

// Centre of the bend at time t (minimum-jerk between start and end centre).
double TravellingBendCenter(const TravellingBendOptions& options, double t_s);

SyntheticTrack MakeTravellingBendTrack(const TravellingBendOptions& options = {});

// A mark of `marker` at `position_m` (pixel position zero), for tracks
// built by hand.
FrameMark MarkAt(int marker, const Eigen::Vector2d& position_m);

}  // namespace octoarm::reconstruction::testing
