#pragma once
// The discretised planar Kirchhoff rod (paper eqs. 1-3) in reduced
// coordinates, split MuJoCo-style into a model that is constant during a run
// (RodModel) and a workspace that holds one evaluation of the equations of
// motion (RodEval).
//
// Grids, named as in PyElastica:
//   nodes         i = 0..n     s_i = i h, h = L / n; node 0 is the clamped base.
//   elements      j = 0..n-1   element j joins nodes j and j+1; its tangent
//                              angle theta_j is the generalised coordinate.
//   couple points k = 0..n-1   k = 0 is the clamp (Voronoi length h/2, the
//                              base angle on one side), k >= 1 is interior
//                              node k (Voronoi length h). The tip carries no
//                              couple (m(L) = 0, eq. 3).
// Positions follow by cumulative sums, r_{i+1} = r_i + h (cos theta_i,
// sin theta_i), so inextensibility and unshearability hold by construction.
// The sums start at the base, r_0, which is the origin at rest unless the
// scenario prescribes a base motion (BaseState).

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "core/scenario.h"

namespace octoarm::simulation {

// The clamp at one instant: node 0 and the angle the first element is bent
// against (the couple point k = 0). Node velocities are node 0's velocity
// plus the rotation of the elements; node 0 has no mass.
struct BaseState {
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity_m_per_s = Eigen::Vector2d::Zero();
  double angle_rad = 0.0;
};

// Everything about the discretised arm and its surroundings that does not
// change during a run.
struct RodModel {
  int n = 0;                    // number of elements.
  double length_m = 0.0;        // L0.
  double h_m = 0.0;             // element length L0 / n.
  double base_angle_rad = 0.0;  // clamp angle theta(0) at t = 0 (initial.base_angle).
  // The prescribed base (Scenario::base_motion); empty tables: the base
  // stays at the origin and the clamp at base_angle_rad.
  BaseMotion base_motion;
  std::vector<double> base_breakpoints_s;  // the tables' times, increasing.

  // Per node (n + 1 entries; entry 0 belongs to the clamped base and is unused
  // by the dynamics).
  std::vector<double> node_s_m;               // s_i = i h.
  std::vector<double> node_radius_m;          // gamma(s_i).
  std::vector<double> node_mass_kg;           // rho * integral of A over the node's cell.
  std::vector<double> node_cell_m;            // cell length: h inside, h/2 at the tip.
  std::vector<double> node_damping_kg_per_s;  // translational damping times cell length.

  // Per element (n entries).
  std::vector<double> element_inertia_kg_m2;  // rho * integral of I over the element.
  std::vector<double> element_damping_n_m_s;  // rotational damping times element length.

  // Per couple point (n entries).
  std::vector<double> couple_s_m;             // 0, h, 2h, ..., (n-1) h.
  std::vector<double> couple_length_m;        // Voronoi length: h/2, h, ..., h.
  std::vector<double> couple_stiffness_n_m2;  // EI(s_k).

  // EI at every node, for the control gain mu = mu_tilde EI (eq. 7).
  std::vector<double> node_stiffness_n_m2;

  std::optional<FluidParameters> fluid;
  std::optional<ControlParameters> control;
  std::optional<TargetParameters> target;
  std::vector<Obstacle> obstacles;

  // Penalty contact: normal stiffness per contact point and the damping ratio
  // of a contact against the local node mass (see ComputeContacts).
  double contact_stiffness_n_per_m = 0.0;
  double contact_damping_ratio = 1.0;

  // Builds the discretisation of `scenario` (masses and inertias integrated
  // exactly over each cell for the linear taper).
  static RodModel FromScenario(const Scenario& scenario);

  // Element angles of the initial state: theta_j = theta_b + integral of
  // initial kappa from 0 to the element centre (j + 1/2) h.
  Eigen::VectorXd InitialAngles(const InitialState& initial) const;

  // The prescribed clamp angle at t.
  double BaseAngleAt(double t_s) const { return base_motion.angle.empty() ? base_angle_rad : base_motion.AngleAt(t_s); }
  // The base at t; its velocity that of the position table's segment on
  // `side` of t.
  BaseState BaseAt(double t_s, BaseMotion::Side side = BaseMotion::Side::kAfter) const {
    return {base_motion.PositionAt(t_s), base_motion.VelocityAt(t_s, side), BaseAngleAt(t_s)};
  }
};

// One evaluation of kinematics, sensing, control and forces at (q, v, t).
// Sized once by Resize and reused, so an evaluation allocates nothing.
struct RodEval {
  // Per element.
  Eigen::VectorXd cos_theta, sin_theta;
  // Per node: position r_i, velocity r_t, the velocity-dependent part of the
  // acceleration (r_tt when theta_tt = 0: centripetal terms), unit tangent.
  Eigen::Matrix2Xd position_m, velocity_m_per_s, centripetal_m_per_s2, tangent;

  // Sensing and control (eqs. 4-7) at every node.
  double s_bar_m = 0.0;
  std::optional<Eigen::Vector2d> target_m;  // a point target's position; unset at infinity or without one.
  Eigen::VectorXd sin_alpha, cos_alpha;     // signed bearing, eq. (5).
  Eigen::VectorXd u_n_m;                    // u = -mu sin(alpha), eq. (6); zero when passive.

  // Per couple point k = 0..n-1, plus entry n = 0 (free tip).
  Eigen::VectorXd kappa_per_m;  // discrete curvature (theta_k - theta_{k-1}) / l_k.
  Eigen::VectorXd couple_n_m;   // total internal couple EI kappa + u.

  // Generalised forces: per element torque, per node force.
  Eigen::VectorXd torque_n_m;     // couple differences and rotational damping.
  Eigen::Matrix2Xd node_force_n;  // damping, drag (App. A), contact.
  // Jacobians of the node forces (negated): -dF/dv and -dF/dr, per node.
  std::vector<Eigen::Matrix2d> node_damping_jacobian, node_stiffness_jacobian;

  // Contact diagnostics: the deepest penetration over local radius, count.
  double max_penetration_ratio = 0.0;
  int active_contacts = 0;

  void Resize(int n);
};

// How the tip node continues the last element when element angles become
// node values. Base and interior nodes have one rule (the clamp angle; the
// bisector of the two adjacent elements); the tip has two on purpose:
enum class NodeTip {
  // The last element's own direction. The dynamics' tangent: the tip node
  // ends that straight element, so its drag and its bearing to the target
  // act along it, as the discrete equations of motion have it.
  kLastElement,
  // The last element's angle plus the turn over its distal half with kappa
  // falling linearly from kappa_{n-1} to 0 at the free tip, h kappa_{n-1} / 8:
  // the continuous theta(L) to second order. The output frames' theta.
  kHalfElementTurn,
};

// Tangent angles at the n + 1 nodes from the element angles q, the clamp
// at `base_angle_rad`; the tip by `tip`, with `last_kappa_per_m` =
// kappa_{n-1} for kHalfElementTurn. ComputeKinematics gives the unit
// tangents by the same rule (kLastElement).
std::vector<double> NodeAngles(const RodModel& model, double base_angle_rad, const Eigen::VectorXd& q, NodeTip tip,
                               double last_kappa_per_m = 0.0);

// Stages of one evaluation, in the order of MuJoCo's step: kinematics (from
// the base), then the controller (which sees same-stage positions), then the
// forces.
void ComputeKinematics(const RodModel& model, const BaseState& base, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                       RodEval* eval);
void ComputeControl(const RodModel& model, double t_s, RodEval* eval);
void ComputeForces(const RodModel& model, const Eigen::VectorXd& v, RodEval* eval);
// All three stages.
void Evaluate(const RodModel& model, const BaseState& base, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
              double t_s, RodEval* eval);

// Mechanical energy of the discrete rod: kinetic (nodes and element rotation)
// and elastic (sum of EI kappa^2 l / 2). Needs ComputeKinematics first.
struct RodEnergy {
  double kinetic_j = 0.0;
  double elastic_j = 0.0;
  double Total() const { return kinetic_j + elastic_j; }
};
RodEnergy ComputeEnergy(const RodModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& v, const RodEval& eval);

}  // namespace octoarm::simulation
