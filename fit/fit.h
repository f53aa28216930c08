#pragma once
// Fitting the feedback law to a video (paper Sec. VI, Fig. 5c): which
// scenario parameters make the simulated arm move like the reconstructed
// one, an inverse problem over the simulation. The simulation is a callback
// (the app simulates a scenario), so the fit sees arms and bend tracks
// only: the scenario a video starts (scenario_from_video.h), the cost
// (cost.h), a multi-start bounded Levenberg-Marquardt search (Ceres,
// search.h) and the uncertainty of its optimum (uncertainty.h). docs/fit.md
// gives the cost, the weights and the choices.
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

#include "core/check.h"
#include "core/trajectory.h"
#include "fit/cost.h"
#include "fit/scenario_from_video.h"

namespace octoarm::fit {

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
  // A local search stops once an iteration lowers the cost by less than
  // this fraction of it, or moves the parameters by less than
  // parameter_tolerance (relative, in bound units): Ceres' tolerances.
  double function_tolerance = 1e-7;
  double parameter_tolerance = 1e-6;
  // The covariance: an eigenvector of J^T J (bound units) whose eigenvalue
  // is below this fraction of the largest is a direction the data do not
  // determine, and a component whose entries in those eigenvectors sum, in
  // absolute value, above flat_component has no finite sigma.
  double flat_eigenvalue_ratio = 1e-12;
  double flat_component = 1e-3;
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

}  // namespace octoarm::fit
