#include "simulation/rod_model.h"

#include <algorithm>
#include <cmath>

#include "core/polyline.h"
#include "core/units.h"
#include "simulation/control.h"

namespace octoarm::simulation {
namespace {

// Simpson's rule, exact for the quadratic A(s) of the linear taper.
template <typename F>
double Simpson(F f, double a, double b) {
  return (b - a) / 6.0 * (f(a) + 4.0 * f(0.5 * (a + b)) + f(b));
}

// Three-point Gauss-Legendre, exact up to degree 5 (I(s) is quartic).
template <typename F>
double Gauss3(F f, double a, double b) {
  const double c = 0.5 * (a + b), r = 0.5 * (b - a);
  const double x = std::sqrt(0.6);
  return r * (5.0 / 9.0 * f(c - r * x) + 8.0 / 9.0 * f(c) + 5.0 / 9.0 * f(c + r * x));
}

// Integral of the piecewise-linear initial curvature from 0 to s: the
// trapezoid rule over the breakpoints is exact.
double IntegratedCurvature(const InitialState& initial, double s_m) {
  double sum = 0.0, s_prev = 0.0, k_prev = initial.CurvatureAt(0.0);
  for (const Eigen::Vector2d& p : initial.curvature) {
    if (p.x() <= 0.0) continue;
    if (p.x() >= s_m) break;
    const double k = initial.CurvatureAt(p.x());
    sum += 0.5 * (k + k_prev) * (p.x() - s_prev);
    s_prev = p.x();
    k_prev = k;
  }
  sum += 0.5 * (k_prev + initial.CurvatureAt(s_m)) * (s_m - s_prev);
  return sum;
}

Eigen::Vector2d Perp(const Eigen::Vector2d& t) { return {-t.y(), t.x()}; }

// The mean of two adjacent elements at their common node: for angles the
// arithmetic mean, for unit vectors the bisector (the other element's
// direction when the two are opposite).
double NodeMean(double a, double b) { return 0.5 * (a + b); }
Eigen::Vector2d NodeMean(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d sum = a + b;
  const double norm = sum.norm();
  return norm > 0.0 ? Eigen::Vector2d(sum / norm) : b;
}
double Turned(double angle_rad, double turn_rad) { return angle_rad + turn_rad; }
Eigen::Vector2d Turned(const Eigen::Vector2d& direction, double turn_rad) {
  const double c = std::cos(turn_rad), s = std::sin(turn_rad);
  return {c * direction.x() - s * direction.y(), s * direction.x() + c * direction.y()};
}

// The element-to-node rule, for element angles (Value = double) and their
// unit vectors (Value = Eigen::Vector2d, from the cos and sin the kinematics
// has computed, so no further trigonometry): `base` at node 0, NodeMean of
// elements i - 1 and i at node i = 1..n-1, and at node n the last element
// per `tip`. set(i, value) stores node i.
template <typename Value, typename ElementAt, typename SetNode>
void ElementsToNodes(const RodModel& model, const Value& base, ElementAt element, NodeTip tip, double last_kappa_per_m,
                     SetNode set) {
  const int n = model.n;
  set(0, base);
  for (int i = 1; i < n; ++i) set(i, NodeMean(element(i - 1), element(i)));
  if (tip == NodeTip::kLastElement) {
    set(n, element(n - 1));
  } else {
    set(n, Turned(element(n - 1), model.h_m * last_kappa_per_m / 8.0));
  }
}

}  // namespace

RodModel RodModel::FromScenario(const Scenario& scenario) {
  const RodParameters& rod = scenario.rod;
  RodModel m;
  m.n = rod.elements;
  m.length_m = rod.length_m;
  m.h_m = rod.length_m / m.n;
  m.base_angle_rad = scenario.initial.base_angle_rad;
  if (scenario.base_motion) {
    m.base_motion = *scenario.base_motion;
    m.base_breakpoints_s = m.base_motion.Breakpoints();
  }
  m.fluid = scenario.fluid;
  m.control = scenario.control;
  m.target = scenario.target;
  m.obstacles = scenario.obstacles;

  const int n = m.n;
  const double h = m.h_m, rho = rod.density_kg_per_m3;
  const double area0 = rod.AreaAt(0.0), second0 = rod.SecondMomentAt(0.0);
  auto area = [&](double s) { return rod.AreaAt(s); };
  auto second = [&](double s) { return rod.SecondMomentAt(s); };
  const bool scaled = rod.damping_model == DampingModel::kInertiaScaled;

  m.node_s_m.resize(n + 1);
  m.node_radius_m.resize(n + 1);
  m.node_mass_kg.assign(n + 1, 0.0);
  m.node_cell_m.assign(n + 1, 0.0);
  m.node_damping_kg_per_s.assign(n + 1, 0.0);
  m.node_stiffness_n_m2.resize(n + 1);
  for (int i = 0; i <= n; ++i) {
    const double s = i * h;
    m.node_s_m[i] = s;
    m.node_radius_m[i] = rod.RadiusAt(s);
    m.node_stiffness_n_m2[i] = rod.BendingStiffnessAt(s);
    if (i == 0) continue;
    // Each node carries the mass of its Voronoi cell (half an element on each side).
    const double a = s - 0.5 * h, b = std::min(s + 0.5 * h, rod.length_m);
    const double area_integral = Simpson(area, a, b);
    m.node_cell_m[i] = b - a;
    m.node_mass_kg[i] = rho * area_integral;
    // eq. (2), -zeta r_t per unit length; scaled: zeta A(s)/A(0).
    m.node_damping_kg_per_s[i] = rod.damping * (scaled ? area_integral / area0 : (b - a));
  }

  m.element_inertia_kg_m2.resize(n);
  m.element_damping_n_m_s.resize(n);
  for (int j = 0; j < n; ++j) {
    const double a = j * h, b = (j + 1) * h;
    const double second_integral = Gauss3(second, a, b);
    m.element_inertia_kg_m2[j] = rho * second_integral;
    // eq. (2), -zeta theta_t per unit length; scaled: zeta I(s)/I(0).
    m.element_damping_n_m_s[j] = rod.damping * (scaled ? second_integral / second0 : h);
  }

  m.couple_s_m.resize(n);
  m.couple_length_m.resize(n);
  m.couple_stiffness_n_m2.resize(n);
  for (int k = 0; k < n; ++k) {
    m.couple_s_m[k] = k * h;
    m.couple_length_m[k] = k == 0 ? 0.5 * h : h;
    m.couple_stiffness_n_m2[k] = rod.BendingStiffnessAt(k * h);
  }
  return m;
}

Eigen::VectorXd RodModel::InitialAngles(const InitialState& initial) const {
  Eigen::VectorXd q(n);
  for (int j = 0; j < n; ++j) q[j] = base_angle_rad + IntegratedCurvature(initial, (j + 0.5) * h_m);
  return q;
}

std::vector<double> NodeAngles(const RodModel& model, double base_angle_rad, const Eigen::VectorXd& q, NodeTip tip,
                               double last_kappa_per_m) {
  std::vector<double> theta(model.n + 1);
  ElementsToNodes(
      model, base_angle_rad, [&](int j) { return q[j]; }, tip, last_kappa_per_m,
      [&](int i, double angle) { theta[i] = angle; });
  return theta;
}

void RodEval::Resize(int n) {
  cos_theta.resize(n);
  sin_theta.resize(n);
  position_m.resize(2, n + 1);
  velocity_m_per_s.resize(2, n + 1);
  centripetal_m_per_s2.resize(2, n + 1);
  tangent.resize(2, n + 1);
  sin_alpha.setZero(n + 1);
  cos_alpha.setOnes(n + 1);
  u_n_m.setZero(n + 1);
  kappa_per_m.setZero(n + 1);
  couple_n_m.setZero(n + 1);
  torque_n_m.resize(n);
  node_force_n.resize(2, n + 1);
  node_damping_jacobian.assign(n + 1, Eigen::Matrix2d::Zero());
  node_stiffness_jacobian.assign(n + 1, Eigen::Matrix2d::Zero());
}

void ComputeKinematics(const RodModel& model, const BaseState& base, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                       RodEval* e) {
  const int n = model.n;
  const double h = model.h_m;
  // The base moves with piecewise-constant velocity (the tables are linear
  // between breakpoints, where steps end): no acceleration term of its own.
  e->position_m.col(0) = base.position_m;
  e->velocity_m_per_s.col(0) = base.velocity_m_per_s;
  e->centripetal_m_per_s2.col(0).setZero();
  for (int j = 0; j < n; ++j) {
    const double c = std::cos(q[j]), s = std::sin(q[j]);
    e->cos_theta[j] = c;
    e->sin_theta[j] = s;
    // eq. (1): r_s = a; the velocity is the sum of h b_j theta_t over proximal elements.
    e->position_m(0, j + 1) = e->position_m(0, j) + h * c;
    e->position_m(1, j + 1) = e->position_m(1, j) + h * s;
    e->velocity_m_per_s(0, j + 1) = e->velocity_m_per_s(0, j) - h * s * v[j];
    e->velocity_m_per_s(1, j + 1) = e->velocity_m_per_s(1, j) + h * c * v[j];
    const double w2 = v[j] * v[j];
    e->centripetal_m_per_s2(0, j + 1) = e->centripetal_m_per_s2(0, j) - h * c * w2;
    e->centripetal_m_per_s2(1, j + 1) = e->centripetal_m_per_s2(1, j) - h * s * w2;
  }
  ElementsToNodes(
      model, Eigen::Vector2d(std::cos(base.angle_rad), std::sin(base.angle_rad)),
      [&](int j) { return Eigen::Vector2d(e->cos_theta[j], e->sin_theta[j]); }, NodeTip::kLastElement, 0.0,
      [&](int i, const Eigen::Vector2d& t) { e->tangent.col(i) = t; });

  // Discrete curvature at the couple points; the tip (entry n) has none.
  for (int k = 0; k < n; ++k) {
    const double prev = k == 0 ? base.angle_rad : q[k - 1];
    e->kappa_per_m[k] = (q[k] - prev) / model.couple_length_m[k];
  }
  e->kappa_per_m[n] = 0.0;
}

void ComputeControl(const RodModel& model, double t_s, RodEval* e) {
  const int n = model.n;
  e->target_m.reset();
  if (model.target.has_value() && !model.target->AtInfinity()) e->target_m = model.target->PositionAt(t_s);
  if (!model.target.has_value()) {
    e->s_bar_m = 0.0;
    e->sin_alpha.setZero();
    e->cos_alpha.setOnes();
    e->u_n_m.setZero();
    return;
  }
  if (model.target->AtInfinity()) {
    // Sec. IV-C: the whole arm is active, s_bar = L (see docs/simulation.md).
    e->s_bar_m = model.length_m;
    const double slope = *model.target->at_infinity_slope;
    for (int i = 0; i <= n; ++i) {
      const Bearing b = BearingToInfinity(e->tangent.col(i), slope);
      e->sin_alpha[i] = b.sin_alpha;
      e->cos_alpha[i] = b.cos_alpha;
    }
  } else {
    e->s_bar_m = ClosestArcLength(e->position_m, model.h_m, *e->target_m);
    for (int i = 0; i <= n; ++i) {
      const Bearing b = BearingTo(e->tangent.col(i), e->position_m.col(i), *e->target_m);
      e->sin_alpha[i] = b.sin_alpha;
      e->cos_alpha[i] = b.cos_alpha;
    }
  }
  if (!model.control.has_value()) {
    e->u_n_m.setZero();
    return;
  }
  const double mu_tilde = model.control->mu_tilde_per_m;
  const double width = model.control->indicator_width_m;
  for (int i = 0; i <= n; ++i) {
    // eq. (7): mu = mu_tilde EI(s) 1{s <= s_bar}, smoothed; eq. (6): u = -mu sin(alpha).
    const double mu = mu_tilde * model.node_stiffness_n_m2[i] * SmoothIndicator(model.node_s_m[i], e->s_bar_m, width);
    e->u_n_m[i] = -mu * e->sin_alpha[i];
  }
}

namespace {

// Penalty contact of every segment with every disc, with the rod's local
// radius: force k delta - c v_n along the outward normal, never pulling.
// Each segment's force is shared by its two nodes in proportion to the
// closest point's position; the Jacobians are lumped on the nodes.
void ComputeContacts(const RodModel& model, RodEval* e) {
  e->max_penetration_ratio = 0.0;
  e->active_contacts = 0;
  if (model.obstacles.empty()) return;
  const int n = model.n;
  const double k = model.contact_stiffness_n_per_m;
  for (const Obstacle& disc : model.obstacles) {
    for (int j = 0; j < n; ++j) {
      const Eigen::Vector2d p = e->position_m.col(j);
      const double r_max = std::max(model.node_radius_m[j], model.node_radius_m[j + 1]);
      // Cheap rejection: the disc is farther than the segment's reach.
      if ((disc.center_m - p).norm() > disc.radius_m + r_max + model.h_m) continue;
      const SegmentProjection foot = ProjectOntoSegment(disc.center_m, p, e->position_m.col(j + 1));
      const double t = foot.fraction;
      const Eigen::Vector2d away = foot.nearest - disc.center_m;
      const double d = away.norm();
      const double r_local = (1.0 - t) * model.node_radius_m[j] + t * model.node_radius_m[j + 1];
      const double depth = disc.radius_m + r_local - d;
      if (depth <= 0.0 || !(d > 0.0)) continue;
      const Eigen::Vector2d normal = away / d;
      e->max_penetration_ratio = std::max(e->max_penetration_ratio, depth / r_local);
      ++e->active_contacts;
      const double w[2] = {1.0 - t, t};
      const Eigen::Vector2d v_contact = w[0] * e->velocity_m_per_s.col(j) + w[1] * e->velocity_m_per_s.col(j + 1);
      const double mass = w[0] * model.node_mass_kg[std::max(j, 1)] + w[1] * model.node_mass_kg[j + 1];
      const double c = 2.0 * model.contact_damping_ratio * std::sqrt(k * mass);
      const double force = std::max(0.0, k * depth - c * v_contact.dot(normal));
      if (force <= 0.0) continue;
      const Eigen::Matrix2d nn = normal * normal.transpose();
      for (int side = 0; side < 2; ++side) {
        const int i = j + side;
        if (i == 0) continue;  // the clamp takes its share.
        e->node_force_n.col(i) += w[side] * force * normal;
        e->node_stiffness_jacobian[i] += w[side] * k * nn;
        e->node_damping_jacobian[i] += w[side] * c * nn;
      }
    }
  }
}

}  // namespace

void ComputeForces(const RodModel& model, const Eigen::VectorXd& v, RodEval* e) {
  const int n = model.n;
  // Internal couple EI kappa + u at every couple point; zero at the free tip (eq. 3).
  for (int k = 0; k < n; ++k) e->couple_n_m[k] = model.couple_stiffness_n_m2[k] * e->kappa_per_m[k] + e->u_n_m[k];
  e->couple_n_m[n] = 0.0;
  // eq. (2): the element torque is the difference of the couples at its ends,
  // (EI kappa)_s + u_s, minus rotational damping.
  for (int j = 0; j < n; ++j)
    e->torque_n_m[j] = e->couple_n_m[j + 1] - e->couple_n_m[j] - model.element_damping_n_m_s[j] * v[j];

  e->node_force_n.col(0).setZero();
  for (int i = 1; i <= n; ++i) {
    const Eigen::Vector2d vel = e->velocity_m_per_s.col(i);
    const double zeta = model.node_damping_kg_per_s[i];
    e->node_force_n.col(i) = -zeta * vel;
    e->node_damping_jacobian[i] = zeta * Eigen::Matrix2d::Identity();
    e->node_stiffness_jacobian[i].setZero();
    if (model.fluid.has_value()) {
      // App. A: f = -1/2 rho_w Q [A_tan c_tan v1|v1|, A_per c_per v2|v2|] in the material frame.
      const FluidParameters& fluid = *model.fluid;
      const Eigen::Vector2d t = e->tangent.col(i);
      const Eigen::Vector2d b = Perp(t);
      const double v1 = vel.dot(t), v2 = vel.dot(b);
      const double r = model.node_radius_m[i];
      const double coef_tan = 0.5 * fluid.density_kg_per_m3 * 2.0 * kPi * r * fluid.c_tan * model.node_cell_m[i];
      const double coef_per = 0.5 * fluid.density_kg_per_m3 * 2.0 * r * fluid.c_per * model.node_cell_m[i];
      e->node_force_n.col(i) -= coef_tan * v1 * std::abs(v1) * t + coef_per * v2 * std::abs(v2) * b;
      e->node_damping_jacobian[i] +=
          2.0 * coef_tan * std::abs(v1) * t * t.transpose() + 2.0 * coef_per * std::abs(v2) * b * b.transpose();
    }
  }
  ComputeContacts(model, e);
}

void Evaluate(const RodModel& model, const BaseState& base, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
              double t_s, RodEval* eval) {
  ComputeKinematics(model, base, q, v, eval);
  ComputeControl(model, t_s, eval);
  ComputeForces(model, v, eval);
}

RodEnergy ComputeEnergy(const RodModel& model, const Eigen::VectorXd& /*q*/, const Eigen::VectorXd& v,
                        const RodEval& eval) {
  RodEnergy energy;
  for (int i = 1; i <= model.n; ++i)
    energy.kinetic_j += 0.5 * model.node_mass_kg[i] * eval.velocity_m_per_s.col(i).squaredNorm();
  for (int j = 0; j < model.n; ++j) {
    energy.kinetic_j += 0.5 * model.element_inertia_kg_m2[j] * v[j] * v[j];
    const double kappa = eval.kappa_per_m[j];
    energy.elastic_j += 0.5 * model.couple_stiffness_n_m2[j] * kappa * kappa * model.couple_length_m[j];
  }
  return energy;
}

}  // namespace octoarm::simulation
