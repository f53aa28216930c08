// A prescribed base motion (Scenario::base_motion): checks whose answer is
// exact. docs/simulation.md, "A moving base", quotes the figures printed here.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "simulation/simulation.h"
#include "simulation/testing_cases.h"

namespace octoarm::simulation {
namespace {

// A passive arm in vacuum without damping, released bent so it oscillates.
Scenario OscillatingArm() {
  Scenario s;
  s.name = "oscillating";
  s.rod.elements = 50;
  s.rod.damping = 0.0;
  s.fluid.reset();
  s.control.reset();
  s.initial.curvature = {{0.0, 12.0}, {0.1, 6.0}, {0.2, 0.0}};
  s.initial.base_angle_rad = 0.3;
  s.time.duration_s = 1.0;
  s.time.output_interval_s = 0.01;
  return s;
}

// The largest difference between the runs, `moving` measured relative to
// its base: positions and velocities minus the base's, angles and curvature.
struct Difference {
  double position_m = 0.0, velocity_m_per_s = 0.0, theta_rad = 0.0, kappa_per_m = 0.0;
};
// The moving run against the fixed one, the base at u t with velocity u.
Difference Compare(const ArmTrajectory& fixed, const ArmTrajectory& moving, const Eigen::Vector2d& u) {
  Difference d;
  EXPECT_EQ(fixed.frames.size(), moving.frames.size());
  for (std::size_t k = 0; k < std::min(fixed.frames.size(), moving.frames.size()); ++k) {
    const ArmFrame& a = fixed.frames[k];
    const ArmFrame& b = moving.frames[k];
    const Eigen::Vector2d p = b.t_s * u;
    for (std::size_t i = 0; i < a.x_m.size(); ++i) {
      d.position_m =
          std::max({d.position_m, std::abs(b.x_m[i] - p.x() - a.x_m[i]), std::abs(b.y_m[i] - p.y() - a.y_m[i])});
      d.velocity_m_per_s = std::max({d.velocity_m_per_s, std::abs(b.vx_m_per_s[i] - u.x() - a.vx_m_per_s[i]),
                                     std::abs(b.vy_m_per_s[i] - u.y() - a.vy_m_per_s[i])});
      d.theta_rad = std::max(d.theta_rad, std::abs(b.theta_rad[i] - a.theta_rad[i]));
      d.kappa_per_m = std::max(d.kappa_per_m, std::abs(b.kappa_per_m[i] - a.kappa_per_m[i]));
    }
  }
  return d;
}

// Without water and damping nothing in the equations of motion sees the
// lab's velocity, and the arm starts at rest relative to its base: a base
// moving at constant velocity is a Galilean boost, and relative to the base
// the arm moves as with a fixed base. In reduced coordinates the two runs
// integrate the same equations; they differ only by round-off in the sums
// r_i = r_0 + h sum (cos, sin), far below the integrator tolerance (1e-6 m).
TEST(BaseMotion, ConstantVelocityIsAGalileanBoost) {
  for (const bool fixed_step : {false, true}) {
    Scenario fixed = OscillatingArm();
    if (fixed_step) fixed.time.dt_s = 1e-3;
    Scenario moving = fixed;
    moving.base_motion = BaseMotion{};
    moving.base_motion->position = {{0.0, 0.0, 0.0}, {1.0, 0.05, 0.05}};  // 0.05 m/s along each axis.
    const SimulationResult a = Simulate(fixed);
    const SimulationResult b = Simulate(moving);
    ASSERT_FALSE(a.summary.diverged) << a.summary.divergence_reason;
    ASSERT_FALSE(b.summary.diverged) << b.summary.divergence_reason;
    EXPECT_EQ(a.summary.steps, b.summary.steps);
    // The arm does oscillate: the tip travels centimetres relative to the base.
    double tip_travel = 0.0;
    for (const ArmFrame& f : a.trajectory.frames) {
      tip_travel = std::max(tip_travel, std::hypot(f.x_m.back() - a.trajectory.frames[0].x_m.back(),
                                                   f.y_m.back() - a.trajectory.frames[0].y_m.back()));
    }
    EXPECT_GT(tip_travel, 0.01);
    const Difference d = Compare(a.trajectory, b.trajectory, Eigen::Vector2d(0.05, 0.05));
    std::printf(
        "Galilean boost (%s): tip travel %.3g m; max |x - x_base - x_fixed| %.3g m, velocity %.3g m/s, "
        "theta %.3g rad, kappa %.3g 1/m\n",
        fixed_step ? "dt 1 ms" : "automatic steps", tip_travel, d.position_m, d.velocity_m_per_s, d.theta_rad,
        d.kappa_per_m);
    EXPECT_LT(d.position_m, 1e-13);
    EXPECT_LT(d.velocity_m_per_s, 1e-13);
    EXPECT_LT(d.theta_rad, 1e-13);
    EXPECT_LT(d.kappa_per_m, 1e-10);
  }
}

// The same with the feedback law on and the target carried with the base
// (fixed steps: the bearing and s_bar are computed from lab positions, so
// the runs differ by round-off, which automatic steps could turn into a
// different step sequence).
TEST(BaseMotion, ConstantVelocityIsAGalileanBoostOfTheControlledArm) {
  Scenario fixed = OscillatingArm();
  fixed.control = ControlParameters{};
  fixed.target = TargetParameters{};
  fixed.target->position_m = Eigen::Vector2d(0.1, 0.12);
  fixed.time.dt_s = 1e-3;
  Scenario moving = fixed;
  moving.base_motion = BaseMotion{};
  moving.base_motion->position = {{0.0, 0.0, 0.0}, {1.0, 0.05, -0.03}};
  moving.target->velocity_m_per_s = Eigen::Vector2d(0.05, -0.03);
  const SimulationResult a = Simulate(fixed);
  const SimulationResult b = Simulate(moving);
  ASSERT_FALSE(a.summary.diverged) << a.summary.divergence_reason;
  ASSERT_FALSE(b.summary.diverged) << b.summary.divergence_reason;
  const Difference d = Compare(a.trajectory, b.trajectory, Eigen::Vector2d(0.05, -0.03));
  std::printf("Galilean boost, controlled: max |x - x_base - x_fixed| %.3g m, velocity %.3g m/s, theta %.3g rad\n",
              d.position_m, d.velocity_m_per_s, d.theta_rad);
  EXPECT_LT(d.position_m, 1e-10);
  EXPECT_LT(d.velocity_m_per_s, 1e-9);
  EXPECT_LT(d.theta_rad, 1e-9);
}

// A straight arm whose base turns at a constant 0.1 rad/s, starting at rest
// relative to the base (every element turning at 0.1 rad/s), in vacuum and
// without damping. The uniform rotation of the straight arm is an exact
// solution of the continuous and of the discrete equations: each point's
// acceleration, -omega^2 (r - r_0), lies along the arm and is borne by
// tension, so no bending moment is needed. A bend could only come from a
// moment; the omega^2 loads, were they across the arm, would bend it by about
// rho A omega^2 L^3 / EI = 3e-4 1/m, some 7e-5 rad over the arm. The bound
// below, 1e-9 rad and 1e-9 m, is four orders under that: what remains is
// round-off and the Newton tolerance, not physics.
TEST(BaseMotion, AStraightArmTurnsRigidlyWithItsBase) {
  Scenario s = OscillatingArm();
  s.initial = InitialState{};
  s.base_motion = BaseMotion{};
  s.base_motion->angle = {{0.0, 0.0}, {2.0, 0.2}};
  s.time.duration_s = 2.0;
  const SimulationResult r = Simulate(s);
  ASSERT_FALSE(r.summary.diverged) << r.summary.divergence_reason;
  double theta_error = 0.0, tip_error = 0.0;
  for (const ArmFrame& f : r.trajectory.frames) {
    const double a = 0.1 * f.t_s;  // the table: 0 rad at 0 s to 0.2 rad at 2 s.
    for (const double theta : f.theta_rad) theta_error = std::max(theta_error, std::abs(theta - a));
    const Eigen::Vector2d tip(f.x_m.back(), f.y_m.back());
    tip_error = std::max(tip_error, (tip - s.rod.length_m * Eigen::Vector2d(std::cos(a), std::sin(a))).norm());
  }
  std::printf("turning base: %zu frames, max |theta - angle| %.3g rad, max tip error %.3g m\n",
              r.trajectory.frames.size(), theta_error, tip_error);
  EXPECT_NEAR(r.trajectory.frames.back().theta_rad.back(), 0.2, 1e-9);
  EXPECT_LT(theta_error, 1e-9);
  EXPECT_LT(tip_error, 1e-9);
}

// A path with kinks, on and off the output grid, for both the angle and the
// position, the controlled arm in water: the run stays finite, the base node
// of every frame is exactly where the tables put it, and its tangent is the
// prescribed angle.
TEST(BaseMotion, KinkedPathsAreFollowedExactly) {
  Scenario s = testing::BendFormation();
  s.initial.base_angle_rad = 0.2;
  s.base_motion = BaseMotion{};
  s.base_motion->angle = {{0.0, 0.2}, {0.25, 0.3}, {0.6037, -0.1}, {1.0, 0.2}};
  s.base_motion->position = {
      {0.0, 0.0, 0.0}, {0.3, 0.01, 0.0}, {0.4551, 0.01, 0.015}, {0.7, -0.005, 0.005}, {1.0, 0.0, 0.0}};
  s.time.duration_s = 1.5;
  for (const bool fixed_step : {false, true}) {
    if (fixed_step) s.time.dt_s = 1e-3;
    const SimulationResult r = Simulate(s);
    std::printf("kinked path (%s): %s\n", fixed_step ? "dt 1 ms" : "automatic steps", r.summary.BriefReport().c_str());
    ASSERT_FALSE(r.summary.diverged) << r.summary.divergence_reason;
    ASSERT_EQ(r.trajectory.frames.size(), 151u);
    for (std::size_t k = 0; k < r.trajectory.frames.size(); ++k) {
      const ArmFrame& f = r.trajectory.frames[k];
      EXPECT_NEAR(f.t_s, 0.01 * k, 1e-12);
      for (std::size_t i = 0; i < f.x_m.size(); ++i) {
        ASSERT_TRUE(std::isfinite(f.x_m[i]) && std::isfinite(f.y_m[i]) && std::isfinite(f.vx_m_per_s[i]) &&
                    std::isfinite(f.vy_m_per_s[i]) && std::isfinite(f.kappa_per_m[i]))
            << "t = " << f.t_s << ", node " << i;
      }
    }
    // The base where the tables put it, by hand: on a breakpoint, between
    // two (t = 0.5: 0.2449 s from (0.01, 0.015) to (-0.005, 0.005), and from
    // 0.3 rad at 0.25 s to -0.1 rad at 0.6037 s), and after the last.
    struct Expected {
      std::size_t frame;
      double x, y, angle;
    };
    const double f_position = (0.5 - 0.4551) / (0.7 - 0.4551), f_angle = (0.5 - 0.25) / (0.6037 - 0.25);
    for (const Expected& e : {Expected{30, 0.01, 0.0, 0.3 - 0.4 * (0.05 / 0.3537)},
                              Expected{50, 0.01 - 0.015 * f_position, 0.015 - 0.01 * f_position, 0.3 - 0.4 * f_angle},
                              Expected{25, 0.01 * 0.25 / 0.3, 0.0, 0.3}, Expected{120, 0.0, 0.0, 0.2}}) {
      const ArmFrame& f = r.trajectory.frames[e.frame];
      EXPECT_NEAR(f.x_m[0], e.x, 1e-12) << "t = " << f.t_s;
      EXPECT_NEAR(f.y_m[0], e.y, 1e-12) << "t = " << f.t_s;
      EXPECT_NEAR(f.theta_rad[0], e.angle, 1e-12) << "t = " << f.t_s;
    }
  }
}

// A straight arm pulled along its own axis, in water and with damping, by
// a base that stands still, then moves at 4 cm/s, then stops: every load
// (drag, damping, the clamp) lies along the arm, so it stays straight and,
// being inextensible, moves with the base as one body. At the kinks the
// clamp's impulse sets the whole arm to the new base velocity at once.
TEST(BaseMotion, AnArmPulledAlongItsAxisMovesWithTheBase) {
  Scenario s = testing::PaperArm("pulled");
  s.control.reset();
  s.base_motion = BaseMotion{};
  s.base_motion->position = {{0.0, 0.0, 0.0}, {0.205, 0.0, 0.0}, {0.705, 0.02, 0.0}};
  s.time.duration_s = 1.0;
  const SimulationResult r = Simulate(s);
  ASSERT_FALSE(r.summary.diverged) << r.summary.divergence_reason;
  double position_error = 0.0, velocity_error = 0.0;
  for (const ArmFrame& f : r.trajectory.frames) {
    // The table by hand: still until 0.205 s, 4 cm/s along x until 0.705 s, then still at 2 cm.
    const double t = f.t_s;
    const double speed = t > 0.205 && t < 0.705 ? 0.04 : 0.0;
    const Eigen::Vector2d p(t <= 0.205 ? 0.0 : t >= 0.705 ? 0.02 : 0.04 * (t - 0.205), 0.0);
    const Eigen::Vector2d u(speed, 0.0);
    for (std::size_t i = 0; i < f.x_m.size(); ++i) {
      position_error = std::max(position_error, std::hypot(f.x_m[i] - p.x() - r.trajectory.s_m[i], f.y_m[i] - p.y()));
      velocity_error = std::max(velocity_error, std::hypot(f.vx_m_per_s[i] - u.x(), f.vy_m_per_s[i] - u.y()));
    }
  }
  std::printf("pulled along the axis: max position error %.3g m, velocity error %.3g m/s\n", position_error,
              velocity_error);
  EXPECT_LT(position_error, 1e-12);
  EXPECT_LT(velocity_error, 1e-12);
}

}  // namespace
}  // namespace octoarm::simulation
