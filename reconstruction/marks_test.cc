// The marks in a frame's cost (reconstruction.h):
//   1/2 chi_r |x(s_m) - x_hat|^2 + 1/2 chi_c sum_j dist(p_j, arm)^2 + prior.
// A mark moved by a known amount pulls the fitted arm by the share of the
// weights the cost implies, and a mark that contradicts the centerline shows
// in that frame's reported mark residual.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <vector>

#include "reconstruction/reconstruction.h"
#include "reconstruction/testing/synthetic_track.h"

namespace octoarm::reconstruction {
namespace {

using testing::MakeTravellingBendTrack;
using testing::SyntheticTrack;
using testing::TravellingBendOptions;

// A straight arm at base angle 0.3 rad, 41 exact centerline points (at most
// max_centerline_points, so none is averaged) and one exact mark at
// s_m = 0.18 m, over 9 still frames.
TravellingBendOptions StraightArm() {
  TravellingBendOptions o;
  o.peak_kappa_per_m = 0;
  o.fps = 20;
  o.rest_before_s = 0.1;
  o.travel_s = 0.1;
  o.rest_after_s = 0.2;
  o.centerline_points = 41;
  o.centerline_noise_px = 0;
  o.marker_arclengths_m = {0.18};
  o.mark_noise_px = 0;
  o.mark_missing_fraction = 0;
  o.outlier_offset_px = 0;
  return o;
}

// An arm too stiff to bend under these weights (uniform 1 cm section, E =
// 1e9 Pa: EI / L^3 is about 1e3 N/m against a mark of at most 100 N/m; the
// bending it allows moves the share below by less than 0.01 %): the fit can
// only turn it about its base, by phi.
RodParameters StiffRod() {
  RodParameters rod;
  rod.base_radius_m = rod.tip_radius_m = 0.01;
  rod.youngs_modulus_pa = 1e9;
  return rod;
}

ReconstructionOptions Plain(double chi_r, double chi_c, FrameSolver solver = FrameSolver::kChain) {
  ReconstructionOptions options;
  options.solver.method = solver;
  options.chi_r_n_per_m = chi_r;
  options.chi_c_n_per_m = chi_c;
  options.chi_u_n_m4 = 0;
  options.mark_loss = RobustLoss::kNone;
  options.centerline_loss = RobustLoss::kNone;
  options.temporal_smoothing_s = 0;
  options.log_summary = false;
  options.solver.function_tolerance = 1e-12;
  options.solver.parameter_tolerance = 1e-12;
  options.solver.gradient_tolerance = 1e-20;
  options.solver.max_iterations = 200;
  return options;
}

// The fitted arm's point at arc length s_m (node 90 of 100) in frame f.
Eigen::Vector2d PointAt(const ReconstructionResult& result, int f) {
  const ArmTrajectory arm = result.arm.Trajectory();
  return {arm.frames[f].x_m[90], arm.frames[f].y_m[90]};
}

// Turning the straight arm by phi moves the point at s by s phi across it:
// the cost is 1/2 chi_r (s_m phi - d)^2 + 1/2 chi_c sum_j (s_j phi)^2, so
//   s_m phi = d chi_r / (chi_r + chi_c sum_j s_j^2 / s_m^2):
// the centerline's weight against the mark is chi_c times its second moment
// about the base over s_m^2 (here 41 points at s_j = j L / 40:
// sum s_j^2 = 0.5535 m^2, over 0.0324 m^2 = 17.1). Both frame solvers.
class MarksWithSolver : public ::testing::TestWithParam<FrameSolver> {};

TEST_P(MarksWithSolver, AMovedMarkPullsTheArmByTheWeightsShare) {
  const TravellingBendOptions o = StraightArm();
  const SyntheticTrack exact = MakeTravellingBendTrack(o);
  const double d = 0.001;  // across the arm, to its left.
  const Eigen::Vector2d across(-std::sin(o.base_angle_rad), std::cos(o.base_angle_rad));
  SyntheticTrack moved = exact;
  for (TrackedFrame& frame : moved.track.frames) {
    ASSERT_EQ(frame.marks.size(), 1u);
    frame.marks[0].position_m += d * across;
    frame.marks[0].position_px = frame.marks[0].position_m / o.meters_per_pixel;
  }
  double second_moment = 0;
  for (int j = 0; j < o.centerline_points; ++j) second_moment += std::pow(0.2 * j / (o.centerline_points - 1), 2);
  const double s_m = 0.18;
  const double chi_c = 1.0;
  for (double chi_r : {5.0, 17.0, 100.0}) {
    const double share = chi_r / (chi_r + chi_c * second_moment / (s_m * s_m));
    const ReconstructionOptions options = Plain(chi_r, chi_c, GetParam());
    const ReconstructionResult at_rest = Reconstruct(exact.track, StiffRod(), {s_m}, std::nullopt, options);
    const ReconstructionResult pulled = Reconstruct(moved.track, StiffRod(), {s_m}, std::nullopt, options);
    ASSERT_EQ(pulled.arm.frames.size(), exact.track.frames.size());
    for (int f : {0, 4, 8}) {
      const Eigen::Vector2d shift = PointAt(pulled, f) - PointAt(at_rest, f);
      const double followed = shift.dot(across);
      std::printf("chi_r %g N/m, frame %d: the arm followed %.4f mm of the mark's %.1f mm (the cost's share %.4f)\n",
                  chi_r, f, 1e3 * followed, 1e3 * d, share);
      EXPECT_NEAR(followed / d, share, 0.01 * share)
          << "chi_r " << chi_r << " N/m, frame " << f << ": the arm's point at the mark moved " << 1e3 * followed
          << " mm of the mark's " << 1e3 * d << " mm; the cost's share is " << share;
      // The summary's residual is the part of d the arm did not follow.
      ASSERT_TRUE(pulled.summary.mark_rms_m[f].has_value());
      EXPECT_NEAR(*pulled.summary.mark_rms_m[f], (1 - share) * d, 0.01 * (1 - share) * d) << "frame " << f;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Marks, MarksWithSolver, ::testing::Values(FrameSolver::kChain, FrameSolver::kCeres),
                         [](const ::testing::TestParamInfo<FrameSolver>& info) {
                           return info.param == FrameSolver::kChain ? "Chain" : "Ceres";
                         });

// On the Table I arm (soft, bending freely), a mark that dominates the
// centerline takes the arm nearly all the way.
TEST(Marks, AHeavyMarkTakesTheSoftArmAlmostToIt) {
  const TravellingBendOptions o = StraightArm();
  const SyntheticTrack exact = MakeTravellingBendTrack(o);
  const double d = 0.002;
  const Eigen::Vector2d across(-std::sin(o.base_angle_rad), std::cos(o.base_angle_rad));
  SyntheticTrack moved = exact;
  for (TrackedFrame& frame : moved.track.frames) frame.marks[0].position_m += d * across;
  RodParameters rod;  // Table I
  const ReconstructionOptions options = Plain(1000, 1);
  const ReconstructionResult at_rest = Reconstruct(exact.track, rod, {0.18}, std::nullopt, options);
  const ReconstructionResult pulled = Reconstruct(moved.track, rod, {0.18}, std::nullopt, options);
  const double followed = (PointAt(pulled, 4) - PointAt(at_rest, 4)).dot(across);
  std::printf("soft arm: followed %.4f mm of %.1f mm\n", 1e3 * followed, 1e3 * d);
  EXPECT_GT(followed, 0.9 * d) << "the arm's point at the mark moved " << 1e3 * followed << " mm of " << 1e3 * d;
  EXPECT_LT(followed, 1.0 * d);
}

// One mark 40 px (20 mm) off in frame 20 of a travelling bend (marks 2 px
// noise, centerline 1 px): the robust loss holds the arm to its centerline,
// so the frame's RMS mark residual carries the offset over the frame's
// marks, about 20 mm / sqrt(marks), several times any other frame's.
TEST(Marks, AMarkContradictingTheCenterlineIsNamedByItsFramesResidual) {
  TravellingBendOptions o;
  o.rest_before_s = 0.1;
  o.travel_s = 0.6;
  o.rest_after_s = 0.1;
  o.outlier_frame = 20;
  o.outlier_marker = 4;  // s = 0.10 m
  o.outlier_offset_px = 40;
  const SyntheticTrack synth = MakeTravellingBendTrack(o);
  ReconstructionOptions options;
  options.temporal_smoothing_s = 0;
  options.log_summary = false;
  const ReconstructionResult result =
      Reconstruct(synth.track, RodParameters{}, o.marker_arclengths_m, o.base_angle_rad, options);
  const std::vector<std::optional<double>>& rms = result.summary.mark_rms_m;
  ASSERT_EQ(rms.size(), synth.track.frames.size());
  int worst = -1;
  double worst_rms = 0, second_rms = 0;
  for (std::size_t f = 0; f < rms.size(); ++f) {
    ASSERT_TRUE(rms[f].has_value()) << "frame " << f;
    if (*rms[f] > worst_rms) {
      second_rms = worst_rms;
      worst_rms = *rms[f];
      worst = static_cast<int>(f);
    } else {
      second_rms = std::max(second_rms, *rms[f]);
    }
  }
  const double offset_m = o.outlier_offset_px * o.meters_per_pixel;
  const double marks = static_cast<double>(synth.track.frames[20].marks.size());
  std::printf("frame %d: mark RMS %.2f mm (offset over %g marks: %.2f mm), next worst frame %.2f mm\n", worst,
              1e3 * worst_rms, marks, 1e3 * offset_m / std::sqrt(marks), 1e3 * second_rms);
  EXPECT_EQ(worst, 20) << "the frame with the contradicting mark has the largest mark residual";
  EXPECT_GT(worst_rms, 3 * second_rms);
  EXPECT_NEAR(worst_rms, offset_m / std::sqrt(marks), 0.15 * offset_m / std::sqrt(marks));
}

}  // namespace
}  // namespace octoarm::reconstruction
