// The unicycle pursuers of App. C on cases whose answer is known by hand,
// and the discrete Frechet distance on small paths.

#include "simulation/pursuit.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/testing/input_error.h"

namespace octoarm::simulation {
namespace {

// A target from `start` at constant `velocity`, sampled every `dt` up to `duration`.
PlanePath StraightTarget(const Eigen::Vector2d& start, const Eigen::Vector2d& velocity, double duration, double dt) {
  PlanePath path;
  for (int k = 0; k * dt <= duration + 1e-12; ++k) {
    path.t_s.push_back(k * dt);
    path.position_m.push_back(start + k * dt * velocity);
  }
  return path;
}

// The heading of a path at sample k, from its neighbours.
double HeadingAt(const PlanePath& path, std::size_t k) {
  const Eigen::Vector2d step = path.position_m[k + 1] - path.position_m[k - 1];
  return std::atan2(step.y(), step.x());
}

double LineOfSight(const PlanePath& pursuer, const PlanePath& target, std::size_t k) {
  const Eigen::Vector2d line = target.position_m[k] - pursuer.position_m[k];
  return std::atan2(line.y(), line.x());
}

TEST(Pursue, ClassicalPursuitTurnsOntoTheLineOfSightAsTanHalfPhiDecays) {
  // A target moving across: phi' = -chi sin(phi), so tan(phi / 2) decays as
  // exp(-chi t) whatever the target does.
  const PlanePath target = StraightTarget({1.0, 0.5}, {-0.1, 0.05}, 0.3, 1e-3);
  const double phi0 = std::atan2(0.5, 1.0);  // heading 0, line of sight to (1, 0.5)
  const PlanePath pursuer = Pursue(PursuitLaw::kClassicalPursuit, {0, 0}, 0.0, 0.4, target);
  for (const std::size_t k : {20u, 50u, 100u}) {
    const double t = target.t_s[k];
    const double expected = 2 * std::atan(std::tan(phi0 / 2) * std::exp(-25 * t));
    const double phi = std::remainder(LineOfSight(pursuer, target, k) - HeadingAt(pursuer, k), 2 * M_PI);
    EXPECT_NEAR(phi, expected, 2e-3) << "t = " << t;
  }
}

TEST(Pursue, BothLawsCaptureAStationaryTarget) {
  const PlanePath target = StraightTarget({0.3, 0.2}, {0, 0}, 3.0, 1e-2);
  for (const PursuitLaw law : {PursuitLaw::kClassicalPursuit, PursuitLaw::kMotionCamouflage}) {
    const PlanePath pursuer = Pursue(law, {0, 0}, M_PI / 2, 0.2, target);
    double closest = 1;
    for (const Eigen::Vector2d& p : pursuer.position_m) closest = std::min(closest, (p - target.position_m[0]).norm());
    // Within v / chi of it (the turning radius at full steer), 8 mm.
    EXPECT_LT(closest, 0.2 / 25) << (law == PursuitLaw::kClassicalPursuit ? "classical" : "camouflage");
  }
}

TEST(Pursue, MotionCamouflageHoldsTheLineOfSightsDirection) {
  // Camouflage against a point at infinity: once settled the line of sight
  // keeps its direction while the faster pursuer closes in.
  const PlanePath target = StraightTarget({1.0, 0.6}, {-0.1, 0}, 2.0, 1e-3);
  const PlanePath pursuer = Pursue(PursuitLaw::kMotionCamouflage, {0, 0}, 0.0, 0.5, target);
  const double early = LineOfSight(pursuer, target, 500), late = LineOfSight(pursuer, target, 1500);
  EXPECT_NEAR(early, late, 2e-3);
  EXPECT_LT((target.position_m[1500] - pursuer.position_m[1500]).norm(),
            (target.position_m[500] - pursuer.position_m[500]).norm());
}

TEST(DiscreteFrechetDistance, KnownSmallPaths) {
  const std::vector<Eigen::Vector2d> a = {{0, 0}, {1, 0}, {2, 0}};
  EXPECT_DOUBLE_EQ(DiscreteFrechetDistance(a, {{0, 1}, {1, 1}, {2, 1}}), 1.0);
  // Walked the other way, the walkers start and end far apart.
  EXPECT_DOUBLE_EQ(DiscreteFrechetDistance(a, {{2, 1}, {1, 1}, {0, 1}}), std::sqrt(5.0));
  // A point against a path: the farthest of its points.
  EXPECT_DOUBLE_EQ(DiscreteFrechetDistance({{1, 0}}, a), 1.0);
  // A walker may wait: a dense copy of the same path is at distance 0.
  EXPECT_DOUBLE_EQ(DiscreteFrechetDistance(a, {{0, 0}, {0, 0}, {1, 0}, {2, 0}, {2, 0}}), 0.0);
}

TEST(AnalysePursuit, NeedsAPointTarget) {
  ArmTrajectory arm;
  arm.s_m = {0, 0.1};
  arm.frames.resize(2);
  EXPECT_EQ(testing::InputErrorOf([&] { AnalysePursuit(arm); }),
            "no point target in the frames (s_bar and target are missing)");
}

}  // namespace
}  // namespace octoarm::simulation
