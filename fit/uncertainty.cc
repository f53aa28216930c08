#include "fit/uncertainty.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

namespace octoarm::fit {
namespace {

// The number of independent residuals a block of serially correlated ones
// is worth: a rows x cols block (frames x nodes for kappa and the
// centerline, samples x 1 for a series) counts rows / tau, tau = 1 + 2 sum
// rho_k of the autocorrelations along time up to the first lag that is not
// positive (the integrated autocorrelation time, initial positive
// sequence). A frame's misfit along the arm counts once: the reconstruction
// draws each frame as one smooth curve, not as independent nodes. A misfit
// that is smooth over the movement counts a few times, however many frames
// sample it.
double EffectiveCount(const Eigen::Ref<const Eigen::VectorXd>& r, int rows, int cols) {
  const double energy = r.squaredNorm();
  if (!(energy > 0)) return rows;
  double tau = 1;
  for (int lag = 1; lag < rows; ++lag) {
    const double rho = r.head((rows - lag) * cols).dot(r.tail((rows - lag) * cols)) / energy;
    if (!(rho > 0)) break;
    tau += 2 * rho;
  }
  return std::max(1.0, rows / tau);
}

// The optimum z and the two points of a central difference along each component.
std::vector<Eigen::VectorXd> DifferenceStencil(const Eigen::VectorXd& z, double step) {
  std::vector<Eigen::VectorXd> points{z};
  for (int j = 0; j < z.size(); ++j) {
    const auto [plus, minus] = DifferencePoints(z, j, step);
    points.push_back(plus);
    points.push_back(minus);
  }
  return points;
}

// The optimum's cost per term, and the residuals' effective count.
void DescribeResiduals(const FitCost& cost, const Eigen::VectorXd& r, FitResult& result) {
  for (int term = 0; term < FitCost::kTermCount; ++term) {
    const int begin = cost.Offset(term), size = cost.Offset(term + 1) - begin;
    result.term_costs[term] = r.segment(begin, size).squaredNorm();
    if (size == 0) continue;
    const int frames = cost.FieldFrames(), nodes = cost.FieldNodes();
    if (term == FitCost::kKappa) {
      result.effective_residuals += EffectiveCount(r.segment(begin, size), frames, nodes);
    } else if (term == FitCost::kCenterline) {
      for (int axis = 0; axis < 2; ++axis) {
        result.effective_residuals += EffectiveCount(r.segment(begin + axis * size / 2, size / 2), frames, nodes);
      }
    } else {
      result.effective_residuals += EffectiveCount(r.segment(begin, size), size, 1);
    }
  }
}

// The Jacobian from DifferenceStencil's outcomes; unset when a simulation failed.
std::optional<Eigen::MatrixXd> JacobianOf(const std::vector<Eigen::VectorXd>& stencil,
                                          const std::vector<Evaluator::Outcome>& outcomes) {
  const int n = static_cast<int>(stencil.front().size());
  Eigen::MatrixXd jacobian(outcomes.front().residuals->size(), n);
  for (int j = 0; j < n; ++j) {
    const std::size_t up = static_cast<std::size_t>(1 + 2 * j), down = up + 1;
    if (!outcomes[up].residuals || !outcomes[down].residuals) return std::nullopt;
    jacobian.col(j) = (*outcomes[up].residuals - *outcomes[down].residuals) / (stencil[up](j) - stencil[down](j));
  }
  return jacobian;
}

// The covariance s^2 (J^T J)^-1 and region_threshold of `result`, and the
// sigma of each component (+inf along a direction the data leave flat).
Eigen::VectorXd GaussNewton(const Eigen::MatrixXd& jacobian, const Eigen::VectorXd& r, const Eigen::VectorXd& span,
                            const FitOptions& options, FitResult& result) {
  // In bound units, where "flat" means the same for every component; then
  // scaled to the parameters' own units.
  const int n = static_cast<int>(jacobian.cols());
  const double s2 = r.squaredNorm() / std::max(1.0, result.effective_residuals - n);
  result.region_threshold = r.squaredNorm() + 4 * s2;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(jacobian.transpose() * jacobian);
  const double largest = eigen.eigenvalues().maxCoeff();
  Eigen::MatrixXd unit_covariance = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd unconstrained = Eigen::VectorXd::Zero(n);
  for (int k = 0; k < n; ++k) {
    const double lambda = eigen.eigenvalues()(k);
    const Eigen::VectorXd v = eigen.eigenvectors().col(k);
    if (largest > 0 && lambda > options.flat_eigenvalue_ratio * largest) {
      unit_covariance += s2 / lambda * v * v.transpose();
    } else {  // numerically singular: the data do not determine this direction.
      unconstrained += v.cwiseAbs();
    }
  }
  result.covariance = span.asDiagonal() * unit_covariance * span.asDiagonal();
  Eigen::VectorXd sigma(n);
  for (int j = 0; j < n; ++j) {
    sigma(j) = unconstrained(j) > options.flat_component ? std::numeric_limits<double>::infinity()
                                                         : std::sqrt(result.covariance(j, j));
  }
  return sigma;
}

// result.sigma per parameter, and the intervals best -+ 2 sigma cut to the bounds.
void Intervals(const std::vector<FitParameter>& parameters, const Eigen::VectorXd& sigma, FitResult& result) {
  int j = 0;
  for (const FitParameter& p : parameters) {
    const Eigen::VectorXd s = sigma.segment(j, p.size());
    const Eigen::VectorXd& b = result.best[result.sigma.size()];
    result.sigma.push_back(s);
    result.interval_lower.push_back((b - 2 * s).cwiseMax(p.lower));
    result.interval_upper.push_back((b + 2 * s).cwiseMin(p.upper));
    j += p.size();
  }
}

// Where a profile evaluates along one component (bound units): evenly
// spaced points over the bounds and the optimum's own value.
std::vector<double> ProfileUnits(int points, double optimum) {
  std::vector<double> unit;
  for (int i = 0; i < points; ++i) unit.push_back(static_cast<double>(i) / (points - 1));
  unit.push_back(optimum);
  std::sort(unit.begin(), unit.end());
  unit.erase(std::unique(unit.begin(), unit.end()), unit.end());
  return unit;
}

}  // namespace

void EstimateUncertainty(Evaluator& evaluator, const Eigen::VectorXd& z_best, FitResult& result) {
  const int n = static_cast<int>(z_best.size());
  const std::vector<Eigen::VectorXd> stencil = DifferenceStencil(z_best, evaluator.options().derivative_step);
  const std::vector<Evaluator::Outcome> outcomes = evaluator.EvaluateAll(stencil, "derivative", result.evaluations);
  result.covariance = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd sigma = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity());
  if (outcomes.front().residuals) {
    const Eigen::VectorXd& r = *outcomes.front().residuals;
    DescribeResiduals(evaluator.cost(), r, result);
    if (const std::optional<Eigen::MatrixXd> jacobian = JacobianOf(stencil, outcomes)) {
      sigma = GaussNewton(*jacobian, r, evaluator.space().Span(), evaluator.options(), result);
    }
  }
  Intervals(evaluator.space().parameters(), sigma, result);
}

void ProfileCost(Evaluator& evaluator, const Eigen::VectorXd& z_best, FitResult& result) {
  const std::vector<FitParameter>& parameters = evaluator.space().parameters();
  std::vector<Eigen::VectorXd> points;
  std::vector<std::size_t> owner;  // the profile of each point.
  int flat = 0;
  for (std::size_t p = 0; p < parameters.size(); ++p) {
    const FitParameter& parameter = parameters[p];
    for (int c = 0; c < parameter.size(); ++c, ++flat) {
      CostProfile profile;
      profile.parameter = static_cast<int>(p);
      profile.component = c;
      for (double u : ProfileUnits(evaluator.options().profile_points, z_best(flat))) {
        Eigen::VectorXd z = z_best;
        z(flat) = u;
        points.push_back(z);
        owner.push_back(result.profiles.size());
        profile.values.push_back(parameter.lower(c) + u * (parameter.upper(c) - parameter.lower(c)));
      }
      result.profiles.push_back(profile);
    }
  }
  const std::vector<Evaluator::Outcome> outcomes = evaluator.EvaluateAll(points, "profile", result.evaluations);
  for (std::size_t k = 0; k < points.size(); ++k) {
    std::optional<double> cost;
    if (outcomes[k].residuals) cost = outcomes[k].residuals->squaredNorm();
    result.profiles[owner[k]].costs.push_back(cost);
  }
}

void WidenToRegion(FitResult& result) {
  // Every evaluated point within 4 s^2 of the best cost lies in the
  // likelihood-ratio 2-sigma region: the intervals reach it too, so a cost
  // that is flat along some direction (a target out of reach, whose distance
  // the movement barely shows) widens them however curved it is near the best.
  if (!result.region_threshold) return;
  for (const FitEvaluation& e : result.evaluations) {
    if (!e.cost || *e.cost > *result.region_threshold) continue;
    for (std::size_t i = 0; i < result.interval_lower.size(); ++i) {
      result.interval_lower[i] = result.interval_lower[i].cwiseMin(e.values[i]);
      result.interval_upper[i] = result.interval_upper[i].cwiseMax(e.values[i]);
    }
  }
}

}  // namespace octoarm::fit
