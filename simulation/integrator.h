#pragma once
// TR-BDF2 (Bank et al. 1985; Hosea and Shampine 1996) for the reduced
// equations of motion M(theta) theta_tt = Phi(theta, theta_t, t).
//
// A step of size dt is a trapezoidal stage to t + gamma dt and a BDF2 stage
// to t + dt, gamma = 2 - sqrt(2). The method is second order, L-stable
// (the stiff, overdamped modes of the literal damping model and of the
// contact penalty are damped, not left ringing as with the trapezoidal rule)
// and both stages share the same implicit form
//     v = z_v + d dt a(q, v),  q = z_q + d dt v,  d = gamma / 2,
// solved by a quasi-Newton iteration whose matrix
//     M + d dt C + (d dt)^2 K
// (mass, damping/drag Jacobian, bending and contact stiffness) has the chain
// structure J^T W J + T, so every iteration costs O(n) (chain_solver.h).
// The local error estimate is the classical third-difference estimate,
// filtered by the same matrix so stiff components do not shrink the step.
//
// A prescribed base (RodModel::base_motion) moves with the velocity of the
// table segment a step lies in; the caller ends steps at the tables'
// breakpoints. Where the base velocity changes (a kink of the position
// table) the clamp's impulse changes theta_t so that the generalised
// momentum J^T m (u + J theta_t) + I theta_t stays what it was (u the base
// velocity): the limit of a base that changes its velocity quickly but
// smoothly, during which only the clamp's force is large.

#include <Eigen/Core>

#include "simulation/chain_solver.h"
#include "simulation/rod_model.h"

namespace octoarm::simulation {

struct IntegratorSettings {
  double tolerance_m = 1e-6;             // local position error per step [m].
  int max_newton_iterations = 12;        // per stage.
  double newton_tolerance_ratio = 0.02;  // Newton stops when the update moves nodes < ratio * tolerance.
};

enum class StepStatus { kAccepted, kNewtonFailed, kNonFinite };

class TrBdf2Integrator {
 public:
  TrBdf2Integrator(const RodModel& model, const IntegratorSettings& settings);

  // Sets the state at time t, the base moving with the velocity of the
  // segment beginning at t, and evaluates the acceleration there.
  // Returns false if the initial acceleration cannot be computed (non-finite).
  bool Initialize(double t_s, const Eigen::VectorXd& q, const Eigen::VectorXd& v);

  // Attempts one step of size dt. On kAccepted the state advances when
  // `commit` (fixed steps) or when the caller calls Commit() after looking at
  // error_ratio() (adaptive steps). Nothing changes otherwise, except that a
  // step whose base velocity (at its midpoint) differs from the state's
  // first applies the clamp's impulse at t: that change of the state at t
  // stays whether or not the step is accepted.
  StepStatus Attempt(double dt_s, bool estimate_error);
  void Commit();

  // Local error of the last attempt over the tolerance (1 = at tolerance).
  double error_ratio() const { return error_ratio_; }
  int last_newton_iterations() const { return newton_iterations_; }

  double t_s() const { return t_s_; }
  const Eigen::VectorXd& q() const { return q_; }
  const Eigen::VectorXd& v() const { return v_; }
  // The acceleration theta_tt = M^{-1} Phi at the current state: the right-hand
  // side the steps integrate (stability.h linearises it).
  const Eigen::VectorXd& acceleration() const { return a_; }
  // The base at the current time, moving with the velocity the state has
  // been integrated with.
  BaseState base() const { return BaseAt(t_s_); }

 private:
  // The base at t with the current base velocity.
  BaseState BaseAt(double t_s) const;
  // a = M^{-1} Phi at the current state; false when not finite.
  bool ComputeAcceleration();
  // The clamp's impulse for a change of the base velocity to `velocity`.
  bool ChangeBaseVelocity(const Eigen::Vector2d& velocity);
  // Solves one implicit stage; v holds the predictor on entry.
  bool SolveStage(double t_stage, double hd, const Eigen::VectorXd& zq, const Eigen::VectorXd& zv, Eigen::VectorXd* v,
                  Eigen::VectorXd* q);
  // The Newton matrix at the current evaluation, for the stage weight hd.
  void AssembleMatrix(double hd);
  double EstimateError(double dt_s);

  const RodModel& model_;
  IntegratorSettings settings_;
  ChainSolver solver_;
  RodEval eval_;
  ChainGeometry chain_;

  double t_s_ = 0.0;
  Eigen::VectorXd q_, v_, a_;  // committed state and its acceleration.
  Eigen::Vector2d base_velocity_ = Eigen::Vector2d::Zero();
  // Trial step.
  double trial_dt_s_ = 0.0;
  Eigen::VectorXd q_g_, v_g_, a_g_, q_new_, v_new_, a_new_;
  double error_ratio_ = 0.0;
  int newton_iterations_ = 0;

  // Scratch.
  std::vector<Eigen::Matrix2d> weight_;
  Eigen::VectorXd t_diagonal_, t_off_, element_rhs_, delta_, dv_, zq_, zv_, e_q_, e_v_;
  Eigen::Matrix2Xd node_rhs_, y_, y2_;
};

}  // namespace octoarm::simulation
