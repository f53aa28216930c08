#pragma once
// Static solution of the closed loop (paper Sec. IV-A, eqs. 10-11) computed
// directly, without dynamics: `octoarm equilibrium` (SPEC.md).
//
// Statics of the fixed-free rod (eqs. 2-3) with no external load: n_s = 0
// and the free tip give n = 0; then (EI kappa + u)_s = 0 with zero total couple at the
// tip gives EI kappa = -u = mu sin(alpha), i.e. eq. (10)
//     kappa(s) = mu(s)/EI(s) sin(alpha(s)) = mu_tilde chi(s; s_bar) sin(alpha(s)),
// with chi the indicator of eq. (7) (EI cancels, so the shape does not depend
// on the taper; the code keeps the general form mu/EI). Beyond s_bar chi = 0
// and the passive arm is straight (no load, no couple). The shape is found by
// shooting from the base, r(0) = 0, theta(0) = initial.base_angle_rad,
// theta_s = kappa, r_s = (cos theta, sin theta) (eq. 1), with s_bar solved
// self-consistently: s_bar = argmin_s |r_target - r(s)| of the shape it
// produces (Sec. III-A, continuous in s, not snapped to nodes).
//
// Scope and conventions:
//  * alpha (eq. 5): R(alpha) t = rho_hat, alpha = atan2(t x rho_hat, t . rho_hat)
//    with t = (cos theta, sin theta): a target above a straight arm has
//    alpha > 0 and curls the arm toward it (kappa > 0).
//  * Moving target (velocity != 0): solved for the target's position at
//    t = 0 (`target_moving` is set). The statics of a moving target are not
//    defined; this is the equilibrium the arm would settle to if the target
//    stopped at its initial position.
//  * Target at infinity with slope m (Sec. IV-C): sin(alpha) from eq. (13),
//    the closest point is the tip, s_bar = L; distance_to_target_m is unset
//    and `tip_alignment` = cos(alpha(L)) measures the pointing; the closed form of Sec. IV-C is
//    returned alongside for comparison.
//  * Passive arm (control unset): no load and no couple, so the static arm
//    is straight along the base angle (the initial curvature is not a rest
//    curvature of the model, which has m = EI kappa, eq. 2); s_bar is then the
//    closest point of the straight arm when a target is given.
//  * Obstacles are ignored (`obstacles_ignored` is set when the scenario has
//    any): the statics of contact are out of scope here.
//
// Discretisation: RK4 on a fine uniform grid of M = k N steps (k >= 1 chosen so
// M >= EquilibriumOptions::min_integration_steps), with s_bar inserted as a
// break point so the sharp indicator's jump falls on a step boundary. Output
// is sampled at the N + 1 nodes s_i = i L / N.
//
// Root selection for s_bar: the self-consistent s_bar are the roots of
// g(s_bar) = argmin_s rho(s; s_bar) - s_bar (ScanSelfConsistentSBar below),
// and of those the solution takes the one a dynamic run from the scenario's
// initial shape would reach (ChooseReachedRoot).

#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "core/check.h"
#include "core/scenario.h"

namespace octoarm::simulation {

// The indicator 1{s <= s_bar} of eq. (7) is simulation/control.h's
// SmoothIndicator (quintic smootherstep of width control.indicator_width, or
// the sharp step), the same function the dynamic simulator uses, so a
// settled run and this solution are the same closed loop (checked by
// settling_test).

struct EquilibriumOptions {
  // Number of output elements N (nodes s_i = i L / N); unset: scenario.rod.elements.
  std::optional<int> elements;
  // Absolute tolerance on the self-consistent s_bar [m].
  double tolerance_m = 1e-10;
  // Least number of RK4 steps over [0, L]; rounded up to a multiple of N.
  int min_integration_steps = 4000;
  // Grid points of the s_bar scan over [0, L] that brackets the roots.
  int scan_points = 201;
  // Use the sharp indicator 1{s <= s_bar} instead of the smooth one of width
  // control.indicator_width_m (the closed form of Sec. IV-C assumes it).
  bool sharp_indicator = false;

  // Throws InputError "equilibrium options: field: must be ..., got value"
  // for the first unusable field.
  void Check(const OptionsCheck& check = OptionsCheck("equilibrium options")) const;
};

struct EquilibriumSolution {
  // At the N + 1 nodes s_i = i L / N.
  std::vector<double> s_m, x_m, y_m, theta_rad, kappa_per_m;
  double s_bar_m = 0.0;
  // |r_target - r(s_bar)| for a point target; unset at infinity and without
  // a target.
  std::optional<double> distance_to_target_m;
  // cos(alpha(L)): 1 when the tip points at the target (Prop. 1(ii)); for a
  // target at infinity from eq. (13). Unset without a target.
  std::optional<double> tip_alignment;
  bool converged = false;
  // Bisection iterations spent on the chosen root.
  int iterations = 0;
  std::string message;
  // All self-consistent s_bar found, increasing; s_bar_m is one of them.
  std::vector<double> s_bar_roots_m;
  // RK4 steps used over [0, L].
  int integration_steps = 0;
  bool sharp_indicator = false;
  bool obstacles_ignored = false;
  bool target_moving = false;
  // Target at infinity only (unset otherwise): the Sec. IV-C closed form at
  // the nodes (with the indicator actually used) and its largest deviation
  // from theta_rad.
  struct ClosedForm {
    std::vector<double> theta_rad;
    double max_error_rad = 0.0;
  };
  std::optional<ClosedForm> closed_form;
};

// A self-consistent s_bar and the bisection iterations spent on it.
struct SBarRoot {
  double s_bar_m = 0.0;
  int iterations = 0;
};

// The residual g at the scan points and the roots found from them.
struct SBarScan {
  std::vector<double> grid_m, residual_m;  // scan_points points, 0 .. L.
  std::vector<SBarRoot> roots;             // increasing.
};

// The roots of `residual` g(s_bar) = argmin_s rho(s; s_bar) - s_bar over
// [0, L]: g is scanned at scan_points uniform points; roots are its downward
// sign changes (g above 0 below the root, below 0 above it: the quasi-static
// iteration s_bar <- argmin converges to them), refined to tolerance_m
// (regula falsi, Illinois, safeguarded by bisection) and
// kept only where g is continuous (|g| <= max(1e-6, 1e3 tolerance_m) m at the
// root; an argmin jump between two local minima is not a root); plus s_bar = 0
// when the base is the closest point (g(0) <= that bound) and s_bar = L when
// the tip is (g(L) >= -bound: out of reach, Prop. 1(ii)).
// `scan_residual`, when set, is a cheaper approximation of `residual` used
// for the scan alone (the brackets are checked, and the roots refined, on
// `residual`).
SBarScan ScanSelfConsistentSBar(const std::function<double(double)>& residual, double length_m, int scan_points,
                                double tolerance_m, const std::function<double(double)>& scan_residual = {});

// The root a dynamic run reaches from the closest point s0 of its initial
// shape, where the residual is g0, by the same quasi-static argument: the
// first root in the direction of sign(g0); if there is none that way (or
// g0 = 0), the root nearest to s0. `roots` increasing and not empty.
const SBarRoot& ChooseReachedRoot(const std::vector<SBarRoot>& roots, double s0_m, double g0_m);

// Solves the static closed loop for `scenario` (see the top of this file).
// Throws InputError when the options or the scenario's rod are invalid.
EquilibriumSolution SolveEquilibrium(const Scenario& scenario, const EquilibriumOptions& options = {});

// Closed form of Sec. IV-C: theta(s) for a target at infinity with slope m,
// the equilibrium of theta_s = mu_tilde chi(s) (m cos theta - sin theta)/sqrt(1+m^2)
// (eqs. 10, 13). With phi = atan(m) the right side is mu_tilde chi sin(phi - theta),
// separable:  tan((phi - theta)/2) = tan((phi - theta0)/2) exp(-J(s)),
// J(s) = integral_0^s mu_tilde chi(s') ds'. For theta0 = 0 and m != 0 this
// is the paper's formula
//   theta = 2 atan( sqrt(1+m^2)/m tanh(J/2 + atanh(1/sqrt(1+m^2))) - 1/m )
// (checked to round-off; no typo). The paper's aside theta(s_bar) -> atan(-1/m)
// is the interior closest-point condition alpha(s_bar) = +-pi/2; with the tip
// as closest point (s_bar = L, used here) it does not apply, and theta -> atan(m)
// as J grows. The form above is used because it also covers m = 0 and a
// base angle. J = mu_tilde SmoothIndicatorIntegral(s; s_bar, width)
// (control.h): mu_tilde min(s, s_bar) for indicator_width_m <= 0 (sharp),
// otherwise the exact integral of the smootherstep indicator.
double TargetAtInfinityTheta(double s_m, double slope, double mu_tilde_per_m, double s_bar_m,
                             double base_angle_rad = 0.0, double indicator_width_m = 0.0);

}  // namespace octoarm::simulation
