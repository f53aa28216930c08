// Verification of the passive rod: a uniform cantilever's
// first bending frequency against Euler-Bernoulli, energy conservation
// without dissipation, and energy decay with damping and drag. Energies are
// computed here from the output frames with this file's own mass and
// stiffness formulas, not with the simulator's.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "simulation/simulation.h"

namespace octoarm::simulation {
namespace {

constexpr double kPiTest = 3.14159265358979323846;
constexpr double kBetaL = 1.8751040687;  // first root of 1 + cos(x) cosh(x) = 0.

// A uniform rod, no fluid, no control, no damping, released from a small
// deflection in the shape of the first cantilever mode.
Scenario UniformCantilever(int elements, double amplitude) {
  Scenario s;
  s.name = "cantilever";
  s.rod.length_m = 0.2;
  s.rod.base_radius_m = s.rod.tip_radius_m = 0.01;
  s.rod.damping = 0.0;
  s.rod.elements = elements;
  s.fluid.reset();
  s.control.reset();
  s.target.reset();
  // Mode-shape curvature phi''(s) (its tip deflection is about 2 amplitude).
  const double beta = kBetaL / s.rod.length_m;
  const double sigma = (std::cosh(kBetaL) + std::cos(kBetaL)) / (std::sinh(kBetaL) + std::sin(kBetaL));
  for (int k = 0; k <= 200; ++k) {
    const double x = s.rod.length_m * k / 200.0;
    const double b = beta * x;
    const double kappa = amplitude * beta * beta * (std::cosh(b) + std::cos(b) - sigma * (std::sinh(b) + std::sin(b)));
    s.initial.curvature.emplace_back(x, kappa);
  }
  return s;
}

double EulerBernoulliOmega(const Scenario& s) {
  const double r = s.rod.base_radius_m;
  const double area = kPiTest * r * r, second = kPiTest * r * r * r * r / 4.0;
  const double ei = s.rod.youngs_modulus_pa * second, rho_a = s.rod.density_kg_per_m3 * area;
  return kBetaL * kBetaL * std::sqrt(ei / (rho_a * std::pow(s.rod.length_m, 4)));
}

// Kinetic (node translation + element rotation) plus elastic energy of one
// frame of a uniform rod, from the frame's arrays only.
double FrameEnergy(const Scenario& s, const ArmFrame& f) {
  const int n = static_cast<int>(f.x_m.size()) - 1;
  const double h = s.rod.length_m / n;
  const double r = s.rod.base_radius_m;
  const double area = kPiTest * r * r, second = area * area / (4.0 * kPiTest);
  const double rho = s.rod.density_kg_per_m3, ei = s.rod.youngs_modulus_pa * second;
  double energy = 0.0;
  for (int i = 1; i <= n; ++i) {
    const double mass = rho * area * (i == n ? 0.5 * h : h);
    energy += 0.5 * mass * (f.vx_m_per_s[i] * f.vx_m_per_s[i] + f.vy_m_per_s[i] * f.vy_m_per_s[i]);
  }
  for (int j = 0; j < n; ++j) {
    // Element angular velocity from its end velocities: (a x (v_{j+1} - v_j)) / h.
    const double ax = f.x_m[j + 1] - f.x_m[j], ay = f.y_m[j + 1] - f.y_m[j];
    const double dvx = f.vx_m_per_s[j + 1] - f.vx_m_per_s[j], dvy = f.vy_m_per_s[j + 1] - f.vy_m_per_s[j];
    const double omega = (ax * dvy - ay * dvx) / (h * h);
    energy += 0.5 * rho * second * h * omega * omega;
    // Node j carries the curvature of its Voronoi cell (h/2 at the clamp).
    energy += 0.5 * ei * f.kappa_per_m[j] * f.kappa_per_m[j] * (j == 0 ? 0.5 * h : h);
  }
  return energy;
}

// Periods between successive upward zero crossings of the tip's y.
std::vector<double> TipPeriods(const ArmTrajectory& traj) {
  std::vector<double> crossings;
  for (size_t k = 1; k < traj.frames.size(); ++k) {
    const double y0 = traj.frames[k - 1].y_m.back(), y1 = traj.frames[k].y_m.back();
    if (y0 < 0.0 && y1 >= 0.0) {
      const double t0 = traj.frames[k - 1].t_s, t1 = traj.frames[k].t_s;
      crossings.push_back(t0 + (t1 - t0) * (-y0) / (y1 - y0));
    }
  }
  std::vector<double> periods;
  for (size_t k = 1; k < crossings.size(); ++k) periods.push_back(crossings[k] - crossings[k - 1]);
  return periods;
}

TEST(Cantilever, FirstFrequencyMatchesEulerBernoulliAndEnergyIsConserved) {
  Scenario s = UniformCantilever(100, 1e-3);
  const double omega = EulerBernoulliOmega(s);
  const double period = 2.0 * kPiTest / omega;
  s.time.duration_s = 21.5 * period;
  s.time.output_interval_s = period / 200.0;
  s.time.tolerance = 1e-8;
  const SimulationResult result = Simulate(s);
  ASSERT_FALSE(result.summary.diverged) << result.summary.divergence_reason;
  std::printf("%s\n", result.summary.BriefReport().c_str());

  const std::vector<double> periods = TipPeriods(result.trajectory);
  ASSERT_GE(periods.size(), 20u);
  double mean = 0.0;
  for (double p : periods) mean += p;
  mean /= periods.size();
  std::printf("period %.6f s, Euler-Bernoulli %.6f s, relative %.2e\n", mean, period, mean / period - 1.0);
  EXPECT_NEAR(mean / period, 1.0, 0.01);

  // The first frame holds only elastic energy, which this test computes from
  // the same curvature samples; the drift is measured against it.
  const double e0 = FrameEnergy(s, result.trajectory.frames.front());
  ASSERT_GT(e0, 0.0);
  double worst = 0.0;
  for (const ArmFrame& f : result.trajectory.frames) worst = std::max(worst, std::abs(FrameEnergy(s, f) / e0 - 1.0));
  std::printf("max relative energy drift over %zu periods: %.2e\n", periods.size(), worst);
  EXPECT_LT(worst, 1e-3);
}

TEST(Cantilever, EnergyNeverIncreasesWithDampingAndDrag) {
  for (DampingModel model : {DampingModel::kPaper, DampingModel::kInertiaScaled}) {
    Scenario s = UniformCantilever(50, 0.05);  // a large swing, so drag matters.
    s.rod.damping = 0.01;
    s.rod.damping_model = model;
    s.fluid = FluidParameters{};
    s.time.duration_s = 10.0;
    s.time.output_interval_s = 0.005;
    const SimulationResult result = Simulate(s);
    ASSERT_FALSE(result.summary.diverged) << result.summary.divergence_reason;
    double previous = FrameEnergy(s, result.trajectory.frames.front());
    const double e0 = previous;
    for (const ArmFrame& f : result.trajectory.frames) {
      const double e = FrameEnergy(s, f);
      // Allow only round-off-sized increases.
      ASSERT_LE(e, previous + 1e-9 * e0) << "t = " << f.t_s;
      previous = e;
    }
    EXPECT_LT(previous, 0.5 * e0) << "the swing should lose most of its energy in 10 s";
  }
}

}  // namespace
}  // namespace octoarm::simulation
