#pragma once
// A scenario: everything a simulation of the arm needs, in SI units
// (SPEC.md, "A scenario"). Plain structs with the paper's Table I as inline
// defaults; files are read and validated by core/io/scenario_io.h.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace octoarm {

// How the rod's internal dissipation is distributed along the arm.
enum class DampingModel {
  // The paper's literal form, eq. (2): -zeta r_t and -zeta theta_t per unit
  // length, the same zeta everywhere.
  kPaper,
  // zeta scaled with the local section: the translational term by
  // A(s)/A(0) (proportional to the local mass), the rotational term by
  // I(s)/I(0) (proportional to the local rotational inertia). Equal to the
  // paper's form at the base; does not overdamp the thin distal arm.
  kInertiaScaled,
};

// Geometry and material of the tapered arm (paper Sec. V, Table I).
struct RodParameters {
  double length_m = 0.2;            // L0, undeformed length.
  double base_radius_m = 0.01;      // radius at s = 0.
  double tip_radius_m = 0.001;      // radius at s = L0; linear in between.
  double density_kg_per_m3 = 1042;  // varrho.
  double youngs_modulus_pa = 1e4;   // E.
  double damping = 0.01;            // zeta [kg/s] (per unit length).
  DampingModel damping_model = DampingModel::kInertiaScaled;
  int elements = 100;  // number of rod elements N.

  // Local radius gamma(s), linear taper (Sec. V).
  double RadiusAt(double s_m) const {
    const double f = s_m / length_m;
    return tip_radius_m * f + base_radius_m * (1.0 - f);
  }
  // Cross-section area A = pi gamma^2.
  double AreaAt(double s_m) const;
  // Second moment of area I = A^2 / (4 pi).
  double SecondMomentAt(double s_m) const;
  // Bending stiffness EI(s).
  double BendingStiffnessAt(double s_m) const { return youngs_modulus_pa * SecondMomentAt(s_m); }
};

// Quadratic anisotropic drag of App. A.
struct FluidParameters {
  double density_kg_per_m3 = 1022;  // varrho_water.
  double c_tan = 0.155;             // tangential drag coefficient.
  double c_per = 5.065;             // normal drag coefficient.
};

// The sensory feedback law, eqs. (6)-(7).
struct ControlParameters {
  double mu_tilde_per_m = 30;       // gain mu_tilde of eq. (7) [1/m].
  double indicator_width_m = 0.02;  // length over which the smooth 1{s <= s_bar} falls from 1 to 0.
};

// A static or constant-velocity target, or a target at infinity (Sec. IV-C).
struct TargetParameters {
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();        // at t = 0.
  Eigen::Vector2d velocity_m_per_s = Eigen::Vector2d::Zero();  // constant.
  // Set when the target is at infinity along slope m (eq. 13); then
  // position and velocity are unused.
  std::optional<double> at_infinity_slope;

  bool AtInfinity() const { return at_infinity_slope.has_value(); }
  Eigen::Vector2d PositionAt(double t_s) const { return position_m + t_s * velocity_m_per_s; }
};

// Initial configuration: piecewise-linear kappa(s) from [s, kappa] pairs
// (empty = straight) and the base angle.
struct InitialState {
  std::vector<Eigen::Vector2d> curvature;  // (s [m], kappa [1/m]), s increasing.
  double base_angle_rad = 0.0;

  // kappa at s: linear between the given pairs, held constant beyond them.
  double CurvatureAt(double s_m) const;
};

// A rigid disc the rod must not pass through.
struct Obstacle {
  Eigen::Vector2d center_m = Eigen::Vector2d::Zero();
  double radius_m = 0.0;
};

// A prescribed motion of the clamped base (a driven clamp), lab frame: the
// clamp angle and the base position, each a table piecewise linear in time,
// held at its first value before the first entry and at its last after the
// last. An empty table prescribes nothing: AngleAt is 0 and PositionAt the
// origin (the simulator then holds the clamp at initial.base_angle).
struct BaseMotion {
  std::vector<Eigen::Vector2d> angle;     // (t [s], angle [rad]), t strictly increasing.
  std::vector<Eigen::Vector3d> position;  // (t [s], x [m], y [m]), t strictly increasing.

  // Which side of a breakpoint a velocity is taken on: the table segment
  // that begins at t (kAfter) or the one that ends there (kBefore).
  enum class Side { kAfter, kBefore };

  double AngleAt(double t_s) const;
  Eigen::Vector2d PositionAt(double t_s) const;
  // Slopes of the tables, 0 before the first entry and after the last.
  double AngularVelocityAt(double t_s, Side side = Side::kAfter) const;
  Eigen::Vector2d VelocityAt(double t_s, Side side = Side::kAfter) const;
  // The times of both tables' entries, increasing, each once.
  std::vector<double> Breakpoints() const;
};

struct TimeParameters {
  double duration_s = 2.0;          // simulated time.
  double output_interval_s = 0.01;  // one output frame per interval.
  // Fixed time step; unset = automatic step size under error control.
  std::optional<double> dt_s;
  double tolerance = 1e-6;  // local error tolerance of the automatic step size [m].
};

struct Scenario {
  std::string name;
  std::string comment;  // what the case reproduces, for people.
  RodParameters rod;
  // Unset: no surrounding fluid ("fluid": null), no drag.
  std::optional<FluidParameters> fluid = FluidParameters{};
  // Unset: a passive arm ("control": null).
  std::optional<ControlParameters> control = ControlParameters{};
  // Required when control is set.
  std::optional<TargetParameters> target;
  InitialState initial;
  // Unset: the base stays at the origin at initial.base_angle.
  std::optional<BaseMotion> base_motion;
  std::vector<Obstacle> obstacles;
  TimeParameters time;
  // A scenario file's `render` section (how `octoarm synth` films the arm)
  // is read by synth/render_io.h, not held here: the physics has no camera.
};

}  // namespace octoarm
