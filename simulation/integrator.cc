#include "simulation/integrator.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace octoarm::simulation {
namespace {

const double kGamma = 2.0 - std::sqrt(2.0);
// BDF2 stage: y_{n+1} = c1 y_g - c0 y_n + d dt f_{n+1}.
const double kC1 = 1.0 / (kGamma * (2.0 - kGamma));
const double kC0 = (1.0 - kGamma) * (1.0 - kGamma) / (kGamma * (2.0 - kGamma));
const double kD = kGamma / 2.0;
// Local truncation error constant of TR-BDF2 (Hosea and Shampine 1996).
const double kErrorConstant = (-3.0 * kGamma * kGamma + 4.0 * kGamma - 2.0) / (12.0 * (2.0 - kGamma));

bool AllFinite(const Eigen::VectorXd& x) { return x.allFinite(); }

}  // namespace

TrBdf2Integrator::TrBdf2Integrator(const RodModel& model, const IntegratorSettings& settings)
    : model_(model), settings_(settings) {
  const int n = model.n;
  eval_.Resize(n);
  chain_.cos_theta = &eval_.cos_theta;
  chain_.sin_theta = &eval_.sin_theta;
  chain_.h_m = model.h_m;
  weight_.assign(n + 1, Eigen::Matrix2d::Zero());
  t_diagonal_.resize(n);
  t_off_.resize(std::max(n - 1, 0));
  node_rhs_.resize(2, n + 1);
  element_rhs_.resize(n);
}

bool TrBdf2Integrator::Initialize(double t_s, const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  t_s_ = t_s;
  q_ = q;
  v_ = v;
  base_velocity_ = model_.BaseAt(t_s).velocity_m_per_s;
  return ComputeAcceleration();
}

BaseState TrBdf2Integrator::BaseAt(double t_s) const {
  BaseState base = model_.BaseAt(t_s);
  base.velocity_m_per_s = base_velocity_;
  return base;
}

bool TrBdf2Integrator::ComputeAcceleration() {
  Evaluate(model_, BaseAt(t_s_), q_, v_, t_s_, &eval_);
  // a = M^{-1} Phi with Phi = J^T (F - m r_tt^centripetal) + G.
  const int n = model_.n;
  for (int i = 0; i <= n; ++i) {
    weight_[i] = model_.node_mass_kg[i] * Eigen::Matrix2d::Identity();
    node_rhs_.col(i) = eval_.node_force_n.col(i) - model_.node_mass_kg[i] * eval_.centripetal_m_per_s2.col(i);
  }
  for (int j = 0; j < n; ++j) t_diagonal_[j] = model_.element_inertia_kg_m2[j];
  t_off_.setZero();
  if (!solver_.Solve(chain_, weight_, t_diagonal_, t_off_, node_rhs_, eval_.torque_n_m, &a_)) return false;
  return AllFinite(a_);
}

bool TrBdf2Integrator::ChangeBaseVelocity(const Eigen::Vector2d& velocity) {
  // M dv = -J^T m du: the node momenta m (u + J v) change only by what the
  // constraint forces transmit from the clamp.
  const Eigen::Vector2d du = velocity - base_velocity_;
  ComputeKinematics(model_, BaseAt(t_s_), q_, v_, &eval_);
  const int n = model_.n;
  for (int i = 0; i <= n; ++i) {
    weight_[i] = model_.node_mass_kg[i] * Eigen::Matrix2d::Identity();
    node_rhs_.col(i) = -model_.node_mass_kg[i] * du;
  }
  for (int j = 0; j < n; ++j) t_diagonal_[j] = model_.element_inertia_kg_m2[j];
  t_off_.setZero();
  element_rhs_.setZero();
  if (!solver_.Solve(chain_, weight_, t_diagonal_, t_off_, node_rhs_, element_rhs_, &delta_)) return false;
  if (!AllFinite(delta_)) return false;
  v_ += delta_;
  base_velocity_ = velocity;
  return ComputeAcceleration();
}

void TrBdf2Integrator::AssembleMatrix(double hd) {
  const int n = model_.n;
  const double hd2 = hd * hd;
  for (int i = 1; i <= n; ++i) {
    weight_[i] = model_.node_mass_kg[i] * Eigen::Matrix2d::Identity() + hd * eval_.node_damping_jacobian[i] +
                 hd2 * eval_.node_stiffness_jacobian[i];
  }
  weight_[0].setZero();
  // Bending stiffness: the Hessian of sum EI_k kappa_k^2 l_k / 2 is tridiagonal.
  for (int j = 0; j < n; ++j) {
    double k_jj = model_.couple_stiffness_n_m2[j] / model_.couple_length_m[j];
    if (j + 1 < n) {
      const double k_next = model_.couple_stiffness_n_m2[j + 1] / model_.couple_length_m[j + 1];
      k_jj += k_next;
      t_off_[j] = -hd2 * k_next;
    }
    t_diagonal_[j] = model_.element_inertia_kg_m2[j] + hd * model_.element_damping_n_m_s[j] + hd2 * k_jj;
  }
}

bool TrBdf2Integrator::SolveStage(double t_stage, double hd, const Eigen::VectorXd& zq, const Eigen::VectorXd& zv,
                                  Eigen::VectorXd* v, Eigen::VectorXd* q) {
  const int n = model_.n;
  const double newton_tol = settings_.newton_tolerance_ratio * settings_.tolerance_m;
  double previous_change = 0.0;
  const BaseState base = BaseAt(t_stage);  // the same for every Newton iteration of the stage.
  for (int iter = 0; iter < settings_.max_newton_iterations; ++iter) {
    ++newton_iterations_;
    *q = zq + hd * *v;
    Evaluate(model_, base, *q, *v, t_stage, &eval_);
    // Residual R = M(q) (v - z_v) - hd Phi(q, v), split into node and element parts.
    dv_ = *v - zv;
    ApplyJacobian(chain_, dv_, &y_);
    for (int i = 0; i <= n; ++i) {
      const double m = model_.node_mass_kg[i];
      node_rhs_.col(i) = -(m * y_.col(i) - hd * (eval_.node_force_n.col(i) - m * eval_.centripetal_m_per_s2.col(i)));
    }
    for (int j = 0; j < n; ++j)
      element_rhs_[j] = -(model_.element_inertia_kg_m2[j] * dv_[j] - hd * eval_.torque_n_m[j]);
    AssembleMatrix(hd);
    if (!solver_.Solve(chain_, weight_, t_diagonal_, t_off_, node_rhs_, element_rhs_, &delta_)) return false;
    if (!AllFinite(delta_)) return false;
    *v += delta_;
    // Upper bound on how far the update moves any node.
    const double change = hd * model_.h_m * delta_.lpNorm<1>();
    if (change <= newton_tol) {
      *q = zq + hd * *v;
      return AllFinite(*q);
    }
    // A growing update after a few iterations: the iteration diverges.
    if (iter >= 2 && change > previous_change) return false;
    previous_change = change;
  }
  return false;
}

double TrBdf2Integrator::EstimateError(double dt_s) {
  // Third-difference estimate of the local error, e = 2 C dt [f_n / gamma -
  // f_g / (gamma (1 - gamma)) + f_{n+1} / (1 - gamma)], f = (v, a) ...
  const double g = kGamma;
  const double scale = 2.0 * kErrorConstant * dt_s;
  e_q_ = scale * (v_ / g - v_g_ / (g * (1.0 - g)) + v_new_ / (1.0 - g));
  e_v_ = scale * (a_ / g - a_g_ / (g * (1.0 - g)) + a_new_ / (1.0 - g));
  // ... filtered by (I - hd Jac)^{-1}: (M + hd C + hd^2 K) z_v = M e_v - hd K e_q,
  // z_q = e_q + hd z_v, with the matrix of the last Newton iteration.
  const int n = model_.n;
  const double hd = kD * dt_s;
  ApplyJacobian(chain_, e_v_, &y_);
  ApplyJacobian(chain_, e_q_, &y2_);
  for (int i = 0; i <= n; ++i)
    node_rhs_.col(i) = model_.node_mass_kg[i] * y_.col(i) - hd * eval_.node_stiffness_jacobian[i] * y2_.col(i);
  for (int j = 0; j < n; ++j) {
    // Bending stiffness times e_q, from the tridiagonal Hessian.
    const double k_here = model_.couple_stiffness_n_m2[j] / model_.couple_length_m[j];
    const double prev = j > 0 ? e_q_[j - 1] : 0.0;
    double k_e = k_here * (e_q_[j] - prev);
    if (j + 1 < n) k_e -= model_.couple_stiffness_n_m2[j + 1] / model_.couple_length_m[j + 1] * (e_q_[j + 1] - e_q_[j]);
    element_rhs_[j] = model_.element_inertia_kg_m2[j] * e_v_[j] - hd * k_e;
  }
  if (!solver_.Solve(chain_, weight_, t_diagonal_, t_off_, node_rhs_, element_rhs_, &delta_))
    return std::numeric_limits<double>::infinity();
  e_q_ += hd * delta_;
  ApplyJacobian(chain_, e_q_, &y_);
  double worst = 0.0;
  for (int i = 1; i <= n; ++i) worst = std::max(worst, y_.col(i).norm());
  return worst / settings_.tolerance_m;
}

StepStatus TrBdf2Integrator::Attempt(double dt_s, bool estimate_error) {
  newton_iterations_ = 0;
  if (!model_.base_motion.position.empty()) {
    const Eigen::Vector2d velocity = model_.base_motion.VelocityAt(t_s_ + 0.5 * dt_s);
    if (velocity != base_velocity_ && !ChangeBaseVelocity(velocity)) return StepStatus::kNonFinite;
  }
  trial_dt_s_ = dt_s;
  const double hd = kD * dt_s;
  // Stage 1, trapezoidal rule to t + gamma dt.
  zq_ = q_ + hd * v_;
  zv_ = v_ + hd * a_;
  v_g_ = v_ + kGamma * dt_s * a_;
  if (!SolveStage(t_s_ + kGamma * dt_s, hd, zq_, zv_, &v_g_, &q_g_)) return StepStatus::kNewtonFailed;
  a_g_ = (v_g_ - zv_) / hd;
  // Stage 2, BDF2 through t, t + gamma dt, t + dt.
  zq_ = kC1 * q_g_ - kC0 * q_;
  zv_ = kC1 * v_g_ - kC0 * v_;
  v_new_ = v_g_ + (1.0 - kGamma) * dt_s * a_g_;
  if (!SolveStage(t_s_ + dt_s, hd, zq_, zv_, &v_new_, &q_new_)) return StepStatus::kNewtonFailed;
  a_new_ = (v_new_ - zv_) / hd;
  if (!AllFinite(a_new_) || !AllFinite(q_new_) || !AllFinite(v_new_)) return StepStatus::kNonFinite;
  error_ratio_ = estimate_error ? EstimateError(dt_s) : 0.0;
  return StepStatus::kAccepted;
}

void TrBdf2Integrator::Commit() {
  t_s_ += trial_dt_s_;
  q_.swap(q_new_);
  v_.swap(v_new_);
  a_.swap(a_new_);
}

}  // namespace octoarm::simulation
