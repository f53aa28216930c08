#pragma once
// What the search and the uncertainty share: the parameters in bound units,
// and the simulations at points of that space with their record.

#include <Eigen/Core>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "fit/fit.h"

namespace octoarm::fit {

// The parameters as one vector z in [0, 1]^n (each component scaled to its
// bounds), so that steps, tolerances and the random starts mean the same for
// a gain in 1/m and a position in metres.
class ParameterSpace {
 public:
  explicit ParameterSpace(const std::vector<FitParameter>& parameters);
  int size() const { return size_; }
  const std::vector<FitParameter>& parameters() const { return parameters_; }
  std::vector<Eigen::VectorXd> Values(const Eigen::VectorXd& z) const;
  // `values` in bound units, cut to the bounds.
  Eigen::VectorXd Unit(const std::vector<Eigen::VectorXd>& values) const;
  // Each component's bound width.
  Eigen::VectorXd Span() const;

 private:
  const std::vector<FitParameter>& parameters_;
  int size_ = 0;
};

// The two points of a central difference along component j of z, `step`
// either side, a side at a bound stopped there (one-sided).
std::pair<Eigen::VectorXd, Eigen::VectorXd> DifferencePoints(const Eigen::VectorXd& z, int j, double step);

// Simulations and their record: thread-safe.
class Evaluator {
 public:
  Evaluator(const FitModel& model, const ParameterSpace& space, const FitCost& cost, const FitOptions& options);

  const ParameterSpace& space() const { return space_; }
  const FitCost& cost() const { return cost_; }
  const FitOptions& options() const { return options_; }
  // The parallel evaluations: options.jobs, or one per core.
  int jobs() const { return jobs_; }

  struct Outcome {
    std::optional<Eigen::VectorXd> residuals;
    std::string failure;
  };
  // The residuals at z, recorded in `log` as an evaluation of `kind` for the
  // local search `start`.
  Outcome Evaluate(const Eigen::VectorXd& z, const char* kind, int start, std::vector<FitEvaluation>& log);
  // Every point in parallel, for no local search (start -1): the outcomes,
  // and the records appended to `log`, both in the points' order.
  std::vector<Outcome> EvaluateAll(const std::vector<Eigen::VectorXd>& points, const char* kind,
                                   std::vector<FitEvaluation>& log);
  void StartDone();

 private:
  const FitModel& model_;
  const ParameterSpace& space_;
  const FitCost& cost_;
  const FitOptions& options_;
  int jobs_ = 1;
  std::mutex mutex_;
  FitProgress progress_;
};

// The logs of parallel evaluations appended to `evaluations`, in order.
void AppendLogs(const std::vector<std::vector<FitEvaluation>>& logs, std::vector<FitEvaluation>& evaluations);

}  // namespace octoarm::fit
