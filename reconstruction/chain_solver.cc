// The chain solver of one frame: Levenberg-Marquardt on the cost J of
// smoother.h, with the normal equations solved in O(N).
//
// In the angles the Gauss-Newton matrix is dense: node x_k depends on every
// angle before k. But every residual is local in (x_k, theta_k) of one
// element k (a mark: x_k + (s - k h) t_k; a centerline point: n_k . (p - x_k),
// or its distance to the node x_k),
// the rod prior couples at most three consecutive angles, and the nodes
// follow x_{k+1} = x_k + h t_k, linearised dx_{k+1} = dx_k + h n_k dtheta_k.
// The step's quadratic model is thus a linear-quadratic control problem
// along the rod: state s_k = (dx_k, dtheta_{k-2}, dtheta_{k-1}) (4 numbers),
// control dtheta_k. A backward Riccati recursion from the tip gives the
// step's gain per element, a forward sweep from the base the step: exact
// minimisation of the model, 5 x 5 work per element.
//
// Robust losses as Ceres applies them to Huber and Cauchy (rho'' <= 0): the
// residual and its Jacobian scaled by sqrt(rho'), no curvature correction.
// The trust region follows Ceres' Levenberg-Marquardt strategy (radius
// 1e4, damping diag(J^T J) / radius, its growth and shrink rules) and its
// stopping rules (gradient, parameter and function tolerances). Where that
// model overstates J's curvature (residuals beyond a loss scale, which
// IRLS weighs by rho' although J grows only linearly there), an accepted
// step is extended to the minimum of J's quadratic along it.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "reconstruction/cost_functions/planar_rod.h"
#include "reconstruction/frame_terms.h"
#include "reconstruction/smoother.h"

namespace octoarm::reconstruction {
namespace {

using Vector4 = Eigen::Matrix<double, 4, 1>;
using Vector5 = Eigen::Matrix<double, 5, 1>;
using Matrix4 = Eigen::Matrix<double, 4, 4>;
using Matrix5 = Eigen::Matrix<double, 5, 5>;

// Ceres' defaults for the Levenberg-Marquardt strategy.
constexpr double kInitialRadius = 1e4;
constexpr double kMaxRadius = 1e16;
constexpr double kMinRadius = 1e-32;
constexpr double kMinDiagonal = 1e-6;
constexpr double kMaxDiagonal = 1e32;
constexpr double kMinRelativeDecrease = 1e-3;
// A step whose quality exceeds this is tried again up to this many times
// as long (a line search along it).
constexpr double kExtrapolateQuality = 1.2;
constexpr double kMaxExtrapolation = 16.0;

// One data residual linearised at its element k: r + jx dx_k + jt dtheta_k,
// weighed by rho' (a centerline residual has one component, the second row
// zero; a mark two).
struct Linearised {
  int element = 0;
  Eigen::Vector2d r = Eigen::Vector2d::Zero();
  Eigen::Matrix2d jx = Eigen::Matrix2d::Zero();
  Eigen::Vector2d jt = Eigen::Vector2d::Zero();
  double weight = 1.0;
};

// A data residual depends on its element's z = (dx_k, dtheta_{k-2},
// dtheta_{k-1}, dtheta_k) through these entries only (dx and dtheta_k): its
// Gauss-Newton block and its share of the covariance are 3 x 3.
constexpr int kDataEntries[3] = {0, 1, 4};
Eigen::Matrix<double, 2, 3> DataJacobian(const Linearised& r) {
  Eigen::Matrix<double, 2, 3> j;
  j << r.jx, r.jt;
  return j;
}

class ChainProblem {
 public:
  ChainProblem(const RodGrid& grid, const FrameData& data, const FrameWeights& weights, bool fit_base_angle)
      : grid_(grid), data_(data), weights_(weights), fit_base_(fit_base_angle), n_(grid.elements) {
    RodPriorCost prior(n_);
    AddRodPriorTerms(grid, weights, fit_base_angle, prior);
    // band_[d][i] = A(i, i - d) over x = (base, theta_0..theta_{N-1}).
    for (auto& diagonal : band_) diagonal.assign(n_ + 1, 0.0);
    prior.ForEachProduct([&](int i, int j, double v) {
      if (i >= j && i - j <= 2) band_[i - j][i + 1] += v;
    });
    const double ridge = RodPriorCost::Ridge(*std::max_element(band_[0].begin(), band_[0].end()));
    for (double& d : band_[0]) d += ridge;
    prior.SetRest(data.rest_angles_rad);  // checks its size.
    use_centerline_ = weights.chi_c_n_per_m > 0;
    use_marks_ = weights.chi_r_n_per_m > 0 && !data.marks.empty();
    if (use_centerline_) centerline_loss_ = CenterlineLoss(weights);
    if (use_marks_) mark_loss_ = MarkLoss(weights);
    for (const MarkObservation& mark : data.marks) {
      mark_element_.push_back(ElementAt(mark.arclength_m, grid.element_length_m, n_));
    }
    x_.resize(n_ + 1);
    ax_.resize(n_ + 1);
    gradient_.resize(n_ + 1);
    diagonal_.resize(n_ + 1);
    stage_q_.resize(n_);
    stage_g_.resize(n_);
    gain_.resize(n_);
    offset_.resize(n_);
    pivot_.resize(n_);
    step_.resize(n_ + 1);
    normal_.resize(n_);
  }

  // J at `state`; with `linearise`, also the residuals' linearisation, the
  // gradient, diag(J^T J) and each element's quadratic model. Without, the
  // model stays that of the state last linearised (the residuals do not).
  double Evaluate(const FrameState& state, bool linearise) {
    x_[0] = state.base_angle_rad;
    std::copy(state.theta_rad.begin(), state.theta_rad.end(), x_.begin() + 1);
    double cost = PriorCost();
    shape_.Set(grid_, state.theta_rad);
    residuals_.clear();
    if (use_centerline_) {
      int k = -1;
      for (std::size_t j = 0; j < data_.points_m.size(); ++j) {
        const double sqrt_w = CenterlineSqrtWeight(weights_, data_.point_counts[j]);
        k = shape_.NearestElement(data_.points_m[j], k);
        const Eigen::Vector2d d = data_.points_m[j] - shape_.node_m[k];
        const Eigen::Vector2d t = shape_.tangent[k], normal(-t.y(), t.x());
        const ElementProjection p = ProjectOntoElement(d.x(), d.y(), t.x(), t.y(), grid_.element_length_m, k, n_);
        Linearised r;  // one component: the second row stays zero.
        r.r(0) = sqrt_w * SignedDistance(d.x(), d.y(), t.x(), t.y(), p);
        if (p.node >= 0 && p.SquaredDistance() > 0) {
          // The distance to node m: a residual of x_m alone.
          r.element = p.node;
          r.jx.row(0) = -r.r(0) / p.SquaredDistance() * Eigen::Vector2d(p.ex, p.ey).transpose();
        } else {
          r.element = k;
          r.jx.row(0) = -sqrt_w * normal.transpose();
          r.jt(0) = -sqrt_w * t.dot(d);
        }
        cost += Robust(centerline_loss_.get(), r);
        residuals_.push_back(r);
      }
    }
    if (use_marks_) {
      const double sqrt_w = MarkSqrtWeight(weights_);
      for (std::size_t i = 0; i < data_.marks.size(); ++i) {
        const int k = mark_element_[i];
        const double rest = data_.marks[i].arclength_m - k * grid_.element_length_m;
        const Eigen::Vector2d t = shape_.tangent[k], normal(-t.y(), t.x());
        Linearised r;
        r.element = k;
        r.r = sqrt_w * (shape_.node_m[k] + rest * t - data_.marks[i].position_m);
        r.jx = sqrt_w * Eigen::Matrix2d::Identity();
        r.jt = sqrt_w * rest * normal;
        cost += Robust(mark_loss_.get(), r);
        residuals_.push_back(r);
      }
    }
    if (linearise) Linearise();
    return cost;
  }

  double GradientMaxNorm() const {
    double g = 0.0;
    for (int i = fit_base_ ? 0 : 1; i <= n_; ++i) g = std::max(g, std::abs(gradient_[i]));
    return g;
  }

  // The step minimising the model plus (1 / radius) diag(J^T J) |step|^2;
  // the model's change of J is slope + curvature / 2 (g . step and
  // step^T H step). False when a pivot is not positive (the step is invalid).
  bool Step(double radius, double& slope, double& curvature) {
    if (!Factor(1.0 / radius)) return false;
    const double h = grid_.element_length_m;
    Vector4 s = Vector4::Zero();
    if (fit_base_) s(3) = -base_gradient_ / base_precision_;
    step_[0] = s(3);
    slope = curvature = 0.0;
    for (int m = 0; m < n_; ++m) {
      const double u = gain_[m].dot(s) + offset_[m];
      step_[m + 1] = u;
      Vector5 z;
      z << s, u;
      slope += stage_g_[m].dot(z);
      curvature += z.dot(stage_q_[m] * z);
      const Eigen::Vector2d nh = h * normal_[m];
      s = Vector4(s(0) + nh.x() * u, s(1) + nh.y() * u, s(3), u);
    }
    return std::isfinite(slope) && std::isfinite(curvature);
  }

  // s_{m+1} = F z_m: dx + h n dtheta_m, dtheta_{m-1}, dtheta_m.
  static Eigen::Matrix<double, 4, 5> Transition(const Eigen::Vector2d& nh) {
    Eigen::Matrix<double, 4, 5> f = Eigen::Matrix<double, 4, 5>::Zero();
    f(0, 0) = 1;
    f(1, 1) = 1;
    f(0, 4) = nh.x();
    f(1, 4) = nh.y();
    f(2, 3) = 1;
    f(3, 4) = 1;
    return f;
  }

  // a += F^T P F and b += F^T q (F = Transition(nh)) without forming F: it
  // takes z's entries 0, 1 and 3 to s's 0, 1 and 2 and its control to
  // w = (h n, 0, 1), so the products reduce to P's entries and P w.
  static void AddPropagated(const Matrix4& p, const Vector4& q, const Eigen::Vector2d& nh, Matrix5& a, Vector5& b) {
    constexpr int kFrom[3] = {0, 1, 3};  // z index of s's entries 0, 1, 2.
    const Vector4 w(nh.x(), nh.y(), 0.0, 1.0);
    const Vector4 pw = p * w;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) a(kFrom[i], kFrom[j]) += p(i, j);
      a(kFrom[i], 4) += pw(i);
      a(4, kFrom[i]) += pw(i);
      b(kFrom[i]) += q(i);
    }
    a(4, 4) += w.dot(pw);
    b(4) += w.dot(q);
  }

  // The backward Riccati recursion of the model plus mu diag(J^T J): each
  // element's gain, offset and pivot, and the base angle's curvature and
  // gradient. False when a pivot (or, with the base angle fitted, the base
  // angle's curvature) is not positive.
  bool Factor(double mu) {
    const double h = grid_.element_length_m;
    Matrix4 p = Matrix4::Zero();
    Vector4 q = Vector4::Zero();
    for (int m = n_ - 1; m >= 0; --m) {
      // z = (dx_m, dtheta_{m-2}, dtheta_{m-1}, dtheta_m); s_{m+1} = F z.
      Matrix5 a = stage_q_[m];
      Vector5 b = stage_g_[m];
      a(4, 4) += mu * Damping(m + 1);
      if (m == 0 && fit_base_) a(3, 3) += mu * Damping(0);
      AddPropagated(p, q, h * normal_[m], a, b);
      const double pivot = a(4, 4);
      if (!(pivot > 0) || !std::isfinite(pivot)) return false;
      pivot_[m] = pivot;
      gain_[m] = -a.block<1, 4>(4, 0).transpose() / pivot;
      offset_[m] = -b(4) / pivot;
      p = a.topLeftCorner<4, 4>() + a.block<4, 1>(0, 4) * gain_[m].transpose();
      q = b.head<4>() + a.block<4, 1>(0, 4) * offset_[m];
    }
    base_precision_ = p(3, 3);
    base_gradient_ = q(3);
    return !fit_base_ || (base_precision_ > 0 && std::isfinite(base_precision_));
  }

  // Each data residual's leverage at the linearised state, in the order
  // Evaluate adds them: rho' g^T A^-1 g for its Jacobian row(s) g, A the
  // undamped Gauss-Newton matrix. A^-1 is the covariance of the Gaussian
  // exp(-model), which the Riccati recursion factors along the rod: u_m
  // given s_m has mean gain . s_m + offset and variance 1 / pivot, so the
  // covariance of z_m follows forward from the base in 5 x 5 work per
  // element. False when the model is not positive definite.
  bool Leverages(std::vector<double>& leverage) {
    if (!Factor(0.0)) return false;
    const double h = grid_.element_length_m;
    std::vector<Matrix5> covariance(n_);
    Matrix4 cs = Matrix4::Zero();
    if (fit_base_) cs(3, 3) = 1.0 / base_precision_;
    for (int m = 0; m < n_; ++m) {
      Matrix5& cz = covariance[m];
      const Vector4 sg = cs * gain_[m];
      cz.topLeftCorner<4, 4>() = cs;
      cz.block<4, 1>(0, 4) = sg;
      cz.block<1, 4>(4, 0) = sg.transpose();
      cz(4, 4) = gain_[m].dot(sg) + 1.0 / pivot_[m];
      const Eigen::Matrix<double, 4, 5> f = Transition(h * normal_[m]);
      cs.noalias() = f * cz * f.transpose();
    }
    leverage.clear();
    for (const Linearised& r : residuals_) {
      const Eigen::Matrix<double, 2, 3> j = DataJacobian(r);
      Eigen::Matrix3d c;
      for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) c(a, b) = covariance[r.element](kDataEntries[a], kDataEntries[b]);
      }
      leverage.push_back(r.weight * (j * c * j.transpose()).trace());
    }
    return true;
  }

  // The signed distance of each centerline point to the rod at the state
  // last evaluated.
  std::vector<double> CenterlineResiduals() const {
    std::vector<double> distance;
    if (!use_centerline_) return distance;
    for (std::size_t j = 0; j < data_.points_m.size(); ++j) {
      distance.push_back(residuals_[j].r(0) / CenterlineSqrtWeight(weights_, data_.point_counts[j]));
    }
    return distance;
  }

  // `from` plus `scale` times the last step.
  void Advance(const FrameState& from, double scale, FrameState& to) const {
    to.base_angle_rad = from.base_angle_rad + scale * step_[0];
    for (int k = 0; k < n_; ++k) to.theta_rad[k] = from.theta_rad[k] + scale * step_[k + 1];
  }
  double StepNorm() const {
    double sum = 0.0;
    for (double v : step_) sum += v * v;
    return std::sqrt(sum);
  }

  // |x| of the linearised state.
  double ParameterNorm() const { return x_norm_; }

 private:
  double Damping(int i) const { return std::clamp(diagonal_[i], kMinDiagonal, kMaxDiagonal); }

  // 1/2 y^T A y of the departure y = x - rest; sets A y (the prior's gradient).
  double PriorCost() {
    const std::vector<double>& rest = data_.rest_angles_rad;
    departure_ = x_;
    if (!rest.empty()) {
      for (int i = 0; i <= n_; ++i) departure_[i] -= rest[i];
    }
    const std::vector<double>& y = departure_;
    for (int i = 0; i <= n_; ++i) {
      double v = band_[0][i] * y[i];
      for (int d = 1; d <= 2; ++d) {
        if (i - d >= 0) v += band_[d][i] * y[i - d];
        if (i + d <= n_) v += band_[d][i + d] * y[i + d];
      }
      ax_[i] = v;
    }
    double cost = 0.0;
    for (int i = 0; i <= n_; ++i) cost += 0.5 * y[i] * ax_[i];
    return cost;
  }

  // 1/2 rho(|r|^2); sets the residual's weight rho'.
  static double Robust(const ceres::LossFunction* loss, Linearised& r) {
    const double s = r.r.squaredNorm();
    if (loss == nullptr) {
      r.weight = 1.0;
      return 0.5 * s;
    }
    double rho[3];
    loss->Evaluate(s, rho);
    r.weight = rho[1];
    return 0.5 * rho[0];
  }

  void Linearise() {
    for (int k = 0; k < n_; ++k) normal_[k] = Eigen::Vector2d(-shape_.tangent[k].y(), shape_.tangent[k].x());
    x_norm_ = 0.0;
    for (int i = fit_base_ ? 0 : 1; i <= n_; ++i) x_norm_ += x_[i] * x_[i];
    x_norm_ = std::sqrt(x_norm_);
    // Stage models: the data residuals of each element in z, the prior's
    // band entries whose later index is the element's angle.
    for (int m = 0; m < n_; ++m) {
      stage_q_[m].setZero();
      stage_g_[m].setZero();
      const int i = m + 1;
      stage_q_[m](4, 4) = band_[0][i];
      stage_q_[m](3, 4) = stage_q_[m](4, 3) = band_[1][i];
      if (i >= 2) stage_q_[m](2, 4) = stage_q_[m](4, 2) = band_[2][i];
      stage_g_[m](4) = ax_[i];
    }
    stage_q_[0](3, 3) += band_[0][0];
    stage_g_[0](3) += ax_[0];
    // Gradient and diag(J^T J) in the angles: a residual at element k
    // depends on theta_j (j < k) through h n_j: suffix sums over k.
    suffix_g_.assign(n_, Eigen::Vector2d::Zero());
    suffix_h_.assign(n_, Eigen::Matrix2d::Zero());
    std::vector<Eigen::Vector2d>& suffix_g = suffix_g_;
    std::vector<Eigen::Matrix2d>& suffix_h = suffix_h_;
    for (int i = 0; i <= n_; ++i) {
      gradient_[i] = ax_[i];
      diagonal_[i] = band_[0][i];
    }
    for (const Linearised& r : residuals_) {
      const int k = r.element;
      const Eigen::Matrix<double, 2, 3> j = DataJacobian(r);
      const Eigen::Matrix3d q = r.weight * j.transpose() * j;
      const Eigen::Vector3d g = r.weight * j.transpose() * r.r;
      for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) stage_q_[k](kDataEntries[a], kDataEntries[b]) += q(a, b);
        stage_g_[k](kDataEntries[a]) += g(a);
      }
      suffix_g[k] += g.head<2>();
      suffix_h[k] += q.topLeftCorner<2, 2>();
      gradient_[k + 1] += g(2);
      diagonal_[k + 1] += q(2, 2);
    }
    // suffix[j] := sum over elements k > j.
    Eigen::Vector2d g = Eigen::Vector2d::Zero();
    Eigen::Matrix2d hh = Eigen::Matrix2d::Zero();
    const double h = grid_.element_length_m;
    for (int j = n_ - 1; j >= 0; --j) {
      const Eigen::Vector2d nh = h * normal_[j];
      gradient_[j + 1] += nh.dot(g);
      diagonal_[j + 1] += nh.dot(hh * nh);
      g += suffix_g[j];
      hh += suffix_h[j];
    }
  }

  const RodGrid& grid_;
  const FrameData& data_;
  const FrameWeights& weights_;
  const bool fit_base_;
  const int n_;
  std::array<std::vector<double>, 3> band_;
  bool use_centerline_ = false, use_marks_ = false;
  std::unique_ptr<ceres::LossFunction> centerline_loss_, mark_loss_;
  std::vector<int> mark_element_;

  RodShape shape_;  // of the state last evaluated.
  std::vector<Linearised> residuals_;
  // Of the linearised state: element normals, |x|, per-element sums of
  // the residuals' gradients and Gauss-Newton blocks in dx.
  std::vector<Eigen::Vector2d> normal_;
  double x_norm_ = 0.0;
  std::vector<Eigen::Vector2d> suffix_g_;
  std::vector<Eigen::Matrix2d> suffix_h_;
  std::vector<double> x_, departure_, ax_, gradient_, diagonal_, step_;
  std::vector<Matrix5> stage_q_;  // per element: the model's Hessian in z (undamped).
  std::vector<Vector5> stage_g_;  // and gradient.
  std::vector<Vector4> gain_;     // dtheta_m = gain . s_m + offset.
  std::vector<double> offset_;
  std::vector<double> pivot_;    // the model's curvature in dtheta_m given s_m.
  double base_precision_ = 0.0;  // and in the base angle, with its gradient.
  double base_gradient_ = 0.0;
};

}  // namespace

double FrameCost(const RodGrid& grid, const FrameData& data, const FrameWeights& weights, const FrameState& state) {
  return ChainProblem(grid, data, weights, false).Evaluate(state, false);
}

std::vector<double> CenterlineLeverages(const RodGrid& grid, const FrameData& data, const FrameWeights& weights,
                                        const FrameState& state, bool fit_base_angle) {
  const FrameWeights centerline_only = CenterlineOnly(weights);
  ChainProblem problem(grid, data, centerline_only, fit_base_angle);
  std::vector<double> leverage;
  if (!std::isfinite(problem.Evaluate(state, true)) || !problem.Leverages(leverage)) leverage.clear();
  return leverage;
}

namespace {

// Levenberg-Marquardt from `start`, whose J `cost` the problem has just
// been linearised at.
FrameSolve Iterate(ChainProblem& problem, const FrameState& start, double cost, const SolverOptions& options) {
  FrameSolve solve;
  solve.state = start;
  if (!std::isfinite(cost)) {
    solve.cost = cost;
    solve.termination = "FAILURE";
    return solve;
  }
  double radius = kInitialRadius, decrease = 2.0;
  solve.termination = "NO_CONVERGENCE";
  FrameState candidate = solve.state, extrapolated = solve.state;
  for (;;) {
    if (problem.GradientMaxNorm() <= options.gradient_tolerance) {
      solve.termination = "CONVERGENCE";
      break;
    }
    if (solve.iterations >= options.max_iterations) break;
    ++solve.iterations;
    double slope = 0.0, curvature = 0.0;
    const bool valid = problem.Step(radius, slope, curvature) && slope + 0.5 * curvature < 0;
    if (!valid) {
      radius /= decrease;
      decrease *= 2;
      if (radius < kMinRadius) {
        solve.termination = "CONVERGENCE";
        break;
      }
      continue;
    }
    const double model_change = slope + 0.5 * curvature;
    const double x_norm = problem.ParameterNorm();
    problem.Advance(solve.state, 1.0, candidate);
    // Linearised at once: most steps are accepted, and then this is the
    // next step's model. A rejected step linearises the state again.
    double candidate_cost = problem.Evaluate(candidate, true);
    bool model_at_candidate = true;
    const bool decreased = candidate_cost < cost;
    const bool small_step = problem.StepNorm() <= options.parameter_tolerance * (x_norm + options.parameter_tolerance);
    const bool small_change = std::abs(cost - candidate_cost) <= options.function_tolerance * cost;
    const double quality = (cost - candidate_cost) / -model_change;
    if (small_step || small_change) {
      // Converged: the better of the two points is the solution.
      if (decreased) {
        solve.state = candidate;
        cost = candidate_cost;
      }
      solve.termination = "CONVERGENCE";
      break;
    }
    if (std::isfinite(candidate_cost) && quality > kMinRelativeDecrease) {
      if (quality > kExtrapolateQuality) {
        // J fell by more than the model said: its curvature along the step
        // (from the candidate's J) is below the model's, as the IRLS model
        // of a robust loss overstates it where residuals lie beyond the
        // loss scale. The minimum of the quadratic through the two values
        // and the slope, if J is lower there.
        const double along = 2 * (candidate_cost - cost - slope);
        const double scale = along > 0 ? std::min(kMaxExtrapolation, -slope / along) : kMaxExtrapolation;
        problem.Advance(solve.state, scale, extrapolated);
        const double extrapolated_cost = problem.Evaluate(extrapolated, false);
        if (extrapolated_cost < candidate_cost) {
          std::swap(candidate, extrapolated);
          candidate_cost = extrapolated_cost;
          model_at_candidate = false;
        }
      }
      solve.state = candidate;
      cost = model_at_candidate ? candidate_cost : problem.Evaluate(solve.state, true);
      radius = std::min(kMaxRadius, radius / std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * quality - 1.0, 3)));
      decrease = 2.0;
    } else {
      problem.Evaluate(solve.state, true);
      radius /= decrease;
      decrease *= 2;
      if (radius < kMinRadius) {
        solve.termination = "CONVERGENCE";
        break;
      }
    }
  }
  solve.cost = cost;
  solve.converged = solve.termination == "CONVERGENCE";
  return solve;
}

}  // namespace

FrameSolve SolveFrameChain(const RodGrid& grid, const FrameData& data, const FrameWeights& weights,
                           const FrameState& initial, bool fit_base_angle, const SolverOptions& options) {
  ChainProblem problem(grid, data, weights, fit_base_angle);
  return Iterate(problem, initial, problem.Evaluate(initial, true), options);
}

PilotSolve SolvePilotFrameChain(const RodGrid& grid, const FrameData& data, const FrameWeights& weights,
                                const FrameState& initial, const FrameState* alternative, bool fit_base_angle,
                                const SolverOptions& options, bool influence) {
  const FrameWeights centerline_only = CenterlineOnly(weights);
  ChainProblem problem(grid, data, centerline_only, fit_base_angle);
  const double alternative_cost =
      alternative != nullptr ? problem.Evaluate(*alternative, false) : std::numeric_limits<double>::infinity();
  double cost = problem.Evaluate(initial, true);
  const bool from_alternative = alternative_cost < cost;
  if (from_alternative) cost = problem.Evaluate(*alternative, true);
  PilotSolve pilot;
  pilot.solve = Iterate(problem, from_alternative ? *alternative : initial, cost, options);
  if (influence && std::isfinite(problem.Evaluate(pilot.solve.state, true)) && problem.Leverages(pilot.leverage)) {
    pilot.residual_m = problem.CenterlineResiduals();
  } else {
    pilot.leverage.clear();
  }
  return pilot;
}

}  // namespace octoarm::reconstruction
