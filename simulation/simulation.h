#pragma once
// The dynamic simulation stage: a Scenario in, an ArmTrajectory out.
//
// The planar inextensible, unshearable rod of the paper (eqs. 1-3) under the
// sensory feedback law (eqs. 4-7), in reduced coordinates (one tangent angle
// per element), integrated by the L-stable, second-order TR-BDF2 method with
// an O(n) Newton solve per iteration and, when time.dt is unset, local error
// control to time.tolerance. docs/simulation.md gives the equations, the
// discretisation and the stability study.
//
//   SimulationResult result = Simulate(scenario);
//   if (result.summary.diverged) { ... result.summary.divergence_reason ... }

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>

#include "core/check.h"
#include "core/scenario.h"
#include "core/trajectory.h"

namespace octoarm::simulation {

struct SimulationOptions {
  // Called with the simulated time and the steps accepted up to it, at most once
  // per progress_period_s of wall time (and once at the end). Unset: silent.
  std::function<void(double t_s, long steps)> progress;
  double progress_period_s = 0.25;  // wall-clock seconds between progress calls.

  // Obstacle contact (a penalty treated implicitly, so it does not limit the
  // step): normal stiffness per contact point and damping ratio against the
  // local node mass. The default keeps penetration well below 5 % of the
  // local radius for the forces the feedback law produces (docs/simulation.md).
  double contact_stiffness_n_per_m = 2e3;
  double contact_damping_ratio = 1.0;
  // A penetration deeper than this fraction of the local radius is a contact
  // blow-up: the run stops as diverged.
  double blowup_penetration_ratio = 1.0;

  // Automatic step size: first trial step and bounds; max_step_s unset: the
  // output interval.
  double initial_step_s = 1e-4;
  double min_step_s = 1e-10;
  std::optional<double> max_step_s;
  int max_newton_iterations = 12;  // per implicit stage.
  // Element angles and angular rates (rod.elements of each) to start from
  // instead of scenario.initial's shape at rest. Set by stability.h to start
  // on a mode of the linearised loop.
  std::optional<Eigen::VectorXd> initial_angles_rad, initial_rates_rad_per_s;
  long max_steps = 100'000'000;  // a safety net: more steps is a divergence.

  // Throws InputError "simulation options: field: must be ..., got value"
  // for the first unusable field.
  void Check(const OptionsCheck& check = OptionsCheck("simulation options")) const;
};

struct SimulationSummary {
  bool diverged = false;
  std::string divergence_reason;              // e.g. "non-finite state", "contact blow-up ...".
  double diverged_at_s = 0.0;                 // simulated time of the last good state.
  double simulated_s = 0.0;                   // time reached.
  long steps = 0;                             // accepted steps.
  long rejected_steps = 0;                    // steps repeated with a smaller dt.
  long newton_iterations = 0;                 // over all stages of all attempts.
  double min_step_s = 0.0, max_step_s = 0.0;  // over accepted steps (clipped ones excluded).
  double wall_seconds = 0.0;
  double max_penetration_ratio = 0.0;  // deepest obstacle penetration / local radius, over all steps.
  int warnings = 0;                    // penetration above 5 % of the local radius, counted per step.
  // At the final state: the distance from a point target to the arm (unset
  // without one) and the closest point s_bar.
  std::optional<double> final_distance_to_target_m;
  double final_s_bar_m = 0.0;
  // The arm reached the point target: TouchesTarget at the final state
  // (false at infinity and without a target).
  bool reached = false;

  // One line: steps, rejections, wall time, real-time factor, contact, outcome.
  std::string BriefReport() const;
};

struct SimulationResult {
  // Frames at t = 0, output_interval, 2 output_interval, ..., duration; each
  // array at the n + 1 node arc lengths s_i = i L / n.
  ArmTrajectory trajectory;
  SimulationSummary summary;
};

// Whether the arm reaches a point target: the target touches the arm's
// surface, i.e. the centerline distance at s_bar is within the local radius
// gamma(s_bar) there.
bool TouchesTarget(const RodParameters& rod, double distance_m, double s_bar_m);

// Runs the scenario. Throws InputError (core/error.h) for a scenario or
// options it cannot run (e.g. fewer than 2 elements); a run that diverges
// does not throw but returns summary.diverged = true with the frames up to the
// divergence.
SimulationResult Simulate(const Scenario& scenario, const SimulationOptions& options = {});

}  // namespace octoarm::simulation
