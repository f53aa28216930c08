// Tests of the static closed-loop solution (paper eqs. 10-13, Prop. 1). The
// reference numbers are computed here independently of the code under test:
// the paper's closed form written out literally, alpha recomputed from the
// returned x, y, the closest point recomputed on the returned polyline.

#include "simulation/equilibrium.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <vector>

#include "core/error.h"
#include "core/polyline.h"
#include "simulation/control.h"

namespace octoarm::simulation {
namespace {

// The paper's Sec. IV-C formula, literally, with J = mu_tilde min(s, s_bar)
// (sharp indicator, base angle 0, m != 0).
double PaperClosedForm(double s, double m, double mu_tilde, double s_bar) {
  const double q = std::sqrt(1.0 + m * m);
  const double j = mu_tilde * std::min(s, s_bar);
  return 2.0 * std::atan(q / m * std::tanh(0.5 * j + std::atanh(1.0 / q)) - 1.0 / m);
}

Scenario BaseScenario(double mu_tilde) {
  Scenario sc;
  sc.control = ControlParameters{};
  sc.control->mu_tilde_per_m = mu_tilde;
  sc.target = TargetParameters{};
  return sc;
}

Scenario FiniteTarget(double x, double y, double mu_tilde) {
  Scenario sc = BaseScenario(mu_tilde);
  sc.target->position_m = Eigen::Vector2d(x, y);
  return sc;
}

// Signed bearing alpha (eq. 5) at node i, from the returned positions only:
// tangent by second-order differences of x, y (central inside, one-sided
// three-point at the ends).
double AlphaFromPositions(const EquilibriumSolution& sol, size_t i, const Eigen::Vector2d& target) {
  const size_t n = sol.x_m.size();
  auto r = [&](size_t j) { return Eigen::Vector2d(sol.x_m[j], sol.y_m[j]); };
  Eigen::Vector2d t;
  if (i == 0) {
    t = -3.0 * r(0) + 4.0 * r(1) - r(2);
  } else if (i + 1 == n) {
    t = 3.0 * r(n - 1) - 4.0 * r(n - 2) + r(n - 3);
  } else {
    t = r(i + 1) - r(i - 1);
  }
  t.normalize();
  const Eigen::Vector2d rho = target - r(i);
  return std::atan2(t.x() * rho.y() - t.y() * rho.x(), t.dot(rho));
}

// Closest arc length on the returned polyline (projection on each segment).
double PolylineClosest(const EquilibriumSolution& sol, const Eigen::Vector2d& target) {
  std::vector<Eigen::Vector2d> points;
  for (size_t i = 0; i < sol.x_m.size(); ++i) points.emplace_back(sol.x_m[i], sol.y_m[i]);
  const PolylineProjection nearest = ProjectOntoPolyline(target, points);
  const size_t i = static_cast<size_t>(nearest.segment);
  return sol.s_m[i] + nearest.fraction * (sol.s_m[i + 1] - sol.s_m[i]);
}

// The indicator the equilibrium shares with the dynamics (control.h): the
// quintic smootherstep written out here, and its integral against a
// composite Simpson rule.
TEST(SmoothIndicator, FallsFromOneToZeroOverItsWidthAndIntegratesExactly) {
  EXPECT_DOUBLE_EQ(SmoothIndicator(0.1, 0.1, 0.01), 0.5);
  EXPECT_EQ(SmoothIndicator(0.095, 0.1, 0.01), 1.0);
  EXPECT_NEAR(SmoothIndicator(0.105, 0.1, 0.01), 0.0, 1e-15);
  EXPECT_EQ(SmoothIndicator(0.10501, 0.1, 0.01), 0.0);  // exactly passive beyond s_bar + w/2
  EXPECT_GE(SmoothIndicator(0.105, 0.1, 0.01), 0.0);
  // x = 0.75: 1 - (10 x^3 - 15 x^4 + 6 x^5) = 0.103515625.
  EXPECT_NEAR(SmoothIndicator(0.1025, 0.1, 0.01), 0.103515625, 1e-14);
  EXPECT_EQ(SmoothIndicator(0.0999999, 0.1, 0.0), 1.0);
  EXPECT_EQ(SmoothIndicator(0.1000001, 0.1, 0.0), 0.0);
  for (double w : {0.0, 0.01, 0.04}) {
    for (double s_bar : {0.003, 0.1, 0.2}) {
      for (double s : {0.0, 0.05, 0.098, 0.1, 0.103, 0.2}) {
        const int n = 20000;  // even
        double simpson = 0.0;
        for (int i = 0; i <= n; ++i) {
          const double wgt = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
          simpson += wgt * SmoothIndicator(s * i / n, s_bar, w);
        }
        simpson *= s / n / 3.0;
        // The sharp step's jump costs Simpson O(h).
        EXPECT_NEAR(SmoothIndicatorIntegral(s, s_bar, w), simpson, w == 0.0 ? 2.0 * s / n : 1e-12)
            << "w " << w << " s_bar " << s_bar << " s " << s;
      }
    }
  }
}

// The closed form solves theta_s = mu_tilde chi (m cos theta - sin theta)/sqrt(1+m^2)
// (finite differences) and equals the paper's formula for base angle 0.
TEST(TargetAtInfinityTheta, SatisfiesOdeAndMatchesPaperFormula) {
  const double ds = 1e-6;
  for (double m : {0.5, 1.0, 2.0, -1.5, 0.0}) {
    for (double mu : {10.0, 30.0}) {
      for (double width : {0.0, 0.01}) {
        {
          for (double base : {0.0, 0.3}) {
            const double s_bar = 0.15;
            for (double s = 0.0025; s < 0.2; s += 0.005) {
              if (width == 0.0 && std::abs(s - s_bar) < 2 * ds) continue;
              const double th = TargetAtInfinityTheta(s, m, mu, s_bar, base, width);
              const double dth = (TargetAtInfinityTheta(s + ds, m, mu, s_bar, base, width) -
                                  TargetAtInfinityTheta(s - ds, m, mu, s_bar, base, width)) /
                                 (2 * ds);
              double chi;
              if (width == 0.0) {
                chi = s <= s_bar ? 1.0 : 0.0;
              } else {
                const double x = std::clamp((s - s_bar) / width + 0.5, 0.0, 1.0);
                chi = 1.0 - (10 * std::pow(x, 3) - 15 * std::pow(x, 4) + 6 * std::pow(x, 5));
              }
              const double rhs = mu * chi * (m * std::cos(th) - std::sin(th)) / std::sqrt(1.0 + m * m);
              EXPECT_NEAR(dth, rhs, 1e-6) << "m " << m << " mu " << mu << " w " << width << " s " << s;
              if (width == 0.0 && base == 0.0 && m != 0.0) {
                EXPECT_NEAR(th, PaperClosedForm(s, m, mu, s_bar), 1e-12);
              }
            }
            EXPECT_NEAR(TargetAtInfinityTheta(0.0, m, mu, s_bar, base, width), base, 1e-14);
          }
        }
      }
    }
  }
}

// The equilibrium theta(s) matches the closed form to 1e-3 rad (sharp indicator).
TEST(SolveEquilibrium, TargetAtInfinityMatchesClosedForm) {
  double worst = 0.0;
  for (double m : {0.5, 1.0, 2.0, -1.0}) {
    for (double mu : {10.0, 30.0}) {
      Scenario sc = BaseScenario(mu);
      sc.target->at_infinity_slope = m;
      EquilibriumOptions opt;
      opt.sharp_indicator = true;
      const EquilibriumSolution sol = SolveEquilibrium(sc, opt);
      ASSERT_TRUE(sol.converged);
      ASSERT_TRUE(sol.closed_form.has_value());
      EXPECT_FALSE(sol.distance_to_target_m.has_value());
      EXPECT_DOUBLE_EQ(sol.s_bar_m, 0.2);
      ASSERT_EQ(sol.theta_rad.size(), 101u);
      double err = 0.0;
      for (size_t i = 0; i < sol.s_m.size(); ++i)
        err = std::max(err, std::abs(sol.theta_rad[i] - PaperClosedForm(sol.s_m[i], m, mu, 0.2)));
      EXPECT_LT(err, 1e-3) << "m " << m << " mu " << mu;
      EXPECT_LT(sol.closed_form->max_error_rad, 1e-3);
      // Tip alignment cos(alpha(L)) = cos(atan(m) - theta(L)).
      EXPECT_NEAR(sol.tip_alignment.value(), std::cos(std::atan(m) - PaperClosedForm(0.2, m, mu, 0.2)), 1e-6);
      worst = std::max(worst, err);
    }
  }
  std::printf("target at infinity: max |theta - closed form| = %.3e rad\n", worst);
}

// Smooth indicators at infinity: the reported closed form (exact integral of
// the indicator) still matches; checked here also against the ODE residual.
TEST(SolveEquilibrium, TargetAtInfinityWithSmoothIndicatorMatchesItsClosedForm) {
  {
    Scenario sc = BaseScenario(30.0);
    sc.target->at_infinity_slope = 1.0;
    const EquilibriumSolution sol = SolveEquilibrium(sc);
    ASSERT_TRUE(sol.closed_form.has_value());
    ASSERT_EQ(sol.closed_form->theta_rad.size(), sol.theta_rad.size());
    EXPECT_LT(sol.closed_form->max_error_rad, 1e-6);
    EXPECT_FALSE(sol.sharp_indicator);
    // Near the tip (s_bar = L) the indicator is about 1/2: kappa(L) = 15 sin(alpha(L)).
    EXPECT_NEAR(sol.kappa_per_m.back(),
                15.0 * (std::cos(sol.theta_rad.back()) - std::sin(sol.theta_rad.back())) / std::sqrt(2.0), 1e-9);
  }
}

// The smooth indicator (the default width) against the sharp one: the width moves
// the effective end of the active part by O(w^2) only (the smootherstep is
// symmetric about s_bar), so the two equilibria are close; printed for
// docs/simulation.md.
TEST(SolveEquilibrium, SmoothIndicatorIsCloseToSharp) {
  const Scenario sc = FiniteTarget(0.1, 0.1, 30.0);
  EquilibriumOptions sharp_opt;
  sharp_opt.sharp_indicator = true;
  const EquilibriumSolution a = SolveEquilibrium(sc, sharp_opt), b = SolveEquilibrium(sc);
  EXPECT_TRUE(a.sharp_indicator);
  EXPECT_FALSE(b.sharp_indicator);
  double diff = 0.0;
  for (size_t i = 0; i < a.s_m.size(); ++i) diff = std::max(diff, std::hypot(a.x_m[i] - b.x_m[i], a.y_m[i] - b.y_m[i]));
  std::printf(
      "target (0.1, 0.1), mu 30: sharp s_bar %.5f |rho| %.3e; smootherstep w %g s_bar %.5f |rho| %.3e; "
      "max position difference %.3e m\n",
      a.s_bar_m, a.distance_to_target_m.value(), sc.control->indicator_width_m, b.s_bar_m,
      b.distance_to_target_m.value(), diff);
  EXPECT_LT(diff, 5e-3);
}

// Prop. 1(i): target in reach; |rho(s_bar)| decreases as mu_tilde grows, and
// kappa = mu_tilde sin(alpha) on the active part, zero beyond (sharp indicator).
TEST(SolveEquilibrium, Prop1InReachDistanceDecreasesWithGain) {
  const Eigen::Vector2d target(0.1, 0.1);
  double previous = std::numeric_limits<double>::infinity();
  std::printf("mu_tilde [1/m]   s_bar [m]   |rho(s_bar)| sharp [m]   smooth (default width) [m]\n");
  for (double mu : {10.0, 20.0, 40.0, 80.0, 160.0}) {
    Scenario sc = FiniteTarget(target.x(), target.y(), mu);
    EquilibriumOptions opt;
    opt.sharp_indicator = true;
    opt.elements = 400;
    const EquilibriumSolution sol = SolveEquilibrium(sc, opt);
    const EquilibriumSolution smooth = SolveEquilibrium(sc);
    ASSERT_TRUE(sol.converged) << sol.message;
    ASSERT_TRUE(sol.distance_to_target_m.has_value());
    const double distance = *sol.distance_to_target_m;
    std::printf("%8.0f   %10.5f   %.3e   %.3e\n", mu, sol.s_bar_m, distance, smooth.distance_to_target_m.value());
    EXPECT_LT(distance, previous) << "mu " << mu;
    previous = distance;
    EXPECT_LT(sol.s_bar_m, 0.2);
    // Independent distance: the node nearest to s_bar bounds it from above.
    double node_min = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < sol.x_m.size(); ++i)
      node_min = std::min(node_min, (target - Eigen::Vector2d(sol.x_m[i], sol.y_m[i])).norm());
    EXPECT_LE(distance, node_min + 1e-12);
    // kappa = mu sin(alpha) with alpha from positions (2nd-order differences:
    // error ~ h^2 kappa^2 / 6 relative, and larger where rho ~ h near the target).
    const double h = 0.2 / 400;
    for (size_t i = 1; i + 1 < sol.s_m.size(); ++i) {
      const double s = sol.s_m[i];
      const double rho = (target - Eigen::Vector2d(sol.x_m[i], sol.y_m[i])).norm();
      if (rho < 20 * h) continue;
      if (s < sol.s_bar_m - h) {
        EXPECT_NEAR(sol.kappa_per_m[i], mu * std::sin(AlphaFromPositions(sol, i, target)), 2e-3 * mu + 1e-3)
            << "mu " << mu << " s " << s;
      } else if (s > sol.s_bar_m + h) {
        EXPECT_EQ(sol.kappa_per_m[i], 0.0);
        // Passive part straight.
        EXPECT_NEAR(sol.theta_rad[i], sol.theta_rad.back(), 1e-12);
      }
    }
  }
  EXPECT_LT(previous, 1e-3);  // 160 /m: within a millimetre
}

// Prop. 1(ii): out of reach (|r*| = 0.2236 > L = 0.2): s_bar = L and the
// tip points at the target as mu_tilde grows.
TEST(SolveEquilibrium, Prop1OutOfReachPointsAtTarget) {
  const Eigen::Vector2d target(0.2, 0.1);
  double previous = -2.0;
  std::printf("mu_tilde [1/m]   cos(alpha(L))\n");
  for (double mu : {5.0, 10.0, 20.0, 40.0}) {
    EquilibriumOptions opt;
    opt.elements = 400;
    const EquilibriumSolution sol = SolveEquilibrium(FiniteTarget(target.x(), target.y(), mu), opt);
    ASSERT_TRUE(sol.converged);
    EXPECT_DOUBLE_EQ(sol.s_bar_m, 0.2);
    // cos(alpha(L)) from the last segment's direction and the tip position.
    const size_t n = sol.x_m.size();
    const double c = std::cos(AlphaFromPositions(sol, n - 1, target));
    std::printf("%8.0f   %.6f\n", mu, c);
    EXPECT_NEAR(sol.tip_alignment.value(), c, 1e-4);
    EXPECT_GT(c, previous);
    previous = c;
    if (mu >= 20.0) {
      EXPECT_GE(c, 0.99);
    }
    EXPECT_NEAR(sol.distance_to_target_m.value(), (target - Eigen::Vector2d(sol.x_m.back(), sol.y_m.back())).norm(),
                1e-12);
  }
}

// s_bar is the closest point of the returned shape (polyline projection,
// independent of the solver's Hermite refinement). A chord's direction is
// off the tangent by up to h kappa / 2, which moves the foot of the
// perpendicular from a target at distance rho by about rho h kappa / 2:
// asserted within rho h max|kappa| + 1e-7 m, at N = 400 (h = 0.5 mm).
TEST(SolveEquilibrium, SBarIsSelfConsistent) {
  for (const Eigen::Vector2d& target : {Eigen::Vector2d(0.1, 0.1), Eigen::Vector2d(0.05, 0.12),
                                        Eigen::Vector2d(0.15, -0.05), Eigen::Vector2d(0.2, 0.1)}) {
    for (double mu : {10.0, 30.0}) {
      for (bool sharp : {false, true}) {
        EquilibriumOptions opt;
        opt.elements = 400;
        opt.sharp_indicator = sharp;
        const EquilibriumSolution sol = SolveEquilibrium(FiniteTarget(target.x(), target.y(), mu), opt);
        ASSERT_TRUE(sol.converged) << target.transpose() << " mu " << mu << " sharp " << sharp << ": " << sol.message;
        double kappa_max = 0.0;
        for (double k : sol.kappa_per_m) kappa_max = std::max(kappa_max, std::abs(k));
        const double bound = sol.distance_to_target_m.value() * 0.2 / 400 * kappa_max + 1e-7;
        EXPECT_NEAR(PolylineClosest(sol, target), sol.s_bar_m, bound)
            << target.transpose() << " mu " << mu << " sharp " << sharp << ": " << sol.message;
      }
    }
  }
}

// A target on the straight arm's axis: sin(alpha) = 0 everywhere, the arm
// stays straight, s_bar = 0.1, distance 0.
TEST(SolveEquilibrium, TargetOnAxisKeepsArmStraight) {
  const EquilibriumSolution sol = SolveEquilibrium(FiniteTarget(0.1, 0.0, 30.0));
  ASSERT_TRUE(sol.converged);
  EXPECT_NEAR(sol.s_bar_m, 0.1, 1e-9);
  EXPECT_NEAR(sol.distance_to_target_m.value(), 0.0, 1e-9);
  for (size_t i = 0; i < sol.s_m.size(); ++i) {
    EXPECT_NEAR(sol.y_m[i], 0.0, 1e-12);
    EXPECT_NEAR(sol.x_m[i], sol.s_m[i], 1e-12);
    EXPECT_NEAR(sol.kappa_per_m[i], 0.0, 1e-9);
  }
}

// The output at N = 50 and N = 200 agrees at the common nodes (same fine
// grid of >= 4000 RK4 steps), and refining the fine grid converges at RK4's
// 4th order: the observed order is asserted >= 3.5.
TEST(SolveEquilibrium, OutputResolutionsAgreeAndTheFineGridConvergesAtFourthOrder) {
  const Scenario sc = FiniteTarget(0.1, 0.1, 30.0);
  EquilibriumOptions o50, o200;
  o50.elements = 50;
  o200.elements = 200;
  const EquilibriumSolution a = SolveEquilibrium(sc, o50), b = SolveEquilibrium(sc, o200);
  double diff = 0.0;
  for (size_t i = 0; i < a.s_m.size(); ++i)
    diff = std::max(diff, std::hypot(a.x_m[i] - b.x_m[4 * i], a.y_m[i] - b.y_m[4 * i]));
  std::printf("N=50 vs N=200: max position difference %.3e m, s_bar %.12f vs %.12f\n", diff, a.s_bar_m, b.s_bar_m);
  EXPECT_LT(diff, 1e-8);
  EXPECT_NEAR(a.s_bar_m, b.s_bar_m, 1e-8);

  // Internal refinement: tip position error vs a 16000-step reference.
  EquilibriumOptions ref_opt;
  ref_opt.elements = 50;
  ref_opt.min_integration_steps = 16000;
  const EquilibriumSolution ref = SolveEquilibrium(sc, ref_opt);
  double errs[2];
  int idx = 0;
  for (int steps : {200, 400}) {
    EquilibriumOptions opt;
    opt.elements = 50;
    opt.min_integration_steps = steps;
    const EquilibriumSolution s = SolveEquilibrium(sc, opt);
    errs[idx++] = std::hypot(s.x_m.back() - ref.x_m.back(), s.y_m.back() - ref.y_m.back());
  }
  const double order = std::log2(errs[0] / errs[1]);
  std::printf("fine grid 200 -> 400 steps: tip error %.3e -> %.3e m, observed order %.2f\n", errs[0], errs[1], order);
  EXPECT_GE(order, 3.5);
}

TEST(SolveEquilibrium, PassiveArmIsStraightMovingTargetAndObstaclesAreReported) {
  Scenario passive = FiniteTarget(0.1, 0.1, 30.0);
  passive.control.reset();
  passive.initial.base_angle_rad = 0.2;
  const EquilibriumSolution p = SolveEquilibrium(passive);
  ASSERT_TRUE(p.converged);
  for (size_t i = 0; i < p.s_m.size(); ++i) {
    EXPECT_NEAR(p.theta_rad[i], 0.2, 1e-15);
    EXPECT_NEAR(p.x_m[i], p.s_m[i] * std::cos(0.2), 1e-12);
  }
  // Closest point of the straight arm: the projection of the target on it.
  EXPECT_NEAR(p.s_bar_m, 0.1 * std::cos(0.2) + 0.1 * std::sin(0.2), 1e-9);

  Scenario moving = FiniteTarget(0.1, 0.1, 30.0);
  moving.target->velocity_m_per_s = Eigen::Vector2d(-0.2, 0.0);
  moving.obstacles.push_back({Eigen::Vector2d(0.05, 0.02), 0.01});
  const EquilibriumSolution m = SolveEquilibrium(moving);
  const EquilibriumSolution still = SolveEquilibrium(FiniteTarget(0.1, 0.1, 30.0));
  EXPECT_TRUE(m.target_moving);
  EXPECT_TRUE(m.obstacles_ignored);
  EXPECT_FALSE(still.obstacles_ignored);
  EXPECT_DOUBLE_EQ(m.s_bar_m, still.s_bar_m);
}

// The root scan on residuals written out here: only downward sign changes
// are roots, refined to the tolerance; a jump is not a root; the base and
// the tip are roots when they are the closest point.
TEST(ScanSelfConsistentSBar, FindsDownwardCrossingsAndTheEnds) {
  const double tol = 1e-10;
  // One crossing at 0.1 m.
  SBarScan scan = ScanSelfConsistentSBar([](double s) { return 0.1 - s; }, 0.2, 201, tol);
  ASSERT_EQ(scan.grid_m.size(), 201u);
  EXPECT_EQ(scan.grid_m.back(), 0.2);
  ASSERT_EQ(scan.roots.size(), 1u);
  EXPECT_NEAR(scan.roots[0].s_bar_m, 0.1, 1e-9);  // a grid point: bisected all the same
  EXPECT_GT(scan.roots[0].iterations, 0);
  // Crossing between grid points: bisected to the tolerance.
  scan = ScanSelfConsistentSBar([](double s) { return 0.1234567 - s; }, 0.2, 11, tol);
  ASSERT_EQ(scan.roots.size(), 1u);
  EXPECT_NEAR(scan.roots[0].s_bar_m, 0.1234567, tol);
  // Downward crossings at 0.025 and 0.125 m are roots, the upward ones at
  // 0.075 and 0.175 m are not; g(L) > 0: the tip too.
  scan =
      ScanSelfConsistentSBar([](double s) { return 0.01 * std::cos(2.0 * std::numbers::pi * s / 0.1); }, 0.2, 201, tol);
  ASSERT_EQ(scan.roots.size(), 3u);
  EXPECT_NEAR(scan.roots[0].s_bar_m, 0.025, 1e-9);
  EXPECT_NEAR(scan.roots[1].s_bar_m, 0.125, 1e-9);
  EXPECT_EQ(scan.roots[2].s_bar_m, 0.2);
  EXPECT_EQ(scan.roots[2].iterations, 0);
  // argmin beyond s_bar everywhere (out of reach): only the tip.
  scan = ScanSelfConsistentSBar([](double s) { return 0.3 - s; }, 0.2, 201, tol);
  ASSERT_EQ(scan.roots.size(), 1u);
  EXPECT_EQ(scan.roots[0].s_bar_m, 0.2);
  // argmin at the base: only the base.
  scan = ScanSelfConsistentSBar([](double s) { return -s; }, 0.2, 201, tol);
  ASSERT_EQ(scan.roots.size(), 1u);
  EXPECT_EQ(scan.roots[0].s_bar_m, 0.0);
  // The argmin jumps between two local minima across 0.1 m: a sign change
  // that is not a root.
  scan = ScanSelfConsistentSBar([](double s) { return s < 0.1 ? 0.05 : -0.05; }, 0.2, 201, tol);
  EXPECT_TRUE(scan.roots.empty());
  EXPECT_EQ(scan.residual_m.front(), 0.05);
}

// A cheaper scan residual only brackets: a root whose coarse sign is wrong
// at the grid point next to it (an error of 1e-9 m there) is found all the
// same, on the residual itself, as are roots far from grid points, in few
// evaluations of the residual.
TEST(ScanSelfConsistentSBar, ACoarseScanFindsTheRootsOfTheResidual) {
  const double tol = 1e-10, root = 0.1 + 5e-10;  // 0.1 m is a grid point of the 201-point scan.
  int evaluations = 0;
  auto residual = [&](double s) {
    ++evaluations;
    return root - s;
  };
  auto coarse = [&](double s) { return root - s - 1e-9; };  // says the root lies below 0.1 m.
  SBarScan scan = ScanSelfConsistentSBar(residual, 0.2, 201, tol, coarse);
  ASSERT_EQ(scan.roots.size(), 1u);
  EXPECT_NEAR(scan.roots[0].s_bar_m, root, tol);
  evaluations = 0;
  auto curved = [&](double s) {
    ++evaluations;
    return 0.01 * std::cos(2.0 * std::numbers::pi * s / 0.1);
  };
  scan = ScanSelfConsistentSBar(curved, 0.2, 201, tol,
                                [](double s) { return 0.01 * std::cos(2.0 * std::numbers::pi * s / 0.1) + 1e-9; });
  ASSERT_EQ(scan.roots.size(), 3u);
  EXPECT_NEAR(scan.roots[0].s_bar_m, 0.025, tol);
  EXPECT_NEAR(scan.roots[1].s_bar_m, 0.125, tol);
  EXPECT_LT(evaluations, 30) << "two roots refined superlinearly, not by 24 bisections each";
}

TEST(ChooseReachedRoot, FirstRootTowardTheResidualsSignElseTheNearest) {
  const std::vector<SBarRoot> roots = {{0.025, 30}, {0.125, 31}, {0.2, 0}};
  // g0 > 0: s_bar grows from s0 to the next root.
  EXPECT_EQ(ChooseReachedRoot(roots, 0.05, 0.01).s_bar_m, 0.125);
  EXPECT_EQ(ChooseReachedRoot(roots, 0.125, 0.01).s_bar_m, 0.125);
  // g0 < 0: s_bar shrinks to the previous root.
  EXPECT_EQ(ChooseReachedRoot(roots, 0.05, -0.01).s_bar_m, 0.025);
  EXPECT_EQ(ChooseReachedRoot(roots, 0.15, -0.01).iterations, 31);
  // Nothing that way, or g0 = 0: the nearest root.
  EXPECT_EQ(ChooseReachedRoot(roots, 0.01, -0.01).s_bar_m, 0.025);
  EXPECT_EQ(ChooseReachedRoot(roots, 0.09, 0.0).s_bar_m, 0.125);
  EXPECT_EQ(ChooseReachedRoot({{0.025, 30}, {0.125, 31}}, 0.19, 0.01).s_bar_m, 0.125);
}

TEST(EquilibriumOptions, BadFieldThrowsInputErrorNamingIt) {
  EXPECT_NO_THROW(EquilibriumOptions{}.Check());
  EquilibriumOptions bad;
  bad.scan_points = 1;
  try {
    bad.Check();
    ADD_FAILURE() << "scan_points = 1 accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "equilibrium options: scan_points: must be >= 2, got 1");
  }
  EquilibriumOptions infinite;
  infinite.tolerance_m = std::numeric_limits<double>::infinity();
  EXPECT_THROW(infinite.Check(), InputError);
  EXPECT_THROW(SolveEquilibrium(FiniteTarget(0.1, 0.1, 30), bad), InputError);
}

}  // namespace
}  // namespace octoarm::simulation
