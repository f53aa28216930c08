// The dynamic simulation settles onto the static closed
// loop computed directly by SolveEquilibrium (eqs. 10-11), with the same
// indicator (control.h's SmoothIndicator) and width, and Prop. 1 holds
// dynamically. Everything compared is recomputed here from the two solvers'
// node positions: the position error node by node, the distance to the
// target as the closest point of the output polyline.
//
// Gains: with the default inertia_scaled damping the loop settles for
// mu_tilde <= 20-30 and ends in a ~1 Hz limit cycle from about 35 on
// (docs/simulation.md, stability); the in-reach runs use gains that settle.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "core/polyline.h"
#include "simulation/equilibrium.h"
#include "simulation/simulation.h"
#include "simulation/testing_cases.h"

namespace octoarm::simulation {
namespace {

Eigen::Vector2d Node(const ArmFrame& f, size_t i) { return {f.x_m[i], f.y_m[i]}; }

// Distance from p to the polyline through (x, y).
double DistanceToPolyline(const std::vector<double>& x, const std::vector<double>& y, const Eigen::Vector2d& p) {
  std::vector<Eigen::Vector2d> points;
  for (size_t i = 0; i < x.size(); ++i) points.emplace_back(x[i], y[i]);
  return ProjectOntoPolyline(p, points).distance;
}

struct Comparison {
  double active_error_m = 0.0;  // max node distance over s <= s_bar
  double whole_error_m = 0.0;   // max node distance over the whole arm
  double max_speed_m_per_s = 0.0;
  double distance_dynamic_m = 0.0, distance_static_m = 0.0;
};

// Runs `s` for `duration_s` and compares its last frame with the equilibrium.
Comparison SettleAndCompare(const char* label, Scenario s, double duration_s, EquilibriumSolution* eq_out = nullptr) {
  s.time.duration_s = duration_s;
  s.time.output_interval_s = 0.5;
  const SimulationResult r = Simulate(s);
  EXPECT_FALSE(r.summary.diverged) << r.summary.divergence_reason;
  const EquilibriumSolution eq = SolveEquilibrium(s);
  EXPECT_TRUE(eq.converged) << eq.message;
  const ArmFrame& last = r.trajectory.frames.back();
  EXPECT_EQ(last.x_m.size(), eq.x_m.size());
  Comparison c;
  for (size_t i = 0; i < eq.x_m.size(); ++i) {
    const double e = (Node(last, i) - Eigen::Vector2d(eq.x_m[i], eq.y_m[i])).norm();
    c.whole_error_m = std::max(c.whole_error_m, e);
    if (eq.s_m[i] <= eq.s_bar_m) c.active_error_m = std::max(c.active_error_m, e);
    c.max_speed_m_per_s = std::max(c.max_speed_m_per_s, std::hypot(last.vx_m_per_s[i], last.vy_m_per_s[i]));
  }
  const Eigen::Vector2d target = s.target->position_m;
  c.distance_dynamic_m = DistanceToPolyline(last.x_m, last.y_m, target);
  c.distance_static_m = DistanceToPolyline(eq.x_m, eq.y_m, target);
  std::printf(
      "%-40s t = %4.0f s: s_bar dyn %.4f / eq %.4f m, error active %.3f mm, whole %.3f mm, "
      "|rho| dyn %.3f / eq %.3f mm, max speed %.2e m/s, %ld steps, %.2f s wall\n",
      label, last.t_s, last.s_bar_m, eq.s_bar_m, 1e3 * c.active_error_m, 1e3 * c.whole_error_m,
      1e3 * c.distance_dynamic_m, 1e3 * c.distance_static_m, c.max_speed_m_per_s, r.summary.steps,
      r.summary.wall_seconds);
  if (eq_out != nullptr) *eq_out = eq;
  return c;
}

// Target (0.1, 0.1) in reach, straight start. The active part settles within
// seconds; the passive distal part (s > s_bar) relaxes more slowly (at
// mu_tilde 30, 0.36 mm off at 10 s against 0.05 mm for the active part), so
// the arm is compared at two times. mu_tilde 30 keeps a 0.1 mm, 1 Hz residual
// oscillation (marginal, docs/simulation.md) and is still within 0.5 mm.
TEST(Settling, InReachSettlesOntoTheEquilibrium) {
  for (double mu : {20.0, 30.0}) {
    char label[64];
    std::snprintf(label, sizeof label, "in reach (0.1, 0.1), mu_tilde %.0f", mu);
    const Comparison early = SettleAndCompare(label, testing::BendFormationWithGain(mu), 10.0);
    EXPECT_LT(early.active_error_m, 5e-4) << "mu " << mu;
    const Comparison late = SettleAndCompare(label, testing::BendFormationWithGain(mu), 40.0);
    EXPECT_LT(late.active_error_m, 5e-4) << "mu " << mu;
    EXPECT_LT(late.whole_error_m, 5e-4) << "mu " << mu;
    EXPECT_NEAR(late.distance_dynamic_m, late.distance_static_m, 5e-4) << "mu " << mu;
  }
}

// Target (0.2, 0.1) out of reach (|r*| = 0.224 m > L): from the initial
// hairpin the bend propagates out and the arm straightens toward the target,
// s_bar = L, the whole arm active (Prop. 1(ii)).
TEST(Settling, OutOfReachSettlesOntoTheEquilibrium) {
  for (double mu : {20.0, 40.0}) {
    Scenario s = testing::BendPropagation();
    s.control->mu_tilde_per_m = mu;
    char label[64];
    std::snprintf(label, sizeof label, "out of reach (0.2, 0.1), mu_tilde %.0f", mu);
    EquilibriumSolution eq;
    const Comparison c = SettleAndCompare(label, s, 20.0, &eq);
    EXPECT_DOUBLE_EQ(eq.s_bar_m, s.rod.length_m);
    EXPECT_LT(c.active_error_m, 5e-4) << "mu " << mu;
    EXPECT_LT(c.whole_error_m, 5e-4) << "mu " << mu;
  }
}

// Prop. 1(i) dynamically: the settled |rho(s_bar)| decreases as mu_tilde
// grows, for gains where the run settles (below the limit cycle; at 30 a
// 0.1 mm, 1 Hz residual remains, checked above against the equilibrium).
TEST(Settling, Prop1DistanceDecreasesWithGain) {
  double previous = std::numeric_limits<double>::infinity();
  for (double mu : {5.0, 10.0, 15.0, 20.0, 25.0}) {
    char label[64];
    std::snprintf(label, sizeof label, "Prop. 1, mu_tilde %.0f", mu);
    const Comparison c = SettleAndCompare(label, testing::BendFormationWithGain(mu), 30.0);
    EXPECT_LT(c.max_speed_m_per_s, 1e-5) << "mu " << mu << " did not settle";
    EXPECT_NEAR(c.distance_dynamic_m, c.distance_static_m, 1e-4) << "mu " << mu;
    EXPECT_LT(c.distance_dynamic_m, previous) << "mu " << mu;
    previous = c.distance_dynamic_m;
  }
}

}  // namespace
}  // namespace octoarm::simulation
