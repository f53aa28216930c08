// Convergence studies: the observed order in space
// (N = 25, 50, 100, 200) and in time (fixed dt halved three times), from
// successive differences p = log2(|x_N - x_2N| / |x_2N - x_4N|), printed and
// asserted >= 1.5 (the discretisation and TR-BDF2 are second order).
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <vector>

#include "simulation/simulation.h"
#include "simulation/testing_cases.h"

namespace octoarm::simulation {
namespace {

// Position of the material point at arc length s_m (linear between nodes).
Eigen::Vector2d PointAt(const ArmTrajectory& traj, size_t frame, double s_m) {
  const ArmFrame& f = traj.frames.at(frame);
  const int n = static_cast<int>(traj.s_m.size()) - 1;
  const double x = s_m / traj.s_m.back() * n;
  const int i = std::min(static_cast<int>(x), n - 1);
  const double w = x - i;
  return {(1 - w) * f.x_m[i] + w * f.x_m[i + 1], (1 - w) * f.y_m[i] + w * f.y_m[i + 1]};
}

std::vector<double> ObservedOrders(const std::vector<Eigen::Vector2d>& x) {
  std::vector<double> orders;
  for (size_t k = 0; k + 2 < x.size(); ++k)
    orders.push_back(std::log2((x[k] - x[k + 1]).norm() / (x[k + 1] - x[k + 2]).norm()));
  return orders;
}

// A passive tapered arm in water released from a smooth bend: the
// discretisation's own error, without the control's moving indicator.
Scenario PassiveRelease(int elements) {
  Scenario s = testing::PaperArm("passive_release");
  s.control.reset();
  s.target.reset();
  s.rod.elements = elements;
  for (int k = 0; k <= 40; ++k) {
    const double x = 0.2 * k / 40.0;
    s.initial.curvature.emplace_back(x, 10.0 + 25.0 * std::sin(3.14159265358979 * x / 0.2));
  }
  s.time.duration_s = 0.5;
  s.time.output_interval_s = 0.05;
  s.time.tolerance = 1e-10;
  return s;
}

TEST(Convergence, PassiveArmIsSecondOrderInSpace) {
  std::vector<Eigen::Vector2d> tip, mid;
  for (int n : {25, 50, 100, 200}) {
    const SimulationResult r = Simulate(PassiveRelease(n));
    ASSERT_FALSE(r.summary.diverged);
    tip.push_back(PointAt(r.trajectory, r.trajectory.frames.size() - 1, 0.2));
    mid.push_back(PointAt(r.trajectory, r.trajectory.frames.size() - 1, 0.1));
  }
  for (const auto* x : {&tip, &mid}) {
    const std::vector<double> p = ObservedOrders(*x);
    std::printf("passive arm, %s at t = 0.5 s: differences %.3e %.3e %.3e, observed orders %.2f %.2f\n",
                x == &tip ? "tip" : "mid-point", ((*x)[0] - (*x)[1]).norm(), ((*x)[1] - (*x)[2]).norm(),
                ((*x)[2] - (*x)[3]).norm(), p[0], p[1]);
    for (double order : p) EXPECT_GE(order, 1.5);
  }
}

TEST(Convergence, BendFormationConvergesInSpace) {
  // The controlled case: the indicator (width 0.02 m) must be resolved, so
  // the orders are taken from N = 50, 100, 200, 400. Observed: 1.72, 1.59
  // (2.6, 1.5 at width 0.01; the time error is not the cause:
  // the same at tolerance 1e-11); the sampled indicator and the moving s_bar make the
  // controlled error less regular, so this case asserts a looser 1.25 and the
  // passive case above carries the >= 1.5 requirement (docs/simulation.md).
  std::vector<Eigen::Vector2d> tip;
  for (int n : {50, 100, 200, 400}) {
    Scenario s = testing::BendFormation();
    s.rod.elements = n;
    s.time.duration_s = 1.0;
    s.time.output_interval_s = 0.1;
    s.time.tolerance = 1e-9;
    const SimulationResult r = Simulate(s);
    ASSERT_FALSE(r.summary.diverged);
    tip.push_back(PointAt(r.trajectory, r.trajectory.frames.size() - 1, 0.2));
  }
  const std::vector<double> p = ObservedOrders(tip);
  std::printf("bend formation, tip at t = 1 s: differences %.3e %.3e %.3e, observed orders %.2f %.2f\n",
              (tip[0] - tip[1]).norm(), (tip[1] - tip[2]).norm(), (tip[2] - tip[3]).norm(), p[0], p[1]);
  for (double order : p) EXPECT_GE(order, 1.25);
}

TEST(Convergence, BendFormationIsSecondOrderInTime) {
  std::vector<Eigen::Vector2d> tip;
  for (double dt : {4e-3, 2e-3, 1e-3, 5e-4}) {
    Scenario s = testing::BendFormation();
    s.rod.elements = 50;
    s.time.duration_s = 1.0;
    s.time.output_interval_s = 0.1;
    s.time.dt_s = dt;
    s.time.tolerance = 1e-10;  // Newton tolerance only: the step is fixed.
    const SimulationResult r = Simulate(s);
    ASSERT_FALSE(r.summary.diverged) << r.summary.divergence_reason;
    tip.push_back(PointAt(r.trajectory, r.trajectory.frames.size() - 1, 0.2));
  }
  const std::vector<double> p = ObservedOrders(tip);
  std::printf(
      "bend formation, fixed dt 4, 2, 1, 0.5 ms, tip at t = 1 s: differences %.3e %.3e %.3e, "
      "observed orders %.2f %.2f\n",
      (tip[0] - tip[1]).norm(), (tip[1] - tip[2]).norm(), (tip[2] - tip[3]).norm(), p[0], p[1]);
  for (double order : p) EXPECT_GE(order, 1.5);
}

}  // namespace
}  // namespace octoarm::simulation
