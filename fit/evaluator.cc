#include "fit/evaluator.h"

#include <algorithm>

#include "core/parallel.h"

namespace octoarm::fit {

ParameterSpace::ParameterSpace(const std::vector<FitParameter>& parameters) : parameters_(parameters) {
  for (const FitParameter& p : parameters) size_ += p.size();
}

std::vector<Eigen::VectorXd> ParameterSpace::Values(const Eigen::VectorXd& z) const {
  std::vector<Eigen::VectorXd> values;
  int j = 0;
  for (const FitParameter& p : parameters_) {
    values.push_back(p.lower + (z.segment(j, p.size()).array() * (p.upper - p.lower).array()).matrix());
    j += p.size();
  }
  return values;
}

Eigen::VectorXd ParameterSpace::Unit(const std::vector<Eigen::VectorXd>& values) const {
  Eigen::VectorXd z(size_);
  int j = 0;
  for (std::size_t i = 0; i < parameters_.size(); ++i) {
    const FitParameter& p = parameters_[i];
    z.segment(j, p.size()) = ((values[i] - p.lower).array() / (p.upper - p.lower).array()).cwiseMax(0).cwiseMin(1);
    j += p.size();
  }
  return z;
}

Eigen::VectorXd ParameterSpace::Span() const {
  Eigen::VectorXd span(size_);
  int j = 0;
  for (const FitParameter& p : parameters_) {
    span.segment(j, p.size()) = p.upper - p.lower;
    j += p.size();
  }
  return span;
}

std::pair<Eigen::VectorXd, Eigen::VectorXd> DifferencePoints(const Eigen::VectorXd& z, int j, double step) {
  Eigen::VectorXd plus = z, minus = z;
  plus(j) = std::min(1.0, z(j) + step);
  minus(j) = std::max(0.0, z(j) - step);
  return {plus, minus};
}

Evaluator::Evaluator(const FitModel& model, const ParameterSpace& space, const FitCost& cost, const FitOptions& options)
    : model_(model), space_(space), cost_(cost), options_(options) {
  jobs_ = WorkerCount(options.jobs);
  progress_.starts = options.starts;
}

Evaluator::Outcome Evaluator::Evaluate(const Eigen::VectorXd& z, const char* kind, int start,
                                       std::vector<FitEvaluation>& log) {
  FitEvaluation record;
  record.start = start;
  record.kind = kind;
  record.values = space_.Values(z);
  Outcome outcome;
  if (std::optional<ArmTrajectory> arm = model_(record.values, outcome.failure)) {
    outcome.residuals = cost_.Residuals(*arm);
    if (!outcome.residuals->allFinite()) {
      outcome.residuals.reset();
      outcome.failure = "the cost is not finite";
    } else {
      record.cost = outcome.residuals->squaredNorm();
      for (int term = 0; term < FitCost::kTermCount; ++term) {
        record.term_costs[term] =
            outcome.residuals->segment(cost_.Offset(term), cost_.Offset(term + 1) - cost_.Offset(term)).squaredNorm();
      }
    }
  }
  record.failure = outcome.failure;
  log.push_back(record);
  const std::lock_guard lock(mutex_);
  ++progress_.evaluations;
  if (record.cost && (!progress_.best_cost || *record.cost < *progress_.best_cost)) progress_.best_cost = record.cost;
  if (options_.progress) options_.progress(progress_);
  return outcome;
}

std::vector<Evaluator::Outcome> Evaluator::EvaluateAll(const std::vector<Eigen::VectorXd>& points, const char* kind,
                                                       std::vector<FitEvaluation>& log) {
  std::vector<Outcome> outcomes(points.size());
  std::vector<std::vector<FitEvaluation>> logs(points.size());
  ParallelFor(points.size(), jobs_, [&](std::size_t k) { outcomes[k] = Evaluate(points[k], kind, -1, logs[k]); });
  AppendLogs(logs, log);
  return outcomes;
}

void Evaluator::StartDone() {
  const std::lock_guard lock(mutex_);
  ++progress_.starts_done;
  if (options_.progress) options_.progress(progress_);
}

void AppendLogs(const std::vector<std::vector<FitEvaluation>>& logs, std::vector<FitEvaluation>& evaluations) {
  for (const std::vector<FitEvaluation>& log : logs) evaluations.insert(evaluations.end(), log.begin(), log.end());
}

}  // namespace octoarm::fit
