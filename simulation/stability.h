#pragma once
// Linear stability of the closed loop about its equilibrium (paper Prop. 2):
// `octoarm stability` (docs/simulation.md, "Linear stability").
//
// The reduced equations of motion q_t = v, v_t = a(q, v) (element angles q,
// a = M(q)^{-1} Phi(q, v), the integrator's own right-hand side, sensing and
// control included) are linearised about the discrete equilibrium (q*, 0):
//     d/dt [dq; dv] = [0, I; K, C] [dq; dv],  K = da/dq,  C = da/dv,
// both by central differences of a. q* solves a(q, 0) = 0 by Newton's method
// from the continuous equilibrium of equilibrium.h sampled at the element
// centres, with the same Jacobian K. The quadratic drag of App. A has no
// linear part at v = 0, so only the rod's own damping enters C.
//
// A fixed clamp and a fixed target (a point or at infinity) are required: a
// driven base or a moving target has no equilibrium. Obstacles are ignored,
// as in equilibrium.h (`obstacles_ignored`).

#include <Eigen/Core>
#include <complex>
#include <functional>
#include <string>
#include <vector>

#include "core/check.h"
#include "core/scenario.h"

namespace octoarm::simulation {

struct StabilityOptions {
  double angle_step_rad = 1e-6;       // central-difference step in q.
  double rate_step_rad_per_s = 1e-6;  // central-difference step in v.
  // Newton on a(q, 0) = 0 stops when the update is below this in every angle.
  double equilibrium_tolerance_rad = 1e-11;
  int max_newton_iterations = 40;
  int reported_modes = 3;  // leading eigenvalues whose mode shapes are kept.

  // Throws InputError "stability options: field: must be ..., got value".
  void Check(const OptionsCheck& check = OptionsCheck("stability options")) const;
};

// One eigenvalue of the linearised system and, for the leading ones, its
// mode: the element-angle part of the eigenvector, scaled so its largest
// entry is 1 (real).
struct StabilityMode {
  std::complex<double> eigenvalue;
  Eigen::VectorXcd theta;  // n entries; empty beyond StabilityOptions::reported_modes.
  double FrequencyHz() const;
  // -Re / |lambda|: 1 for a critically damped real mode, 0 on the axis.
  double DampingRatio() const;
};

struct StabilityAnalysis {
  Eigen::VectorXd equilibrium_angles_rad;  // q*, n element angles.
  double s_bar_m = 0.0;                    // the closest point at q*.
  double residual_rad_per_s2 = 0.0;        // max |a(q*, 0)|.
  int newton_iterations = 0;
  bool converged = false;
  std::string message;  // why Newton failed; empty when converged.
  bool obstacles_ignored = false;
  // The eigenvalues with Im >= 0 (one of each complex pair), by real part,
  // largest first; the first reported_modes carry their modes.
  std::vector<StabilityMode> modes;

  const StabilityMode& Leading() const { return modes.front(); }
  // Every eigenvalue strictly in the left half-plane.
  bool Stable() const { return Leading().eigenvalue.real() < 0.0; }
};

// Throws InputError "<where>: base_motion: ..." or "<where>: target.velocity:
// ..." when the scenario has no equilibrium to linearise about.
void RequireEquilibrium(const Scenario& scenario, const std::string& where);

// The linear stability of `scenario`'s equilibrium (see the top of this file).
// Throws InputError for a scenario without one (RequireEquilibrium) or
// invalid options; a Newton that does not converge returns converged = false
// with no modes.
StabilityAnalysis AnalyseStability(const Scenario& scenario, const StabilityOptions& options = {});

// Where the leading eigenvalue crosses the imaginary axis between two values
// of a scalar parameter with different stability: bisection until the
// interval is below `tolerance` (same units), `analyse` giving the analysis at
// a value. `mode` is the leading mode at the unstable end of the last interval.
struct StabilityBoundary {
  double value = 0.0;
  StabilityMode mode;
  int analyses = 0;
};
StabilityBoundary BisectStabilityBoundary(const std::function<StabilityAnalysis(double)>& analyse, double stable_value,
                                          double unstable_value, double tolerance);

// A dynamic run started on the leading mode, Re(e^{lambda t} phi) at t = 0
// with the largest angle `perturbation_rad`: whether the perturbation grows. The deviation is the RMS over nodes of the
// distance to the equilibrium's nodes, its amplitude the maximum over a window of one and a half periods of the leading
// mode (at least 0.5 s, at most a quarter of the run) at the start and at the end.
struct DynamicCheck {
  double duration_s = 0.0;
  double perturbation_rad = 0.0;
  double early_amplitude_m = 0.0, late_amplitude_m = 0.0;
  double window_s = 0.0;
  // ln(late / early) over the time between the windows.
  double growth_rate_per_s = 0.0;
  bool diverged = false;
  bool Grows() const { return diverged || late_amplitude_m > early_amplitude_m; }
};
DynamicCheck CheckDynamically(const Scenario& scenario, const StabilityAnalysis& analysis, double duration_s,
                              double perturbation_rad = 1e-3);

}  // namespace octoarm::simulation
