#pragma once
// The reconstruction stage: tracked centerlines and marks (tracked frames)
// in, the arm's curvature, angle and centerline over time (ArmFrames) and
// its bend point and speed (BendTrack) out.
//
// Each frame is smoothed as in Kim et al. 2022 (ICRA), restricted to the
// plane: an inextensible rod of N elements whose base sits at the frame's
// tracked base (the centerline's first point, smoothed in time like the
// angles) at a base angle fitted with the rest, minimises
//   J = 1/2 int EI kappa^2 ds + 1/2 chi_u int (d kappa/ds)^2 ds
//     + 1/2 chi_r sum_i rho(|x(s_i) - x_hat_i|^2)       (marks, robust loss rho)
//     + 1/2 chi_c sum_j rho(dist(p_j, arm)^2)           (tracked centerline points)
// with the rod's tapered EI(s), solved per frame (FrameSolver) and
// warm-started from the previous frame. Ceres is an implementation detail:
// it does not appear in this header.
//
// Memory is flat in the number of frames but for the fitted angles (the
// temporal smoothing needs their whole series) and a few numbers per frame:
// the input frames are read in passes, a few dozen pilot frames are kept,
// and the output frames are made from the fitted angles as they are read.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/analysis/bend.h"
#include "core/centerline.h"
#include "core/check.h"
#include "core/frame_sequence.h"
#include "core/scenario.h"
#include "core/trajectory.h"

namespace octoarm::reconstruction {

enum class RobustLoss { kNone, kHuber, kCauchy };

// How one frame's cost is minimised. Both solvers minimise the same J
// (same terms, same robust losses) to the same tolerances.
enum class FrameSolver {
  // Levenberg-Marquardt whose normal equations are solved by a recursion
  // along the rod's chain of elements, O(N) per iteration.
  kChain,
  // Ceres with dense normal Cholesky, O(N^3) per iteration: the reference.
  kCeres,
};

// One frame's solve: the solver and its limits.
struct SolverOptions {
  FrameSolver method = FrameSolver::kChain;
  int max_iterations = 50;
  double function_tolerance = 1e-7;  // relative cost change that ends a solve.
  double gradient_tolerance = 1e-10;
  double parameter_tolerance = 1e-8;
};

// A rest shape drawn from the rod prior at the data's temperature: J is
// chi_c sigma^2 times the negative log posterior of Gaussian centerline
// noise sigma, so the rest shape's prior residuals are drawn with that
// variance and the rest angles solved from them (less the rigid rotation
// the prior does not see). A fit to data perturbed by their noise with the
// prior so centred is a draw from the posterior (perturb-and-MAP, exact for
// a Gaussian posterior): the spread of the curvature the data do not
// resolve, where a smooth fit rounds a sharp feature, joins the noise's.
struct PriorDraw {
  std::uint64_t seed = 0;  // frame f draws from its own generator, seeded from (seed, f).
  double noise_m = 0.0;    // sigma.
};

struct ReconstructionOptions {
  // Rod elements N (N + 1 output nodes from base to tip).
  int elements = 100;

  // Weights in the units of the cost J above. Unset: chosen from the data
  // (ReconstructionSummary says how). chi_r: per mark [N/m]; chi_c: per
  // tracked centerline point [N/m]; chi_u [N m^4].
  std::optional<double> chi_r_n_per_m;
  std::optional<double> chi_c_n_per_m;
  std::optional<double> chi_u_n_m4;
  // When chi_u is unset: chi_u = mean(EI) * (smoothness_length_fraction * L)^2,
  // i.e. curvature may not change much over a tenth of the arm unless the
  // data demand it. Scale-free, so it holds for any arm.
  double smoothness_length_fraction = 0.1;
  // The free end carries no moment, EI kappa = 0 at s = L: the smoothness
  // term ends at kappa(L) = 0 instead of its natural d kappa/ds = 0, so the
  // fitted curvature decays towards the tip as far as the data allow
  // instead of holding the last value (which turns the thin tip by up to
  // 0.25 rad when a bend sits near it). The output's tip node then has
  // kappa 0. False: the natural end, tip node repeating its neighbour.
  bool free_tip = true;

  // Robust loss on the marks, with its scale in units of the mark noise
  // sigma: a mark several sigma off pulls with bounded force (Huber) or
  // none (Cauchy), so one mislabelled mark does not bend the arm.
  RobustLoss mark_loss = RobustLoss::kHuber;
  double mark_loss_scale_sigma = 2.0;
  // The same on the centerline points (segmentation blobs).
  RobustLoss centerline_loss = RobustLoss::kHuber;
  double centerline_loss_scale_sigma = 3.0;
  // Tracked centerline points are averaged in runs of consecutive points so
  // that at most this many residuals enter a frame (speed; the average of
  // m points carries their information with noise sigma / sqrt(m)).
  int max_centerline_points = 50;

  // Noise floor of the centerline [px]: the difference-based noise estimate
  // of a very smooth tracker output is not trusted below this.
  double min_centerline_noise_px = 0.2;
  // The floor on the residual degrees of freedom of the fits chi_c is
  // chosen on, n - tr H >= fraction n over their n centerline points, held
  // where GCV's weight implies less noise than the points are trusted to
  // (sum psi / (n - tr H) significantly below sigma_c^2, at test_level,
  // tested with at least the floor's residual degrees of freedom;
  // ChooseCenterlineWeight): GCV has
  // then taken smooth tracking errors for the arm (a mask's centerline
  // wobbles; few points and little white noise leave it nothing else to go
  // by), and its weight is lowered to where the floor binds. A point's
  // leverage H_jj is the weight of its own measurement in its fitted value;
  // a mean leverage above 1/2 makes the average fitted point more its own
  // measurement than the rest of the data and the prior together: the fits
  // interpolate rather than smooth. 0: GCV's weight as it is.
  double min_residual_dof_fraction = 0.5;
  // True, for an arm whose base tangent is known to lie along the lab x
  // axis (a rig whose base_direction_px is exact): when the base angle is
  // not given it is held at that axis unless the pilot frames'
  // centerline-only fits show the base turning, a likelihood-ratio test of
  // the held against the per-frame angle (BaseTurnTest in weights.h). The
  // data near the base decide a frame's base angle only weakly against its
  // curvature there (the elastic term is stiffest at the base), so a
  // per-frame angle reads part of a clamped base's curvature as a turn; but
  // the test tells a fixed offset from that curvature no better, and a
  // base_direction_px written by hand a few degrees off would then bend the
  // arm's first centimetres. False (the default): fitted in every frame, as
  // a session's base_direction_px is a rough direction.
  bool base_turn_test = false;
  // Significance level of the weight choice's two tests: GCV's noise
  // estimate below sigma_c (the floor above) and the base turning.
  double test_level = 0.01;
  // Frames used to choose the weights and estimate marker arc lengths
  // (spread evenly over the usable frames).
  int pilot_frames = 8;
  // Frames whose marks are projected onto centerline-only fits when the
  // marker arc lengths are estimated (the median over them is the estimate).
  int arclength_frames = 40;

  // Zero-phase temporal smoothing of the element angles over frames
  // (first-difference Whittaker smoother, time constant tau in seconds,
  // lambda = (tau / frame interval)^2); 0 = off. Unset: chosen from the
  // data by generalised cross-validation (ReconstructionSummary reports it).
  std::optional<double> temporal_smoothing_s;
  // Solve each frame from the previous frame's solution as well as from the
  // tracked centerline's own angles, keeping the lower cost (else from its
  // own angles only): a shape that changes fast between frames (a whipping
  // tip) can leave the previous solution in another local minimum.
  bool warm_start = true;
  // Frames with ok == false (or without usable data): true = bridged by
  // linear interpolation in time of the angles (kappa and base angle) of
  // the nearest fitted frames before and after; false = left out of the
  // output. Frames before the first or after the last fitted one are left
  // out either way (there is nothing to interpolate between).
  bool bridge_invalid_frames = true;

  SolverOptions solver;
  BendOptions bend;  // core/analysis/bend.h: peak, 1 Hz filter, onset/end.
  // Set (a bootstrap's replicates, BootstrapBendTracks): each frame's rod
  // prior is centred on a rest shape drawn from the prior itself
  // (PriorDraw), so that the fit to data drawn about an estimate is a draw
  // from the posterior about it. Unset: straight.
  std::optional<PriorDraw> prior_draw;
  // The summary's line in the log (false for a bootstrap's replicates).
  bool log_summary = true;

  // Throws InputError "reconstruction options: field: must be ..., got value"
  // for the first option out of range.
  void Check(const OptionsCheck& check = OptionsCheck("reconstruction options")) const;
};

// Where a weight comes from.
enum class WeightSource { kUser, kData };

// How the base angle was set: given by the caller, held at the lab x axis
// (the pilot fits show no turn), or fitted in every frame.
enum class BaseAngleSource { kUser, kHeld, kFitted };

struct ReconstructionSummary {
  // Weights used and where they come from; the weights, noise levels and
  // discrepancy ratio are unset when no frame could be fitted (`message`).
  std::optional<double> chi_r_n_per_m, chi_c_n_per_m, chi_u_n_m4;
  WeightSource chi_r_source = WeightSource::kData, chi_c_source = WeightSource::kData,
               chi_u_source = WeightSource::kData;
  std::optional<double> centerline_noise_m;  // sigma_c, difference-based estimate (or floor).
  std::optional<double> mark_noise_m;        // sigma_m, from the pilot fits' mark residuals.
  std::optional<double>
      discrepancy_ratio;    // pilot residual RMS / expected noise at the chosen chi_c (1 = discrepancy met).
  std::string weight_rule;  // how the weights were chosen.
  // The degrees of freedom of the centerline-only fits of the frames chi_c
  // is chosen on, at the chosen chi_c: their centerline points n and tr H
  // (unset when nothing was fitted); the floor on n - tr H
  // (ReconstructionOptions::min_residual_dof_fraction n). When chi_c is
  // chosen from the data: GCV's own weight and its noise estimate there
  // (sqrt(sum psi / (n - tr H)), per tracked point), whether the floor
  // applies (that estimate significantly below sigma_c) and whether it
  // lowered GCV's weight.
  std::optional<double> chi_c_points, chi_c_hat_trace, residual_dof_floor;
  std::optional<double> gcv_chi_c_n_per_m, gcv_noise_m;
  // The noise the fits at the chosen chi_c imply, sqrt(sum psi / (n - tr
  // H)) per tracked point, on the same frames (unset when tr H >= n).
  std::optional<double> fit_noise_m;
  bool residual_dof_floor_applies = false, residual_dof_floor_bound = false;
  // The base angle, and the test that decided it when it was not given:
  // unset then.
  BaseAngleSource base_angle_source = BaseAngleSource::kFitted;
  std::optional<double> base_turn_statistic, base_turn_threshold, base_turn_dof;
  int base_turn_frames = 0;
  // The pilot fits' base angles with the angle free, lowest and highest [rad].
  std::optional<double> base_angle_min_rad, base_angle_max_rad;
  // With the base angle fitted, how far from the base the frame fits leave
  // the elastic term out (FreeBaseLayerLength, docs/reconstruction.md), and
  // the tracked points per metre it is measured with; unset otherwise.
  std::optional<double> free_base_layer_m, centerline_points_per_m;
  double temporal_smoothing_s = 0.0;  // time constant used (0: none).
  WeightSource temporal_smoothing_source = WeightSource::kData;

  std::vector<std::optional<double>> marker_arclengths_m;  // per marker id; unset: never seen.
  bool marker_arclengths_estimated = false;
  std::vector<int> marker_arclength_samples;  // per id, frames in the median.

  // Per input frame.
  std::vector<std::optional<double>>
      fit_rms_m;  // RMS distance of the tracked centerline points to the arm; unset if not fitted.
  std::vector<std::optional<double>> mark_rms_m;  // RMS mark residual; unset without marks.
  std::vector<int> iterations;                    // solver iterations (0 if not fitted).
  std::vector<std::string> termination;           // termination type (Ceres' names), "bridged" or "skipped".
  int frames_fitted = 0, frames_bridged = 0, frames_skipped = 0;
  int frames_unconverged = 0;  // solves that hit the iteration limit.

  double wall_seconds = 0.0;
  double pilot_seconds = 0.0;  // part of wall_seconds spent choosing weights.
  std::string message;         // empty, or why nothing could be reconstructed.

  // One line: frames, weights, noise, time.
  std::string BriefReport() const;
};

struct ReconstructionResult {
  // One frame per fitted or bridged input frame, made on each replay from
  // the fitted states the result holds (copies of it share them);
  // arm.Trajectory() has them all in memory.
  ArmFrames arm;
  std::vector<int> frame_index;                  // TrackedFrame::index of each output frame.
  std::vector<bool> bridged;                     // per output frame.
  std::vector<std::optional<double>> fit_rms_m;  // per output frame (unset for bridged frames).
  BendTrack bend;                                // TrackBend(arm, options.bend).
  ReconstructionSummary summary;
};

// Reconstructs the arm over `track`, whose frames are read in order a few
// times (three passes; they may come from a file, TrackedFrameSpool).
// rod.length_m is the arm length.
// marker_arclengths_m: per marker id (empty: estimated, see the summary);
// base_angle_rad: the base tangent in the lab frame when it is known (an
// arm clamped in a rig); unset: fitted per frame, as `octoarm` does.
// Throws InputError when the options fail Check(), the rod length is not
// positive or a given marker arc length lies outside [0, rod.length_m].
ReconstructionResult Reconstruct(const FrameSequence<TrackedFrame>& track, const RodParameters& rod,
                                 const std::vector<double>& marker_arclengths_m, std::optional<double> base_angle_rad,
                                 const ReconstructionOptions& options = {});
// The same over a track in memory.
ReconstructionResult Reconstruct(const CenterlineTrack& track, const RodParameters& rod,
                                 const std::vector<double>& marker_arclengths_m, std::optional<double> base_angle_rad,
                                 const ReconstructionOptions& options = {});

// The noise levels a bootstrap of the reconstruction draws with, from its
// summary.
struct BootstrapNoise {
  // sigma per tracked point: the noise the fit implies (fit_noise_m, not
  // below centerline_noise_m), the temperature of the prior's draws.
  double centerline_m = 0.0;
  // (n - tr H) / n of the fits at the chosen chi_c: a fit's residuals are
  // smaller than the noise by its square root on average (the mean
  // leverage), and are spread by its inverse.
  double residual_dof_fraction = 1.0;
  double mark_m = 0.0;  // sigma_m per coordinate.
};
// The noise of a reconstruction as its summary states it.
BootstrapNoise BootstrapNoiseOf(const ReconstructionSummary& summary);

// The reconstruction's uncertainty by a bootstrap from its fit: each
// replicate is the fitted arm `fitted` (the reconstruction of `track`)
// measured again, with the tracking error in its two parts, and fitted
// with the rod prior centred on a draw from itself (PriorDraw at
// noise.centerline_m), so that a replicate's error is the posterior's
// spread, the curvature the data leave to the prior included.
// - The part the fit does not take for the arm, its residuals: every
//   tracked point of a used frame is put at its nearest point on the fitted
//   arm plus the residual (along the arm's tangent and normal there, over
//   sqrt(noise.residual_dof_fraction)) of the point at the same place along
//   the arm in the frame `shift` later, circularly over the used frames
//   (shift drawn per replicate), which keeps the error's shape along the arm
//   and from frame to frame. Marks sit at their fitted places plus Gaussian
//   noise of noise.mark_m per coordinate.
// - The part it takes for the arm, which no residual shows: the fit's
//   frame-to-frame jitter (the fourth difference in time of its nodes,
//   over sqrt(70)), added to each reconstructed replicate frame from a
//   frame drawn at random, with a random sign.
// Each replicate is reconstructed with `options` as given: pass the
// weights, temporal smoothing and marker arc lengths the reconstruction
// chose, so that the replicates are the same estimator on data whose truth
// is known, the fit: their deviations from it are the estimate's errors,
// bias included (compare::BandOf). Replicate r draws from its own
// generator seeded `seed + r`. Returns each replicate's bend track;
// `progress` (optional) hears (done, replicates).
std::vector<BendTrack> BootstrapBendTracks(const CenterlineTrack& track, const ArmTrajectory& fitted,
                                           const RodParameters& rod, const std::vector<double>& marker_arclengths_m,
                                           const ReconstructionOptions& options, const BootstrapNoise& noise,
                                           int replicates, std::uint64_t seed,
                                           const std::function<void(int, int)>& progress = {});

}  // namespace octoarm::reconstruction
