#include "fit/search.h"

#include <ceres/ceres.h>

#include <random>
#include <stdexcept>
#include <string>

#include "core/parallel.h"
#include "core/random.h"

namespace octoarm::fit {
namespace {

// The residuals for Ceres, with central differences (one-sided at a bound)
// for the Jacobian. Ceres asks for the residuals of an accepted step again
// with the Jacobian, and for that Jacobian twice: the last point's are kept.
class SimulatedResiduals : public ceres::CostFunction {
 public:
  SimulatedResiduals(Evaluator& evaluator, int start, int residuals, int size, double step,
                     std::vector<FitEvaluation>& log)
      : evaluator_(evaluator), start_(start), step_(step), log_(log) {
    set_num_residuals(residuals);
    mutable_parameter_block_sizes()->push_back(size);
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const int n = parameter_block_sizes()[0];
    const Eigen::VectorXd z = Eigen::Map<const Eigen::VectorXd>(parameters[0], n);
    const std::optional<Eigen::VectorXd> r = At(z, "search");
    if (!r) return false;
    Eigen::Map<Eigen::VectorXd>(residuals, num_residuals()) = *r;
    if (jacobians == nullptr || jacobians[0] == nullptr) return true;
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> jacobian(jacobians[0],
                                                                                                num_residuals(), n);
    if (last_jacobian_) {  // Ceres asks twice at an accepted point
      jacobian = *last_jacobian_;
      return true;
    }
    for (int j = 0; j < n; ++j) {
      const auto [plus, minus] = DifferencePoints(z, j, step_);
      const Evaluator::Outcome up = evaluator_.Evaluate(plus, "derivative", start_, log_);
      const Evaluator::Outcome down = evaluator_.Evaluate(minus, "derivative", start_, log_);
      if (!up.residuals || !down.residuals) return false;
      jacobian.col(j) = (*up.residuals - *down.residuals) / (plus(j) - minus(j));
    }
    last_jacobian_ = jacobian;
    return true;
  }

  // The residuals at z, evaluated or kept from the last call.
  std::optional<Eigen::VectorXd> At(const Eigen::VectorXd& z, const char* kind) const {
    if (last_z_ && *last_z_ == z) return last_residuals_;
    const Evaluator::Outcome outcome = evaluator_.Evaluate(z, kind, start_, log_);
    last_z_ = z;
    last_residuals_ = outcome.residuals;
    last_jacobian_.reset();
    return last_residuals_;
  }

 private:
  Evaluator& evaluator_;
  int start_;
  double step_;
  std::vector<FitEvaluation>& log_;
  mutable std::optional<Eigen::VectorXd> last_z_;
  mutable std::optional<Eigen::VectorXd> last_residuals_;
  mutable std::optional<Eigen::MatrixXd> last_jacobian_;  // at last_z_
};

ceres::Solver::Options SolverOptions(const FitOptions& options) {
  ceres::Solver::Options solver;
  solver.minimizer_type = ceres::TRUST_REGION;
  solver.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = options.max_iterations;
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
  solver.function_tolerance = options.function_tolerance;
  solver.parameter_tolerance = options.parameter_tolerance;
  return solver;
}

// One bounded search from `start_point`, its evaluations into `log`.
FitStart SearchFrom(Evaluator& evaluator, int index, const Eigen::VectorXd& start_point,
                    std::vector<FitEvaluation>& log) {
  const ParameterSpace& space = evaluator.space();
  const int n = space.size();
  Eigen::VectorXd z = start_point;
  auto* residuals = new SimulatedResiduals(evaluator, index, evaluator.cost().ResidualCount(), n,
                                           evaluator.options().derivative_step, log);
  ceres::Problem problem;  // owns `residuals`.
  problem.AddResidualBlock(residuals, nullptr, z.data());
  for (int j = 0; j < n; ++j) {
    problem.SetParameterLowerBound(z.data(), j, 0.0);
    problem.SetParameterUpperBound(z.data(), j, 1.0);
  }
  ceres::Solver::Summary summary;
  ceres::Solve(SolverOptions(evaluator.options()), &problem, &summary);
  FitStart start;
  start.initial = space.Values(start_point);
  start.final = space.Values(z);
  start.unit_final = z;
  start.iterations = static_cast<int>(summary.iterations.size());
  start.termination = summary.message;
  if (std::optional<Eigen::VectorXd> r = residuals->At(z, "search")) start.cost = r->squaredNorm();
  return start;
}

}  // namespace

std::vector<Eigen::VectorXd> StartPoints(const ParameterSpace& space, const FitOptions& options) {
  std::vector<Eigen::VectorXd> initial;
  for (const FitParameter& p : space.parameters()) initial.push_back(p.initial);
  std::vector<Eigen::VectorXd> start_points{space.Unit(initial)};
  std::mt19937_64 rng(options.seed);
  while (static_cast<int>(start_points.size()) < options.starts) {
    Eigen::VectorXd z(space.size());
    for (int j = 0; j < space.size(); ++j) z(j) = UnitDraw(rng);
    start_points.push_back(z);
  }
  return start_points;
}

void SearchFromStarts(Evaluator& evaluator, const std::vector<Eigen::VectorXd>& start_points, FitResult& result) {
  result.starts.resize(start_points.size());
  std::vector<std::vector<FitEvaluation>> logs(start_points.size());
  ParallelFor(start_points.size(), evaluator.jobs(), [&](std::size_t i) {
    result.starts[i] = SearchFrom(evaluator, static_cast<int>(i), start_points[i], logs[i]);
    evaluator.StartDone();
  });
  AppendLogs(logs, result.evaluations);
}

const FitStart& BestStart(const FitResult& result) {
  const FitStart* best = nullptr;
  for (const FitStart& start : result.starts) {
    if (start.cost && (best == nullptr || *start.cost < *best->cost)) best = &start;
  }
  if (best != nullptr) return *best;
  std::string failure = "no evaluation";
  for (const FitEvaluation& e : result.evaluations) {
    if (!e.failure.empty()) {
      failure = e.failure;
      break;
    }
  }
  throw std::runtime_error("no simulation of the fit succeeded (first failure: " + failure + ")");
}

}  // namespace octoarm::fit
