#pragma once
// Fitting the feedback law to a video (paper Sec. VI, Fig. 5c): which
// scenario parameters make the simulated arm move like the reconstructed
// one. The simulation is a callback (the app simulates a scenario), so this
// stage sees arms and bend tracks only: the scenario a video starts, the
// cost, a multi-start bounded Levenberg-Marquardt search (Ceres) and the
// uncertainty of its optimum. docs/fit.md gives the cost, the weights and
// the choices.
//
//   const Scenario start = ScenarioFromVideo(video_arm, start_s, table_one);
//   const FitCost cost(video_arm, video_bend, start_s, {});
//   const FitResult fit = FitParameters(model, parameters, cost, {});

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "compare/compare.h"
#include "core/analysis/bend.h"
#include "core/analysis/signal.h"
#include "core/check.h"
#include "core/scenario.h"
#include "core/trajectory.h"

namespace octoarm::compare {

// `rest` started from the video's frame at `start_s` (the first frame at or
// after it): the initial curvature is that frame's kappa(s) and its base
// angle initial.base_angle; the base motion prescribes the measured
// theta(0, t) and r(0, t) of every later frame (relative to that frame's
// base, so it starts at the origin), low-passed by `base_filter` (zero
// phase; as measured when the frame rate is too low for it); the duration
// reaches the last frame
// and frames are output at the video's frame interval. Simulation time 0 is
// video time `start_s` of that frame. Throws InputError when no frame is at
// or after start_s.
Scenario ScenarioFromVideo(const ArmTrajectory& video, double start_s, Scenario rest,
                           const LowPassOptions& base_filter = {});

// The video's time of the frame ScenarioFromVideo starts from.
double StartFrameTime(const ArmTrajectory& video, double start_s);

// The time of the last frame at or before the onset of the video's movement
// (its bend-speed profile's threshold crossing, compare.h). Throws
// InputError when the video has no bend movement.
double MovementStartTime(const ArmTrajectory& video, const BendTrack& bend, const ComparisonOptions& options = {});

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
  ComparisonOptions comparison;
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

// One fitted quantity: a scenario field of one or more numbers.
struct FitParameter {
  std::string name;  // e.g. "control.mu_tilde", "target.position".
  Eigen::VectorXd lower, upper;
  Eigen::VectorXd initial;  // where the first start begins (clamped into the bounds).
  int size() const { return static_cast<int>(lower.size()); }
};

// The simulation for parameter values (one vector per FitParameter):
// the arm, or nullopt with `failure` set (e.g. the run diverged). Called
// from several threads at once.
using FitModel =
    std::function<std::optional<ArmTrajectory>(const std::vector<Eigen::VectorXd>& values, std::string& failure)>;

struct FitProgress {
  int evaluations = 0;
  int starts_done = 0, starts = 0;
  std::optional<double> best_cost;
};

struct FitOptions {
  // Local searches: the first from the parameters' initial values, the
  // others from points drawn uniformly inside the bounds by `seed`.
  int starts = 8;
  std::uint64_t seed = 1;
  int jobs = 0;  // parallel searches; 0 = the machine's cores.
  int max_iterations = 30;
  // Central differences in units of each component's bound width.
  double derivative_step = 1e-3;
  // Cost over each component through the optimum, others held: points
  // evenly spread over the bounds.
  int profile_points = 15;
  // Called after every evaluation (serialised), from the searching threads.
  std::function<void(const FitProgress&)> progress;
  void Check(const OptionsCheck& check = OptionsCheck("fit options")) const;
};

struct FitEvaluation {
  int start = -1;    // the local search, -1 for the profiles and the covariance.
  std::string kind;  // "search", "derivative", "profile".
  std::vector<Eigen::VectorXd> values;
  std::optional<double> cost;  // unset: the simulation failed...
  std::string failure;         // ...and why.
  double term_costs[4] = {};   // per FitCost::Term, when cost is set.
};

struct FitStart {
  std::vector<Eigen::VectorXd> initial, final;
  Eigen::VectorXd unit_final;  // `final` in bound units.
  std::optional<double> cost;  // unset when no evaluation of it succeeded.
  int iterations = 0;
  std::string termination;  // Ceres' message.
};

// The cost along one component through the optimum.
struct CostProfile {
  int parameter = 0, component = 0;
  std::vector<double> values;
  std::vector<std::optional<double>> costs;
};

struct FitResult {
  std::vector<Eigen::VectorXd> best;
  double cost = 0;
  double term_costs[FitCost::kTermCount] = {};  // at the optimum.
  // Gauss-Newton at the optimum: covariance s^2 (J^T J)^-1 over all
  // components (parameter order), s^2 = r^T r / (n_eff - p), n_eff the
  // residuals' effective count after serial correlation; a direction the
  // data do not constrain has infinite variance.
  Eigen::MatrixXd covariance;
  double effective_residuals = 0;
  std::vector<Eigen::VectorXd> sigma;  // +inf: not identified.
  // best -+ 2 sigma, widened to every evaluated point whose cost is within
  // region_threshold (best + 4 s^2), inside the bounds.
  std::vector<Eigen::VectorXd> interval_lower, interval_upper;
  std::optional<double> region_threshold;  // unset when the covariance could not be computed.
  std::vector<FitStart> starts;
  std::vector<CostProfile> profiles;
  std::vector<FitEvaluation> evaluations;  // the searches in start order, then the covariance's, then profiles.
};

// How FitResult's uncertainty is made, for files and reports.
inline constexpr char kFitUncertaintyMethod[] =
    "Gauss-Newton covariance at the optimum, s^2 (J^T J)^-1 from central differences, with s^2 the residual "
    "sum of squares over (effective residual count - parameters); each term's frames count divided by their "
    "misfit's integrated autocorrelation time, a frame's misfit along the arm once. Intervals are best +- 2 "
    "sigma, widened to every evaluated point whose cost is within 4 s^2 of the best (the likelihood-ratio 2-sigma "
    "region, as far as the evaluations reach), and cut to the bounds; a direction the data leave flat has no "
    "finite sigma.";

// Throws InputError for bad options or parameters, std::runtime_error when
// no evaluation succeeded (with the first failure).
FitResult FitParameters(const FitModel& model, const std::vector<FitParameter>& parameters, const FitCost& cost,
                        const FitOptions& options = {});

}  // namespace octoarm::compare
