#pragma once
// The closest point's path against two pursuers (paper Sec. V-B, Fig. 4b,
// App. C): a unicycle of constant speed v, steered at rate u, chasing the
// same target by classical pursuit or by motion camouflage.
//
// Bearings (App. C): sigma is the pursuer-target distance, phi the angle
// from the pursuer's heading to the line of sight, psi the angle from the
// target's heading to the line back to the pursuer; then
//   sigma' = -v cos(phi) - v_T cos(psi),
//   phi'   = -u + (v sin(phi) + v_T sin(psi)) / sigma.
// Motion camouflage (eq. C.2): u = chi (sin(phi) + (v_T / v) sin(psi)).
// Classical pursuit: u = chi sin(phi) + (v sin(phi) + v_T sin(psi)) / sigma,
// so that phi' = -chi sin(phi): the pursuer turns onto the line of sight.
// The paper's eq. C.3 prints the 1/sigma term without v, whose units (1/m
// against the 1/s of u) do not match; the form here is the one that makes
// the bearing obey phi' = -chi sin(phi) under the dynamics above.

#include <Eigen/Core>
#include <vector>

#include "core/check.h"
#include "core/trajectory.h"

namespace octoarm::simulation {

enum class PursuitLaw { kClassicalPursuit, kMotionCamouflage };

struct PursuitOptions {
  double chi_per_s = 25;  // the gain of both laws (the paper's 25 1/s).
  int substeps = 20;      // RK4 steps of the unicycle per output interval.
  void Check(const OptionsCheck& check = OptionsCheck("pursuit options")) const;
};

// A path sampled at the times `t_s`.
struct PlanePath {
  std::vector<double> t_s;
  std::vector<Eigen::Vector2d> position_m;
};

// The unicycle from `start` with heading `heading_rad` at `speed_m_per_s`,
// chasing `target` (linear between its samples, whose times the result
// shares). Throws InputError for bad options or a path of fewer than 2 samples.
PlanePath Pursue(PursuitLaw law, const Eigen::Vector2d& start, double heading_rad, double speed_m_per_s,
                 const PlanePath& target, const PursuitOptions& options = {});

// The discrete Frechet distance of two polylines (Eiter and Mannila 1994):
// the shortest leash that lets two walkers traverse them forward.
double DiscreteFrechetDistance(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b);

struct PathAgreement {
  double mean_distance_m = 0, max_distance_m = 0;  // at equal times.
  double frechet_distance_m = 0;
};
PathAgreement ComparePaths(const PlanePath& reference, const PlanePath& other);

struct PursuitAnalysis {
  PlanePath s_bar, target;         // the closest point r(s_bar(t), t) and the target, at the frames' times.
  double speed_m_per_s = 0;        // the closest point's mean speed: its path length over the time.
  double initial_heading_rad = 0;  // of the closest point's path at its start.
  PlanePath classical_pursuit, motion_camouflage;
  PathAgreement classical_agreement, camouflage_agreement;  // each pursuer against the s_bar path.
};

// Throws InputError when the trajectory has no point target, fewer than 2
// frames, or a closest point that does not move.
PursuitAnalysis AnalysePursuit(const ArmTrajectory& trajectory, const PursuitOptions& options = {});

}  // namespace octoarm::simulation
