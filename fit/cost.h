#pragma once
// The fit's cost (docs/fit.md, "The cost"): how far a simulated arm moves
// from the video's, as residuals a least-squares search can use.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "compare/compare.h"
#include "core/analysis/bend.h"
#include "core/check.h"
#include "core/trajectory.h"

namespace octoarm::fit {

// The weight of each term of the cost; a zero weight leaves the term out.
struct FitCostWeights {
  double path = 1;        // the bend point's arc length s(t) / L.
  double profile = 1;     // the bend-speed profile, normalised by its peak.
  double kappa = 1;       // kappa(s, t) / its RMS over the video's movement.
  double centerline = 0;  // the centerline positions / L.
};

struct FitCostOptions {
  FitCostWeights weights;
  // The movement whose frames are compared: the span of the video's
  // bend-speed profile (compare.h's onset rule).
  compare::ComparisonOptions comparison;
  BendOptions bend;  // how the simulated arm's bend is tracked (as the video's), and the 1 Hz filter.
  // Throws InputError naming the field.
  void Check(const OptionsCheck& check = OptionsCheck("fit cost")) const;
};

// The cost of a simulated arm against the video at the video's frames in its
// movement (the span of its bend-speed profile, from `start_s` on): each term
// a block of dimensionless residuals scaled by sqrt(weight / block size), so
// the cost is the sum over terms of weight x the mean squared residual,
// whatever the frame rate or the number of nodes.
//
// Both sides are measured on one time axis (the video's), so the cost moves
// continuously with the parameters: the bend point's arc length in every
// frame is its track's, linear across the track's gaps and L once the bend
// has left through the tip; the profile is the 1 Hz low-passed speed of the
// material at that point, over the whole record, divided by its peak within
// the movement. (A comparison's own normalisation, onset to end of the main
// segment, jumps by a frame when a segment ends a frame earlier.)
class FitCost {
 public:
  // `video_arm` and `video_bend` must outlive the cost. Throws InputError
  // when the video has no movement to fit.
  FitCost(const ArmTrajectory& video_arm, const BendTrack& video_bend, double start_s, const FitCostOptions& options);

  enum Term { kPath, kProfile, kKappa, kCenterline, kTermCount };
  static const char* TermName(int term);

  int ResidualCount() const { return offsets_[kTermCount]; }
  // Residuals [offsets(term), offsets(term + 1)) belong to `term`.
  int Offset(int term) const { return offsets_[term]; }
  // The kappa block is a frames x nodes field; the centerline block two of
  // them (x, then y).
  int FieldFrames() const { return static_cast<int>(frames_.size()); }
  int FieldNodes() const { return static_cast<int>(video_->s_m.size()); }
  double start_s() const { return start_s_; }
  double movement_begin_s() const { return begin_s_; }
  double movement_end_s() const { return end_s_; }

  // The residuals of an arm simulated from ScenarioFromVideo (time 0 =
  // video time start_s, lab frame origin at that frame's base).
  Eigen::VectorXd Residuals(const ArmTrajectory& simulated) const;
  // The bend path the path term compares: the simulated bend point's arc
  // length at each of the video's path samples (video time).
  std::vector<double> SimulatedPath(const ArmTrajectory& simulated) const;
  const std::vector<double>& path_t_s() const { return path_t_; }
  const std::vector<double>& path_s_m() const { return path_s_; }

 private:
  const ArmTrajectory* video_;
  FitCostOptions options_;
  double start_s_ = 0, begin_s_ = 0, end_s_ = 0, length_m_ = 0;
  Eigen::Vector2d base_origin_m_ = Eigen::Vector2d::Zero();
  // The bend point's arc length in every frame of `arm` (video time =
  // frame time + shift), and the normalised material speed there.
  double BendPointAt(const BendTrack& bend, double t_s) const;
  std::vector<double> PathOf(const BendTrack& simulated_bend) const;
  std::vector<double> BendPointPerFrame(const BendTrack& bend, const ArmTrajectory& arm) const;
  std::optional<std::vector<double>> NormalisedSpeed(ArmTrajectory arm, const std::vector<double>& s_m,
                                                     double shift_s) const;

  std::vector<double> path_t_, path_s_;      // the video's bend point over the movement.
  std::vector<double> profile_t_, profile_;  // the video's normalised speed at its frames in the movement.
  std::vector<int> frames_;                  // video frames inside the movement.
  double kappa_scale_per_m_ = 1;
  int offsets_[kTermCount + 1] = {};
};

}  // namespace octoarm::fit
