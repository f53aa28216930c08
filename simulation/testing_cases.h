#pragma once
// The six cases of the paper's Sec. V as Scenario structs, for tests and the
// benchmark. Kept identical to data/scenarios/*.json; change both together.

#include <Eigen/Core>
#include <cmath>
#include <utility>
#include <vector>

#include "core/scenario.h"

namespace octoarm::simulation::testing {

// The paper's Table I arm (core defaults), 100 elements, 2 s, 100 frames/s.
inline Scenario PaperArm(const char* name) {
  Scenario s;
  s.name = name;
  s.rod = RodParameters{};
  s.rod.elements = 100;
  s.fluid = FluidParameters{};
  s.control = ControlParameters{};
  s.control->mu_tilde_per_m = 30.0;
  s.control->indicator_width_m = 0.02;
  s.time.duration_s = 2.0;
  s.time.output_interval_s = 0.01;
  s.time.tolerance = 1e-6;
  return s;
}

// The initial hairpin bend of the authors' bend-propagation example
// (literature.md 3.4): kappa samples every 0.01 m, peak 80.9 1/m at
// s = 0.06 m, about 188 degrees of total turn, base tangent -0.7 degrees.
inline InitialState HairpinBend() {
  InitialState initial;
  const double kappa[] = {16.0, 10.5, 13.8, 34.0, 64.8, 80.9, 65.1,  34.4,  12.8, 4.4,
                          2.8,  4.5,  9.0,  11.7, 7.4,  -9.6, -28.1, -12.7, -0.9};
  for (int i = 0; i < 19; ++i) initial.curvature.emplace_back(0.01 * (i + 1), kappa[i]);
  initial.base_angle_rad = -0.7 * M_PI / 180.0;
  return initial;
}

// Sec. V-A.1: straight arm, static target above the mid-section, in reach.
inline Scenario BendFormation() {
  Scenario s = PaperArm("bend_formation");
  s.comment = "Sec. V-A.1, bend formation: straight arm, target (0.1, 0.1) m in reach (Prop. 1(i)).";
  s.target = TargetParameters{};
  s.target->position_m = Eigen::Vector2d(0.1, 0.1);
  s.time.duration_s = 3.0;
  return s;
}

// Bend formation at another gain mu_tilde [1/m].
inline Scenario BendFormationWithGain(double mu_tilde_per_m) {
  Scenario s = BendFormation();
  s.control->mu_tilde_per_m = mu_tilde_per_m;
  return s;
}

// Sec. V-A.2: initial hairpin bend, target out of reach in the direction the
// bend points to (Prop. 1(ii)).
inline Scenario BendPropagation() {
  Scenario s = PaperArm("bend_propagation");
  s.comment =
      "Sec. V-A.2, bend propagation: initial hairpin bend (188 deg, kappa peak 81 1/m at s = 0.06 m), "
      "target (0.2, 0.1) m out of reach (Prop. 1(ii)).";
  s.target = TargetParameters{};
  s.target->position_m = Eigen::Vector2d(0.2, 0.1);
  s.initial = HairpinBend();
  s.control->mu_tilde_per_m = 40.0;
  s.time.duration_s = 3.0;
  return s;
}

// Sec. V-A.3: straight arm, one disc in the way of the passive distal part.
inline Scenario ObstacleCase() {
  Scenario s = PaperArm("obstacle");
  s.comment =
      "Sec. V-A.3, one obstacle: straight arm, target (0.1, 0.1) m; the disc stands in the path of the "
      "passive distal part, which slides past it.";
  s.target = TargetParameters{};
  s.target->position_m = Eigen::Vector2d(0.1, 0.1);
  s.obstacles.push_back(Obstacle{Eigen::Vector2d(0.16, 0.045), 0.015});
  s.time.duration_s = 3.0;
  return s;
}

// Sec. V-A.4: arm straight along +y (base angle pi/2), threaded through a
// hole between two discs of radius 15 mm whose centres lie on the line
// y = 0.08 m at x = -+0.022 m: the gap between their surfaces is 14 mm,
// 1.09 times the local arm diameter there (gamma(0.08) = 6.4 mm), so the
// arm starts through the hole with 0.6 mm of clearance on each side. The
// target (-0.07, 0.15) m is beyond the hole and to the left: without the
// discs the arm would curl from the base and cross y = 0.08 at x = -30 mm,
// inside the left disc; with them the part below the gap is held and the
// part beyond it bends toward the target. mu_tilde 40: the hole acts as a
// second clamp and the run settles (1.2 mm from the target from 2 s on; no
// limit cycle, unlike bend formation at 40).
inline Scenario HoleCase() {
  Scenario s = PaperArm("hole");
  s.comment =
      "Sec. V-A.4, squeezing through a hole: arm straight along the vertical through a 14 mm gap (1.09 local "
      "arm diameters) between two discs (r 15 mm, centres (-+0.022, 0.08) m); target (-0.07, 0.15) m beyond "
      "the hole to the left; the part beyond the gap bends to the target, the part below is held by the discs.";
  s.initial.base_angle_rad = M_PI / 2.0;
  s.target = TargetParameters{};
  s.target->position_m = Eigen::Vector2d(-0.07, 0.15);
  s.obstacles.push_back(Obstacle{Eigen::Vector2d(-0.022, 0.08), 0.015});
  s.obstacles.push_back(Obstacle{Eigen::Vector2d(0.022, 0.08), 0.015});
  s.control->mu_tilde_per_m = 40.0;
  s.time.duration_s = 3.0;
  return s;
}

// Sec. V-B: target above the mid-section moving left at 0.2 m/s for 1 s
// (the paper's figure shows t = 0 to 1 s). Our arm is slower than the
// authors' (docs/simulation.md): at mu_tilde 100 the target outruns it (the
// distance grows from 80 to 93 mm); at 200 the distance falls to 29 mm by
// 1 s, the closest point moves 0.19 m left with the target, and the bend
// (a kink of -130 to -150 1/m just beyond s_bar, where the passive part trails
// in the water) moves from s = 0.13 to 0.16 m. The gain only has to hold for
// this 1-s transient; the static limit cycle above ~35 does not apply.
inline Scenario MovingTarget() {
  Scenario s = PaperArm("moving_target");
  s.comment =
      "Sec. V-B, moving target: starts at (0.1, 0.08) m, above the mid-section, and moves left at 0.2 m/s for 1 s; "
      "mu_tilde 200: a bend forms at s_bar and propagates toward the tip (s_bar 0.10 -> 0.16 m) while the closest "
      "point follows the target 0.19 m to the left and the distance falls from 80 to 29 mm.";
  s.target = TargetParameters{};
  s.target->position_m = Eigen::Vector2d(0.1, 0.08);
  s.target->velocity_m_per_s = Eigen::Vector2d(-0.2, 0.0);
  s.control->mu_tilde_per_m = 200.0;
  s.time.duration_s = 1.0;
  return s;
}

// Sec. IV-C: the bend-propagation primitive, target at infinity along slope m.
inline Scenario TargetAtInfinity() {
  Scenario s = PaperArm("target_at_infinity");
  s.comment =
      "Sec. IV-C, target at infinity along slope m = 0.5 (eq. 13): from the initial hairpin bend the "
      "whole arm is active and the bend propagates to the tip.";
  s.target = TargetParameters{};
  s.target->at_infinity_slope = 0.5;
  s.initial = HairpinBend();
  s.control->mu_tilde_per_m = 40.0;
  s.time.duration_s = 3.0;
  return s;
}

inline std::vector<Scenario> AllCases() {
  return {BendFormation(), BendPropagation(), ObstacleCase(), HoleCase(), MovingTarget(), TargetAtInfinity()};
}

}  // namespace octoarm::simulation::testing
