// Linear stability (stability.h): the passive uniform cantilever against the
// Euler-Bernoulli beam's modes, the closed loop against the dynamic runs of
// docs/simulation.md, the dynamic check against the eigenvalues, refusals.
#include "simulation/stability.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include "core/error.h"
#include "simulation/equilibrium.h"
#include "simulation/testing_cases.h"

namespace octoarm::simulation {
namespace {

// A uniform passive cantilever in vacuum (no fluid, no control), radius 2 mm.
Scenario UniformCantilever(double damping) {
  Scenario s;
  s.name = "uniform_cantilever";
  s.rod.base_radius_m = s.rod.tip_radius_m = 0.002;
  s.rod.damping = damping;
  s.rod.damping_model = DampingModel::kPaper;
  s.rod.elements = 100;
  s.control.reset();
  s.fluid.reset();
  s.target.reset();
  return s;
}

// Cantilever roots beta_k L of cos(x) cosh(x) = -1.
constexpr double kBetaL[] = {1.8751040687, 4.6940911330, 7.8547574382};

// The clamped-free mode w_k(x) and its slope w_k'(x), x in [0, L].
struct BeamMode {
  double beta = 0.0, sigma = 0.0;
  BeamMode(int k, double length_m) : beta(kBetaL[k] / length_m) {
    const double bl = kBetaL[k];
    sigma = (std::cosh(bl) + std::cos(bl)) / (std::sinh(bl) + std::sin(bl));
  }
  double W(double x) const {
    const double b = beta * x;
    return std::cosh(b) - std::cos(b) - sigma * (std::sinh(b) - std::sin(b));
  }
  double Slope(double x) const {
    const double b = beta * x;
    return beta * (std::sinh(b) + std::sin(b) - sigma * (std::cosh(b) - std::cos(b)));
  }
};

double Integrate(const std::function<double(double)>& f, double length_m) {
  const int m = 2000;  // Simpson.
  const double h = length_m / m;
  double sum = f(0) + f(length_m);
  for (int i = 1; i < m; ++i) sum += (i % 2 ? 4 : 2) * f(i * h);
  return sum * h / 3;
}

// The modes with Im > 0, lowest frequency first.
std::vector<StabilityMode> Oscillatory(const StabilityAnalysis& a) {
  std::vector<StabilityMode> modes;
  for (const StabilityMode& m : a.modes)
    if (m.eigenvalue.imag() > 0) modes.push_back(m);
  std::sort(modes.begin(), modes.end(),
            [](const StabilityMode& x, const StabilityMode& y) { return x.eigenvalue.imag() < y.eigenvalue.imag(); });
  return modes;
}

Scenario BendFormationWith(DampingModel model, double damping, double mu_tilde) {
  Scenario s = testing::BendFormationWithGain(mu_tilde);
  s.rod.damping_model = model;
  s.rod.damping = damping;
  return s;
}

// Undamped, the discrete cantilever's lowest three pairs lie on the axis at
// the Euler-Bernoulli frequencies (beta_k L)^2 sqrt(EI / (rho A L^4)), and
// their element angles are the slopes w_k' of the beam modes.
TEST(Stability, UndampedUniformCantileverHasTheBeamModes) {
  const Scenario s = UniformCantilever(0.0);
  StabilityOptions options;
  options.reported_modes = 1000;
  const StabilityAnalysis a = AnalyseStability(s, options);
  ASSERT_TRUE(a.converged) << a.message;
  EXPECT_LT(a.equilibrium_angles_rad.cwiseAbs().maxCoeff(), 1e-12);  // straight.
  const std::vector<StabilityMode> modes = Oscillatory(a);
  ASSERT_GE(modes.size(), 3u);
  const double length = s.rod.length_m, area = s.rod.AreaAt(0), stiffness = s.rod.BendingStiffnessAt(0);
  const double h = length / s.rod.elements;
  for (int k = 0; k < 3; ++k) {
    const BeamMode beam(k, length);
    const double omega = beam.beta * beam.beta * std::sqrt(stiffness / (s.rod.density_kg_per_m3 * area));
    EXPECT_NEAR(modes[k].eigenvalue.imag(), omega, 2e-3 * omega) << "mode " << k + 1;
    EXPECT_LT(std::abs(modes[k].eigenvalue.real()), 1e-6 * omega) << "mode " << k + 1;
    // Element angles against w_k' at the element centres, up to scale.
    Eigen::VectorXd slope(s.rod.elements);
    for (int j = 0; j < s.rod.elements; ++j) slope[j] = beam.Slope((j + 0.5) * h);
    const Eigen::VectorXd shape = modes[k].theta.real();
    const double correlation = std::abs(shape.dot(slope)) / (shape.norm() * slope.norm());
    EXPECT_GT(correlation, 0.9999) << "mode " << k + 1;
    EXPECT_LT(modes[k].theta.imag().cwiseAbs().maxCoeff(), 1e-6) << "a standing mode";
  }
}

// With light linear damping zeta per unit length on both the translation and
// the rotation (eq. 2, uniform arm), each mode decays at the modal rate
//   sigma_k = zeta (int w_k^2 + int w_k'^2) / (2 rho (A int w_k^2 + I int w_k'^2)),
// first order in zeta (here sigma / omega ~ 0.01, so O(1e-4)).
TEST(Stability, LightlyDampedUniformCantileverDecaysAtTheModalRates) {
  const double zeta = 1e-6;
  const Scenario s = UniformCantilever(zeta);
  StabilityOptions options;
  options.reported_modes = 1000;
  const StabilityAnalysis a = AnalyseStability(s, options);
  ASSERT_TRUE(a.converged) << a.message;
  EXPECT_TRUE(a.Stable());
  const std::vector<StabilityMode> modes = Oscillatory(a);
  ASSERT_GE(modes.size(), 3u);
  const double length = s.rod.length_m, rho = s.rod.density_kg_per_m3;
  for (int k = 0; k < 3; ++k) {
    const BeamMode beam(k, length);
    const double w2 = Integrate([&](double x) { return beam.W(x) * beam.W(x); }, length);
    const double slope2 = Integrate([&](double x) { return beam.Slope(x) * beam.Slope(x); }, length);
    const double sigma = zeta * (w2 + slope2) / (2 * rho * (s.rod.AreaAt(0) * w2 + s.rod.SecondMomentAt(0) * slope2));
    EXPECT_NEAR(-modes[k].eigenvalue.real(), sigma, 0.01 * sigma) << "mode " << k + 1;
  }
}

// docs/simulation.md's dynamic runs (bend formation, target (0.1, 0.1)):
// inertia_scaled, zeta 0.01 settles at mu_tilde 20 and cycles at 40 (1.04 Hz
// at 30); paper, zeta 0.001 settles at 30 and cycles at 40 (0.77 Hz). The
// linear boundary lies between, at the frequency the cycles start with.
TEST(Stability, BoundaryLiesBetweenTheSettledAndTheCyclingRuns) {
  struct Case {
    DampingModel model;
    double zeta, settles_at, cycles_at, cycle_hz;
  };
  for (const Case& c :
       {Case{DampingModel::kInertiaScaled, 0.01, 20, 40, 1.04}, Case{DampingModel::kPaper, 0.001, 30, 40, 0.77}}) {
    auto analyse = [&](double mu) { return AnalyseStability(BendFormationWith(c.model, c.zeta, mu)); };
    const StabilityAnalysis settled = analyse(c.settles_at), cycling = analyse(c.cycles_at);
    ASSERT_TRUE(settled.converged && cycling.converged);
    EXPECT_TRUE(settled.Stable());
    EXPECT_FALSE(cycling.Stable());
    EXPECT_GT(cycling.Leading().eigenvalue.imag(), 0.0) << "flutter: a complex pair crosses";
    const StabilityBoundary boundary = BisectStabilityBoundary(analyse, c.settles_at, c.cycles_at, 0.25);
    std::printf("boundary at mu_tilde %.2f, %.3f Hz (%d analyses)\n", boundary.value, boundary.mode.FrequencyHz(),
                boundary.analyses);
    EXPECT_GT(boundary.value, c.settles_at);
    EXPECT_LT(boundary.value, c.cycles_at);
    EXPECT_LT(std::abs(boundary.mode.eigenvalue.real()), 0.1);
    EXPECT_NEAR(boundary.mode.FrequencyHz(), c.cycle_hz, 0.1 * c.cycle_hz);
  }
}

// The discrete equilibrium is the continuous one of equilibrium.h to O(h).
TEST(Stability, DiscreteEquilibriumIsNearTheContinuousOne) {
  const Scenario s = testing::BendFormationWithGain(20);
  const StabilityAnalysis a = AnalyseStability(s);
  ASSERT_TRUE(a.converged) << a.message;
  EXPECT_LT(a.residual_rad_per_s2, 1e-6);
  const EquilibriumSolution continuous = SolveEquilibrium(s);
  EXPECT_NEAR(a.s_bar_m, continuous.s_bar_m, 2e-3);
  for (int j = 0; j < s.rod.elements; ++j) {
    EXPECT_NEAR(a.equilibrium_angles_rad[j], 0.5 * (continuous.theta_rad[j] + continuous.theta_rad[j + 1]), 0.02);
  }
}

// A run started on the leading mode decays at its eigenvalue's rate where
// the analysis says stable (a real mode and a complex pair) and grows where
// it says unstable.
TEST(Stability, DynamicRunsFollowTheLeadingEigenvalue) {
  for (const Scenario& stable : {BendFormationWith(DampingModel::kPaper, 0.001, 30),
                                 BendFormationWith(DampingModel::kInertiaScaled, 0.01, 25)}) {
    const StabilityAnalysis a = AnalyseStability(stable);
    ASSERT_TRUE(a.Stable());
    const DynamicCheck decay = CheckDynamically(stable, a, 10.0);
    EXPECT_FALSE(decay.Grows());
    EXPECT_NEAR(decay.growth_rate_per_s, a.Leading().eigenvalue.real(), 0.05 * std::abs(a.Leading().eigenvalue.real()))
        << "leading " << a.Leading().eigenvalue;
  }

  const Scenario unstable = BendFormationWith(DampingModel::kInertiaScaled, 0.01, 30);
  const StabilityAnalysis b = AnalyseStability(unstable);
  ASSERT_FALSE(b.Stable());
  const DynamicCheck growth = CheckDynamically(unstable, b, 10.0);
  EXPECT_TRUE(growth.Grows());
  EXPECT_GT(growth.growth_rate_per_s, 0.0);
  EXPECT_LT(growth.growth_rate_per_s, 1.5 * b.Leading().eigenvalue.real()) << "saturates, never faster than linear";
}

TEST(Stability, ScenariosWithoutAnEquilibriumAreRefused) {
  Scenario driven = testing::BendFormation();
  driven.base_motion = BaseMotion{};
  driven.base_motion->angle = {Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0.2)};
  try {
    AnalyseStability(driven);
    FAIL() << "expected a refusal";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "scenario: base_motion: a driven base has no equilibrium; stability needs a fixed clamp");
  }
  Scenario moving = testing::BendFormation();
  moving.target->velocity_m_per_s = Eigen::Vector2d(0, 0.1);
  try {
    AnalyseStability(moving);
    FAIL() << "expected a refusal";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "scenario: target.velocity: a moving target has no equilibrium; stability needs a fixed target");
  }
}

}  // namespace
}  // namespace octoarm::simulation
