#include "simulation/equilibrium.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <sstream>

#include "core/error.h"
#include "simulation/control.h"

namespace octoarm::simulation {
namespace {

// Wraps an angle to (-pi, pi].
double WrapAngle(double a_rad) {
  const double two_pi = 2.0 * std::numbers::pi;
  a_rad = std::fmod(a_rad + std::numbers::pi, two_pi);
  if (a_rad <= 0.0) a_rad += two_pi;
  return a_rad - std::numbers::pi;
}

// State of the shooting ODE (eq. 1): position and tangent angle.
struct State {
  double x_m = 0.0, y_m = 0.0, theta_rad = 0.0;
};

// One closed-loop static problem: everything the right-hand side needs.
struct Problem {
  const RodParameters* rod = nullptr;
  double length_m = 0.0;
  double base_angle_rad = 0.0;
  bool active = false;  // control set
  double mu_tilde_per_m = 0.0;
  double width_m = 0.0;  // <= 0: sharp indicator
  // The target: a point, or at infinity along a slope; neither without one.
  std::optional<Eigen::Vector2d> target_m;
  std::optional<double> slope;
  // Set: kappa is this initial curvature instead of the feedback law (the
  // initial shape, for the root selection).
  const InitialState* prescribed = nullptr;

  // sin(alpha) of eq. (5) (finite target) or eq. (13) (target at infinity).
  double SinAlpha(const State& q) const { return SinAlpha(q, std::cos(q.theta_rad), std::sin(q.theta_rad)); }
  // The same with the tangent's cos and sin given.
  double SinAlpha(const State& q, double c, double s) const {
    if (slope) return (*slope * c - s) / std::sqrt(1.0 + *slope * *slope);
    const double rx = target_m->x() - q.x_m, ry = target_m->y() - q.y_m;
    const double rho = std::hypot(rx, ry);
    // On the target alpha is undefined; kappa is bounded, take 0.
    if (rho == 0.0) return 0.0;
    return (c * ry - s * rx) / rho;  // t x rho_hat
  }
  double CosAlpha(const State& q) const {
    const double c = std::cos(q.theta_rad), s = std::sin(q.theta_rad);
    if (slope) return (c + *slope * s) / std::sqrt(1.0 + *slope * *slope);
    const double rx = target_m->x() - q.x_m, ry = target_m->y() - q.y_m;
    const double rho = std::hypot(rx, ry);
    if (rho == 0.0) return 1.0;
    return (c * rx + s * ry) / rho;  // t . rho_hat
  }

  // Eq. (10): kappa = mu/EI sin(alpha), mu = mu_tilde EI chi (eq. 7). For the
  // sharp indicator chi is evaluated at s_chi (a point inside the current RK4
  // step, which never straddles s_bar) so its jump is taken one-sidedly.
  // EI cancels in mu / EI = mu_tilde chi, so the taper never enters the shape.
  double Kappa(double s_m, double s_chi_m, const State& q, double s_bar_m) const {
    return Kappa(s_m, s_chi_m, q, s_bar_m, std::cos(q.theta_rad), std::sin(q.theta_rad));
  }
  double Kappa(double s_m, double s_chi_m, const State& q, double s_bar_m, double c, double s) const {
    if (prescribed) return prescribed->CurvatureAt(s_m);
    if (!active) return 0.0;
    // The dynamics' indicator (control.h). The sharp step is taken at s_chi,
    // never equal to s_bar, so its value 1/2 at the jump never enters.
    const double chi = SmoothIndicator(width_m > 0.0 ? s_m : s_chi_m, s_bar_m, width_m);
    if (chi == 0.0) return 0.0;
    return mu_tilde_per_m * chi * SinAlpha(q, c, s);
  }

  State Rhs(double s_m, double s_chi_m, const State& q, double s_bar_m) const {
    const double c = std::cos(q.theta_rad), s = std::sin(q.theta_rad);
    return {c, s, Kappa(s_m, s_chi_m, q, s_bar_m, c, s)};
  }
};

State Axpy(const State& q, double h, const State& d) {
  return {q.x_m + h * d.x_m, q.y_m + h * d.y_m, q.theta_rad + h * d.theta_rad};
}

// Classical RK4 step over [s, s + h]; chi (sharp) is taken at the step's midpoint.
State Rk4Step(const Problem& p, double s_m, double h_m, const State& q, double s_bar_m) {
  const double mid = s_m + 0.5 * h_m;
  const State k1 = p.Rhs(s_m, mid, q, s_bar_m);
  const State k2 = p.Rhs(mid, mid, Axpy(q, 0.5 * h_m, k1), s_bar_m);
  const State k3 = p.Rhs(mid, mid, Axpy(q, 0.5 * h_m, k2), s_bar_m);
  const State k4 = p.Rhs(s_m + h_m, mid, Axpy(q, h_m, k3), s_bar_m);
  return {q.x_m + h_m / 6.0 * (k1.x_m + 2.0 * k2.x_m + 2.0 * k3.x_m + k4.x_m),
          q.y_m + h_m / 6.0 * (k1.y_m + 2.0 * k2.y_m + 2.0 * k3.y_m + k4.y_m),
          q.theta_rad + h_m / 6.0 * (k1.theta_rad + 2.0 * k2.theta_rad + 2.0 * k3.theta_rad + k4.theta_rad)};
}

// A shot: the fine samples (uniform grid plus s_bar as a break point), the
// curvature just right of each sample (for the Hermite refinement of the
// argmin) and just left of it (for output), and the state at s_bar.
struct Shot {
  const Problem* problem = nullptr;
  double s_bar_m = 0.0;
  std::vector<double> s_m;
  std::vector<State> q;
  std::vector<size_t> grid_index;  // sample index of the uniform grid point j
  State at_s_bar;

  // The curvature at sample i, the sharp indicator taken inside the interval
  // to its right or to its left (computed when asked: few samples need it).
  double KappaRight(size_t i) const {
    return problem->Kappa(s_m[i], i + 1 < s_m.size() ? 0.5 * (s_m[i] + s_m[i + 1]) : s_m[i], q[i], s_bar_m);
  }
  double KappaLeft(size_t i) const {
    return problem->Kappa(s_m[i], i > 0 ? 0.5 * (s_m[i] + s_m[i - 1]) : s_m[i], q[i], s_bar_m);
  }
};

// Shoots from the base (r(0) = 0, theta(0) = base angle) over [0, L] with
// `steps` uniform RK4 steps plus the break point s_bar.
Shot Shoot(const Problem& p, int steps, double s_bar_m) {
  Shot shot;
  shot.problem = &p;
  shot.s_bar_m = s_bar_m;
  shot.s_m.reserve(steps + 2);
  shot.q.reserve(steps + 2);
  const double h = p.length_m / steps;
  State q{0.0, 0.0, p.base_angle_rad};
  double s = 0.0;
  shot.s_m.push_back(0.0);
  shot.q.push_back(q);
  shot.grid_index.push_back(0);
  shot.at_s_bar = q;
  for (int j = 0; j < steps; ++j) {
    const double s_next = (j + 1 == steps) ? p.length_m : (j + 1) * h;
    // Break points closer than 1e-9 of a step to a grid point would give
    // degenerate intervals; the jump then falls on the grid point itself.
    const double snap = 1e-9 * h;
    if (s_bar_m > s + snap && s_bar_m < s_next - snap) {
      // Break at s_bar: the sharp indicator jumps there.
      q = Rk4Step(p, s, s_bar_m - s, q, s_bar_m);
      s = s_bar_m;
      shot.s_m.push_back(s);
      shot.q.push_back(q);
      shot.at_s_bar = q;
    }
    q = Rk4Step(p, s, s_next - s, q, s_bar_m);
    s = s_next;
    shot.s_m.push_back(s);
    shot.q.push_back(q);
    shot.grid_index.push_back(shot.s_m.size() - 1);
    if (std::abs(s - s_bar_m) <= snap) shot.at_s_bar = q;
  }
  return shot;
}

// h(s) = rho . t (the half-derivative -d(rho^2)/ds / 2) and its derivative
// h_s = -1 + kappa rho . n, with n = (-sin theta, cos theta).
void HAndSlope(const Eigen::Vector2d& target, const State& q, double kappa, double* h, double* dh) {
  const double c = std::cos(q.theta_rad), s = std::sin(q.theta_rad);
  const double rx = target.x() - q.x_m, ry = target.y() - q.y_m;
  *h = rx * c + ry * s;
  *dh = -1.0 + kappa * (-rx * s + ry * c);
}

// argmin_s |target - r(s)| over the shot, continuous in s: the nearest
// sample, then the root of h on the adjacent interval where it falls from
// + to -, on the cubic Hermite interpolant of h (h and h_s at both ends).
double ClosestArcLengthOnShot(const Shot& shot, const Eigen::Vector2d& target) {
  const size_t n = shot.s_m.size();
  size_t best = 0;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < n; ++i) {
    const double d2 = (target - Eigen::Vector2d(shot.q[i].x_m, shot.q[i].y_m)).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = i;
    }
  }
  auto h_at = [&](size_t i, bool right_side, double* h, double* dh) {
    HAndSlope(target, shot.q[i], right_side ? shot.KappaRight(i) : shot.KappaLeft(i), h, dh);
  };
  // Root of the Hermite cubic of h on [i, i+1], given h(i) > 0 >= h(i+1).
  auto refine = [&](size_t i) {
    double h0, d0, h1, d1;
    h_at(i, true, &h0, &d0);
    h_at(i + 1, false, &h1, &d1);
    const double a = shot.s_m[i], len = shot.s_m[i + 1] - a;
    auto cubic = [&](double u) {
      const double u2 = u * u, u3 = u2 * u;
      return (2 * u3 - 3 * u2 + 1) * h0 + (u3 - 2 * u2 + u) * len * d0 + (-2 * u3 + 3 * u2) * h1 + (u3 - u2) * len * d1;
    };
    double lo = 0.0, hi = 1.0;
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      (cubic(mid) > 0.0 ? lo : hi) = mid;
    }
    return a + 0.5 * (lo + hi) * len;
  };
  // h > 0: the distance still decreases along s. Walk from the nearest
  // sample to the sign change of h (near-ties of the sample distances can
  // leave it one sample off).
  auto h_of = [&](size_t i, bool right_side) {
    double h, dh;
    h_at(i, right_side, &h, &dh);
    return h;
  };
  size_t i = best;
  while (i + 1 < n && h_of(i, true) > 0.0 && h_of(i + 1, false) > 0.0) ++i;
  while (i > 0 && h_of(i, true) <= 0.0 && h_of(i - 1, true) <= 0.0) --i;
  if (h_of(i, true) > 0.0) return i + 1 < n ? refine(i) : shot.s_m[i];  // i + 1 == n: the tip
  if (i > 0 && h_of(i - 1, true) > 0.0) return refine(i - 1);
  return shot.s_m[i];  // the base
}

// Throws InputError for a scenario the static solver cannot take.
void CheckScenario(const Scenario& scenario, int n_elements) {
  const RodParameters& rod = scenario.rod;
  if (!(rod.length_m > 0.0) || !std::isfinite(rod.length_m)) throw InputError("scenario: rod.length", "must be > 0");
  if (!(rod.base_radius_m > 0.0) || !(rod.tip_radius_m > 0.0))
    throw InputError("scenario: rod", "radii must be > 0 (EI > 0 along the arm)");
  if (!(rod.youngs_modulus_pa > 0.0)) throw InputError("scenario: rod.youngs_modulus", "must be > 0");
  if (n_elements < 1) throw InputError("scenario: rod.elements", "must be >= 1");
  if (scenario.control && !scenario.target) throw InputError("scenario: target", "required when control is set");
  if (scenario.control && (!(scenario.control->mu_tilde_per_m >= 0.0) || !(scenario.control->indicator_width_m >= 0.0)))
    throw InputError("scenario: control", "mu_tilde and indicator_width must be >= 0");
}

// The static closed loop of `scenario`; a moving target at its t = 0 position.
Problem MakeProblem(const Scenario& scenario, const EquilibriumOptions& options) {
  Problem p;
  p.rod = &scenario.rod;
  p.length_m = scenario.rod.length_m;
  p.base_angle_rad = scenario.initial.base_angle_rad;
  p.active = scenario.control.has_value();
  if (p.active) {
    p.mu_tilde_per_m = scenario.control->mu_tilde_per_m;
    p.width_m = options.sharp_indicator ? 0.0 : scenario.control->indicator_width_m;
  }
  if (scenario.target) {
    if (scenario.target->AtInfinity()) {
      p.slope = *scenario.target->at_infinity_slope;
    } else {
      p.target_m = scenario.target->PositionAt(0.0);
    }
  }
  return p;
}

// The chosen s_bar and how it was found.
struct SBarSolution {
  double s_bar_m = 0.0;
  bool converged = false;
  int iterations = 0;
  std::vector<double> roots_m;
  std::string message;
};

// s_bar of an active arm and a point target: the self-consistent root a
// dynamic run from the initial shape reaches (see equilibrium.h).
SBarSolution SolveActiveSBar(const Problem& p, const InitialState& initial, int steps,
                             const EquilibriumOptions& options) {
  // g(s_bar) = argmin_s rho(s; s_bar) - s_bar.
  auto residual = [&](double s_bar) { return ClosestArcLengthOnShot(Shoot(p, steps, s_bar), *p.target_m) - s_bar; };
  // The scan only brackets the roots (their signs are checked on the full
  // shots): a sixteenth of the steps, RK4's error 16^4 times larger, still
  // far below the residual's size away from a root, at a sixteenth of the cost.
  const int scan_steps = std::max(1, steps / 16);
  auto scan_residual = [&](double s_bar) {
    return ClosestArcLengthOnShot(Shoot(p, scan_steps, s_bar), *p.target_m) - s_bar;
  };
  const SBarScan scan =
      ScanSelfConsistentSBar(residual, p.length_m, options.scan_points, options.tolerance_m, scan_residual);
  SBarSolution out;
  for (const SBarRoot& r : scan.roots) out.roots_m.push_back(r.s_bar_m);
  std::ostringstream msg;
  if (scan.roots.empty()) {
    const auto& g = scan.residual_m;
    const auto smallest =
        std::min_element(g.begin(), g.end(), [](double a, double b) { return std::abs(a) < std::abs(b); });
    out.s_bar_m = scan.grid_m[smallest - g.begin()];
    msg << "no self-consistent s_bar found; using the scan point with the smallest |argmin - s_bar|";
  } else {
    // Start of a dynamic run: the closest point of the initial shape.
    Problem initial_shape = p;
    initial_shape.prescribed = &initial;
    const double s0 = ClosestArcLengthOnShot(Shoot(initial_shape, steps, p.length_m), *p.target_m);
    const SBarRoot& chosen = ChooseReachedRoot(scan.roots, s0, residual(s0));
    out.s_bar_m = chosen.s_bar_m;
    out.iterations = chosen.iterations;
    out.converged = true;
    msg << scan.roots.size() << " self-consistent s_bar found; chose the one reached from the initial shape's closest "
        << "point s0 = " << s0 << " m; |argmin - s_bar| = " << std::abs(residual(out.s_bar_m)) << " m";
  }
  out.message = msg.str();
  return out;
}

// s_bar for every kind of problem: none without a target, the tip for a
// target at infinity, the closest point of the straight passive arm, the
// self-consistent root for an active arm.
SBarSolution SolveSBar(const Problem& p, const InitialState& initial, int steps, const EquilibriumOptions& options) {
  if (!p.target_m && !p.slope) return {0.0, true, 0, {}, "passive arm without a target: straight"};
  // The tip is the closest point to a target at infinity.
  if (p.slope) return {p.length_m, true, 0, {p.length_m}, "target at infinity: s_bar = L"};
  if (!p.active) {
    const double s_bar = ClosestArcLengthOnShot(Shoot(p, steps, p.length_m), *p.target_m);
    return {s_bar, true, 0, {s_bar}, "passive arm: straight, s_bar = closest point"};
  }
  return SolveActiveSBar(p, initial, steps, options);
}

// The shape at the N + 1 nodes s_i = i L / N: every k-th fine step of the shot.
void SampleAtNodes(const Shot& shot, int k, int n_elements, EquilibriumSolution* sol) {
  sol->s_m.reserve(n_elements + 1);
  for (int i = 0; i <= n_elements; ++i) {
    const size_t fine = shot.grid_index[static_cast<size_t>(i) * k];
    const State& q = shot.q[fine];
    sol->s_m.push_back(shot.s_m[fine]);
    sol->x_m.push_back(q.x_m);
    sol->y_m.push_back(q.y_m);
    sol->theta_rad.push_back(q.theta_rad);
    sol->kappa_per_m.push_back(shot.KappaLeft(fine));
  }
}

// The Sec. IV-C closed form at the nodes s_m, with the indicator used, and
// its largest deviation from the shot's theta_rad.
EquilibriumSolution::ClosedForm ClosedFormAtInfinity(const Problem& p, double s_bar_m, const std::vector<double>& s_m,
                                                     const std::vector<double>& theta_rad) {
  EquilibriumSolution::ClosedForm closed;
  closed.theta_rad.reserve(s_m.size());
  for (size_t i = 0; i < s_m.size(); ++i) {
    const double th =
        p.active ? TargetAtInfinityTheta(s_m[i], *p.slope, p.mu_tilde_per_m, s_bar_m, p.base_angle_rad, p.width_m)
                 : p.base_angle_rad;
    closed.theta_rad.push_back(th);
    closed.max_error_rad = std::max(closed.max_error_rad, std::abs(th - theta_rad[i]));
  }
  return closed;
}

}  // namespace

double TargetAtInfinityTheta(double s_m, double slope, double mu_tilde_per_m, double s_bar_m, double base_angle_rad,
                             double indicator_width_m) {
  // J(s) = mu_tilde int_0^s chi (eq. 7 divided by EI).
  const double j = mu_tilde_per_m * SmoothIndicatorIntegral(s_m, s_bar_m, std::max(indicator_width_m, 0.0));
  const double phi = std::atan(slope);
  const double psi0 = WrapAngle(phi - base_angle_rad);
  return phi - 2.0 * std::atan(std::tan(0.5 * psi0) * std::exp(-j));
}

void EquilibriumOptions::Check(const OptionsCheck& check) const {
  if (elements.has_value()) check.AtLeast("elements", *elements, 1);
  check.Require(tolerance_m > 0.0 && std::isfinite(tolerance_m), "tolerance_m", tolerance_m, "> 0 and finite")
      .AtLeast("min_integration_steps", min_integration_steps, 1)
      .AtLeast("scan_points", scan_points, 2);
}

SBarScan ScanSelfConsistentSBar(const std::function<double(double)>& residual, double length_m, int scan_points,
                                double tolerance_m, const std::function<double(double)>& scan_residual) {
  const std::function<double(double)>& coarse = scan_residual ? scan_residual : residual;
  SBarScan scan;
  const int m = scan_points;
  scan.grid_m.resize(m);
  scan.residual_m.resize(m);
  for (int i = 0; i < m; ++i) {
    scan.grid_m[i] = (i + 1 == m) ? length_m : length_m * i / (m - 1);
    scan.residual_m[i] = coarse(scan.grid_m[i]);
  }
  const std::vector<double>& grid = scan.grid_m;
  const std::vector<double>& g = scan.residual_m;
  // An argmin jump larger than this is not a root.
  const double continuity_m = std::max(1e-6, 1e3 * tolerance_m);
  if (g[0] <= continuity_m) scan.roots.push_back({0.0, 0});  // the base is the closest point
  for (int i = 0; i + 1 < m; ++i) {
    const bool last = i + 2 == m;
    if (last && g[i + 1] >= -continuity_m) break;  // handled as the tip root below
    if (!(g[i] > 0.0 && g[i + 1] <= 0.0)) continue;
    // The bracket on the residual itself: a coarse scan's sign can differ
    // from it within the coarse error of a grid point; the neighbouring cell
    // then holds the crossing.
    double lo = grid[i], hi = grid[i + 1];
    double g_lo = scan_residual ? residual(lo) : g[i], g_hi = scan_residual ? residual(hi) : g[i + 1];
    if (!(g_lo > 0.0) && i > 0) lo = grid[i - 1], g_lo = residual(lo);
    if (!(g_hi <= 0.0) && i + 2 < m) hi = grid[i + 2], g_hi = residual(hi);
    if (!(g_lo > 0.0 && g_hi <= 0.0)) continue;
    // Illinois regula falsi (superlinear where g is smooth), each step
    // safeguarded by bisection when it does not shrink the bracket enough.
    int it = 0, side = 0;
    double root = 0.5 * (lo + hi);
    while (hi - lo > tolerance_m && it < 200) {
      const double width = hi - lo;
      double x = (g_lo * hi - g_hi * lo) / (g_lo - g_hi);
      if (!(x > lo && x < hi) || it % 4 == 3) x = 0.5 * (lo + hi);
      const double gx = residual(x);
      ++it;
      root = x;
      if (gx > 0.0) {
        lo = x, g_lo = gx;
        if (side == 1) g_hi *= 0.5;
        side = 1;
      } else {
        hi = x, g_hi = gx;
        if (side == -1) g_lo *= 0.5;
        side = -1;
      }
      if (gx == 0.0 || std::abs(gx) < 0.01 * tolerance_m) break;
      if (hi - lo > 0.5 * width) {  // a slow side: bisect once
        const double mid = 0.5 * (lo + hi);
        const double gm = residual(mid);
        ++it;
        root = mid;
        (gm > 0.0 ? lo : hi) = mid;
        (gm > 0.0 ? g_lo : g_hi) = gm;
        side = 0;
      }
    }
    if (hi - lo <= tolerance_m) root = 0.5 * (lo + hi);
    if (std::abs(residual(root)) <= continuity_m) scan.roots.push_back({root, it});
  }
  if (g[m - 1] >= -continuity_m) scan.roots.push_back({length_m, 0});  // out of reach: the tip is closest
  return scan;
}

const SBarRoot& ChooseReachedRoot(const std::vector<SBarRoot>& roots, double s0_m, double g0_m) {
  if (g0_m > 0.0) {
    for (const SBarRoot& r : roots)
      if (r.s_bar_m >= s0_m) return r;
  } else if (g0_m < 0.0) {
    for (auto it = roots.rbegin(); it != roots.rend(); ++it)
      if (it->s_bar_m <= s0_m) return *it;
  }
  const SBarRoot* nearest = &roots.front();
  for (const SBarRoot& r : roots)
    if (std::abs(r.s_bar_m - s0_m) < std::abs(nearest->s_bar_m - s0_m)) nearest = &r;
  return *nearest;
}

EquilibriumSolution SolveEquilibrium(const Scenario& scenario, const EquilibriumOptions& options) {
  options.Check();
  const int n_elements = options.elements.value_or(scenario.rod.elements);
  CheckScenario(scenario, n_elements);
  const Problem p = MakeProblem(scenario, options);
  const int k = (options.min_integration_steps + n_elements - 1) / n_elements;
  const int steps = k * n_elements;

  EquilibriumSolution sol;
  sol.sharp_indicator = !p.active || p.width_m <= 0.0;
  sol.obstacles_ignored = !scenario.obstacles.empty();
  sol.target_moving =
      scenario.target && !scenario.target->AtInfinity() && scenario.target->velocity_m_per_s.squaredNorm() > 0.0;
  sol.integration_steps = steps;
  const SBarSolution s_bar = SolveSBar(p, scenario.initial, steps, options);
  sol.s_bar_m = s_bar.s_bar_m;
  sol.converged = s_bar.converged;
  sol.iterations = s_bar.iterations;
  sol.s_bar_roots_m = s_bar.roots_m;
  sol.message = s_bar.message;
  if (sol.target_moving) sol.message += "; moving target: solved for its t = 0 position";
  if (sol.obstacles_ignored) sol.message += "; obstacles ignored";

  const Shot shot = Shoot(p, steps, sol.s_bar_m);
  SampleAtNodes(shot, k, n_elements, &sol);
  if (p.target_m || p.slope) sol.tip_alignment = p.CosAlpha(shot.q.back());
  if (p.target_m)
    sol.distance_to_target_m = (*p.target_m - Eigen::Vector2d(shot.at_s_bar.x_m, shot.at_s_bar.y_m)).norm();
  if (p.slope) sol.closed_form = ClosedFormAtInfinity(p, sol.s_bar_m, sol.s_m, sol.theta_rad);
  return sol;
}

}  // namespace octoarm::simulation
