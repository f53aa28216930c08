#pragma once
// Accuracy of a reconstructed arm against ground truth: curvature, bend
// point, centerline and bend speed errors; shared by this stage's tests and
// the cross-stage tests.
// Both trajectories must hold the same frames (same times) on the same s grid.

#include "core/analysis/bend.h"
#include "core/trajectory.h"

namespace octoarm::reconstruction::testing {

struct Accuracy {
  double peak_abs_kappa_per_m = 0.0;    // max |kappa| of the truth during the motion.
  double curvature_rmse_per_m = 0.0;    // over nodes and frames during the motion.
  double bend_point_max_error_m = 0.0;  // |s_peak - s_peak_true|, frames where both have a bend.
  int bend_point_frames = 0;
  double centerline_max_error_m = 0.0;  // node distance, every frame.
  double centerline_rms_error_m = 0.0;
  // TrackBend of both: filtered speed over the frames both main segments share.
  double speed_correlation = 0.0;
  double peak_speed_m_per_s = 0.0, true_peak_speed_m_per_s = 0.0;
  double peak_speed_relative_error = 0.0;
};

// "During the motion": frames with t in [motion_begin_s, motion_end_s].
Accuracy CompareToTruth(const ArmTrajectory& truth, const ArmTrajectory& reconstructed, double motion_begin_s,
                        double motion_end_s, const BendOptions& bend = {});

}  // namespace octoarm::reconstruction::testing
