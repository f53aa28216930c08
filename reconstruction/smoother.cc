#include "reconstruction/smoother.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>

#include "core/polyline.h"
#include "reconstruction/cost_functions/centerline_distance_cost.h"
#include "reconstruction/cost_functions/elastic_cost.h"
#include "reconstruction/cost_functions/mark_position_cost.h"
#include "reconstruction/cost_functions/rod_prior_cost.h"
#include "reconstruction/cost_functions/smoothness_cost.h"
#include "reconstruction/frame_terms.h"

namespace octoarm::reconstruction {

RodGrid RodGrid::Make(const RodParameters& rod, int elements) {
  RodGrid grid;
  grid.elements = elements;
  grid.length_m = rod.length_m;
  grid.element_length_m = rod.length_m / elements;
  grid.bending_stiffness_n_m2.resize(elements);
  for (int k = 0; k < elements; ++k) grid.bending_stiffness_n_m2[k] = rod.BendingStiffnessAt(k * grid.element_length_m);
  // Mean over the arm by the midpoint rule on the element centres.
  double sum = 0.0;
  for (int k = 0; k < elements; ++k) sum += rod.BendingStiffnessAt((k + 0.5) * grid.element_length_m);
  grid.mean_bending_stiffness_n_m2 = sum / elements;
  return grid;
}

FrameData CenterlineData(const TrackedFrame& frame, int max_points) {
  FrameData data;
  const int m = static_cast<int>(frame.centerline_m.size());
  const int run = std::max(1, (m + max_points - 1) / max_points);
  for (int start = 0; start < m; start += run) {
    const int end = std::min(m, start + run);
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (int j = start; j < end; ++j) sum += frame.centerline_m[j];
    data.points_m.push_back(sum / (end - start));
    data.point_counts.push_back(end - start);
  }
  return data;
}

std::vector<MarkObservation> MarkObservations(const TrackedFrame& frame,
                                              const std::vector<std::optional<double>>& arclengths_m) {
  std::vector<MarkObservation> marks;
  for (const FrameMark& mark : frame.marks) {
    if (mark.marker < 0 || mark.marker >= static_cast<int>(arclengths_m.size())) continue;
    const std::optional<double> s = arclengths_m[mark.marker];
    if (s) marks.push_back({mark.marker, mark.position_m, *s});
  }
  return marks;
}

FrameSolve SolveFrame(const RodGrid& grid, const FrameData& data, const FrameWeights& weights,
                      const FrameState& initial, bool fit_base_angle, const SolverOptions& options) {
  return options.method == FrameSolver::kCeres ? SolveFrameCeres(grid, data, weights, initial, fit_base_angle, options)
                                               : SolveFrameChain(grid, data, weights, initial, fit_base_angle, options);
}

PilotSolve SolvePilotFrame(const RodGrid& grid, const FrameData& data, const FrameWeights& weights,
                           const FrameState& initial, const FrameState* alternative, bool fit_base_angle,
                           const SolverOptions& options, bool influence) {
  if (options.method == FrameSolver::kChain) {
    return SolvePilotFrameChain(grid, data, weights, initial, alternative, fit_base_angle, options, influence);
  }
  const FrameWeights centerline_only = CenterlineOnly(weights);
  const bool from_alternative = alternative != nullptr && FrameCost(grid, data, centerline_only, *alternative) <
                                                              FrameCost(grid, data, centerline_only, initial);
  PilotSolve pilot;
  pilot.solve =
      SolveFrameCeres(grid, data, centerline_only, from_alternative ? *alternative : initial, fit_base_angle, options);
  if (!influence) return pilot;
  pilot.leverage = CenterlineLeverages(grid, data, centerline_only, pilot.solve.state, fit_base_angle);
  if (pilot.leverage.empty()) return pilot;
  const RodShape shape(grid, pilot.solve.state.theta_rad);
  int hint = -1;
  for (const Eigen::Vector2d& point : data.points_m) pilot.residual_m.push_back(shape.CenterlineResidual(point, &hint));
  return pilot;
}

FrameSolve SolveFrameCeres(const RodGrid& grid, const FrameData& data, const FrameWeights& weights,
                           const FrameState& initial, bool fit_base_angle, const SolverOptions& limits) {
  const int n = grid.elements;
  const double h = grid.element_length_m;
  FrameSolve solve;
  solve.state = initial;
  FrameState& state = solve.state;
  double* base = &state.base_angle_rad;
  double* theta = state.theta_rad.data();

  // Losses are shared by many residual blocks; the problem must not delete them.
  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  std::vector<std::unique_ptr<ceres::LossFunction>> losses;

  problem.AddParameterBlock(base, 1);
  problem.AddParameterBlock(theta, n);
  if (!fit_base_angle) problem.SetParameterBlockConstant(base);

  auto* prior = new RodPriorCost(n);
  AddRodPriorTerms(grid, weights, fit_base_angle, *prior);
  prior->Finalize();
  prior->SetRest(data.rest_angles_rad);
  problem.AddResidualBlock(prior, nullptr, base, theta);

  if (weights.chi_c_n_per_m > 0) {
    losses.push_back(CenterlineLoss(weights));
    ceres::LossFunction* loss = losses.back().get();
    for (std::size_t j = 0; j < data.points_m.size(); ++j) {
      problem.AddResidualBlock(
          CenterlineDistanceCost::Create(data.points_m[j], h, n, CenterlineSqrtWeight(weights, data.point_counts[j])),
          loss, theta);
    }
  }
  if (weights.chi_r_n_per_m > 0 && !data.marks.empty()) {
    losses.push_back(MarkLoss(weights));
    ceres::LossFunction* loss = losses.back().get();
    for (const MarkObservation& mark : data.marks) {
      problem.AddResidualBlock(
          MarkPositionCost::Create(mark.position_m, mark.arclength_m, h, n, MarkSqrtWeight(weights)), loss, theta);
    }
  }

  ceres::Solver::Options options;
  // A small dense problem (N unknowns, a few hundred residuals): the
  // normal equations are N x N and cheap to factor.
  options.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  options.max_num_iterations = limits.max_iterations;
  options.function_tolerance = limits.function_tolerance;
  options.gradient_tolerance = limits.gradient_tolerance;
  options.parameter_tolerance = limits.parameter_tolerance;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  solve.cost = summary.final_cost;
  solve.iterations = static_cast<int>(summary.iterations.size()) - 1;
  solve.termination = ceres::TerminationTypeToString(summary.termination_type);
  solve.converged = summary.termination_type == ceres::CONVERGENCE;
  return solve;
}

void RodShape::Set(const RodGrid& grid, const std::vector<double>& theta_rad) {
  const int n = grid.elements;
  element_length_m = grid.element_length_m;
  node_m.resize(n + 1);
  tangent.resize(n);
  double x = 0.0, y = 0.0;
  node_m[0] = Eigen::Vector2d::Zero();
  for (int k = 0; k < n; ++k) {
    const double c = std::cos(theta_rad[k]), s = std::sin(theta_rad[k]);
    tangent[k] = Eigen::Vector2d(c, s);
    x += element_length_m * c;
    y += element_length_m * s;
    node_m[k + 1] = Eigen::Vector2d(x, y);
  }
}

namespace {

// Elements per block of the nearest-element search. A block of B elements
// lies within B h / 2 of its middle node (the arc is B h long).
constexpr int kBlock = 8;

}  // namespace

int RodShape::NearestElement(const Eigen::Vector2d& point_m, int hint) const {
  const int n = elements();
  double best = std::numeric_limits<double>::infinity();
  int nearest = 0;
  // The first of the nearest, as the plain scan over all elements finds it.
  auto consider = [&](int j) {
    const double d2 = ElementDistanceSquared(point_m.x() - node_m[j].x(), point_m.y() - node_m[j].y(), tangent[j].x(),
                                             tangent[j].y(), element_length_m, j, n);
    if (d2 < best || (d2 == best && j < nearest)) {
      best = d2;
      nearest = j;
    }
  };
  // The end elements extend as lines (no bound holds them); the hint's
  // neighbourhood makes `best` small before the blocks are bounded.
  consider(0);
  consider(n - 1);
  if (hint >= 0 && hint < n) {
    for (int j = std::max(1, hint - 1); j <= std::min(n - 2, hint + 1); ++j) consider(j);
  }
  // Blocks farther than reach = sqrt(best (1 + 1e-9)) plus their radius
  // are skipped, compared in squares: only when every element of the block
  // is farther than the best by far more than rounding.
  double reach_of = -1.0, reach = 0.0;
  for (int first = 1; first < n - 1; first += kBlock) {
    const int last = std::min(n - 1, first + kBlock);  // elements [first, last)
    const int middle = (first + last + 1) / 2;
    const double radius = element_length_m * (0.5 * (last - first) + 1.0);
    if (best != reach_of) {
      reach_of = best;
      reach = std::sqrt(best * (1 + 1e-9));
    }
    if ((point_m - node_m[middle]).squaredNorm() > (radius + reach) * (radius + reach)) continue;
    for (int j = first; j < last; ++j) consider(j);
  }
  return nearest;
}

double RodShape::CenterlineResidual(const Eigen::Vector2d& point_m, int* hint) const {
  const int k = NearestElement(point_m, hint != nullptr ? *hint : -1);
  if (hint != nullptr) *hint = k;
  const Eigen::Vector2d d = point_m - node_m[k];
  const Eigen::Vector2d& t = tangent[k];
  return SignedDistance(d.x(), d.y(), t.x(), t.y(),
                        ProjectOntoElement(d.x(), d.y(), t.x(), t.y(), element_length_m, k, elements()));
}

Eigen::Vector2d RodShape::PositionAt(double s_m) const {
  const double length = elements() * element_length_m;
  s_m = std::clamp(s_m, 0.0, length);
  const int k = ElementAt(s_m, element_length_m, elements());
  return node_m[k] + (s_m - k * element_length_m) * tangent[k];
}

void NodePositions(const RodGrid& grid, const FrameState& state, std::vector<double>& x_m, std::vector<double>& y_m) {
  const int n = grid.elements;
  x_m.assign(n + 1, 0.0);
  y_m.assign(n + 1, 0.0);
  for (int k = 0; k < n; ++k) {
    x_m[k + 1] = x_m[k] + grid.element_length_m * std::cos(state.theta_rad[k]);
    y_m[k + 1] = y_m[k] + grid.element_length_m * std::sin(state.theta_rad[k]);
  }
}

Eigen::Vector2d PositionAt(const RodGrid& grid, const FrameState& state, double s_m) {
  return RodShape(grid, state.theta_rad).PositionAt(s_m);
}

double CenterlineResidual(const RodGrid& grid, const FrameState& state, const Eigen::Vector2d& point_m) {
  return RodShape(grid, state.theta_rad).CenterlineResidual(point_m);
}

Eigen::Matrix2Xd NodeMatrix(const RodGrid& grid, const FrameState& state) {
  std::vector<double> x, y;
  NodePositions(grid, state, x, y);
  Eigen::Matrix2Xd nodes(2, x.size());
  for (std::size_t k = 0; k < x.size(); ++k) nodes.col(static_cast<Eigen::Index>(k)) << x[k], y[k];
  return nodes;
}

double NearestArclength(const RodGrid& grid, const FrameState& state, const Eigen::Vector2d& point_m,
                        double* distance_m) {
  return NearestArclength(grid, NodeMatrix(grid, state), point_m, distance_m);
}

double NearestArclength(const RodGrid& grid, const Eigen::Matrix2Xd& nodes, const Eigen::Vector2d& point_m,
                        double* distance_m) {
  const PolylineProjection nearest = ProjectOntoPolyline(point_m, nodes);
  if (distance_m != nullptr) *distance_m = nearest.distance;
  return nearest.segment * grid.element_length_m + nearest.fraction * grid.element_length_m;
}

FrameState StateFromPolyline(const RodGrid& grid, const std::vector<Eigen::Vector2d>& polyline_m) {
  FrameState state;
  state.theta_rad.assign(grid.elements, 0.0);
  const std::size_t m = polyline_m.size();
  if (m < 2) return state;
  // Arc length along the polyline averaged over runs of 7 points: pixel
  // noise lengthens a raw polyline (each segment by about sigma^2 / spacing),
  // which would place every bend too far out along the arm.
  constexpr std::size_t kRun = 3;  // points on each side.
  std::vector<Eigen::Vector2d> averaged(m);
  for (std::size_t j = 0; j < m; ++j) {
    const std::size_t first = j >= kRun ? j - kRun : 0, last = std::min(m - 1, j + kRun);
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (std::size_t i = first; i <= last; ++i) sum += polyline_m[i];
    averaged[j] = sum / static_cast<double>(last - first + 1);
  }
  std::vector<double> arclength(m, 0.0);
  for (std::size_t j = 1; j < m; ++j) arclength[j] = arclength[j - 1] + (averaged[j] - averaged[j - 1]).norm();
  const double total = arclength.back();
  auto at = [&](double s) -> Eigen::Vector2d {
    s = std::clamp(s, 0.0, total);
    const std::size_t i = std::min<std::size_t>(
        m - 1, std::max<std::size_t>(1, std::upper_bound(arclength.begin(), arclength.end(), s) - arclength.begin()));
    const double span = arclength[i] - arclength[i - 1];
    const double f = span > 0 ? (s - arclength[i - 1]) / span : 0.0;
    return polyline_m[i - 1] + f * (polyline_m[i] - polyline_m[i - 1]);
  };
  // Half-width of the difference: a few tracked spacings, so pixel noise
  // does not turn into angle noise in the start guess.
  const double half = std::max(grid.element_length_m, 3.0 * total / static_cast<double>(m - 1));
  double previous = 0.0;
  for (int k = 0; k < grid.elements; ++k) {
    const double s = std::min((k + 0.5) * grid.element_length_m, total);
    const Eigen::Vector2d d = at(s + half) - at(s - half);
    double angle = std::atan2(d.y(), d.x());
    if (k > 0) angle = previous + std::remainder(angle - previous, 2 * std::numbers::pi);
    state.theta_rad[k] = angle;
    previous = angle;
  }
  state.base_angle_rad = state.theta_rad[0];
  return state;
}

}  // namespace octoarm::reconstruction
