#pragma once
// The decisions of Simulate's time loop, as free functions so that each is
// tested alone (step_control_test): when the output frames fall, the next
// trial step (landing exactly on output times), the step-size controller,
// and when a step ends the run as diverged.

#include <optional>
#include <string>
#include <vector>

namespace octoarm::simulation {

// Index of the last output frame: frames at t = k interval for
// k = 0..LastOutputFrame, the duration itself included when it is a multiple
// of the interval (to 1e-9 of an interval).
long LastOutputFrame(double duration_s, double interval_s);

// Where the next step must end, from t_s toward the output time t_out_s:
// the first of `breakpoints_s` (increasing; a prescribed base's table
// times) more than epsilon_s after t_s, when it comes more than epsilon_s
// before t_out_s; t_out_s otherwise. Ending steps there, no step straddles a
// breakpoint.
double NextStop(double t_s, double t_out_s, const std::vector<double>& breakpoints_s, double epsilon_s);

// The next trial step toward an output time `remaining_s` ahead, at the
// current step size dt_s: the whole rest when it is at most dt; with
// automatic steps half the rest when it is below 1.5 dt (so no sliver step
// follows); dt otherwise. `clipped` when the output time shortened it.
struct TrialStep {
  double dt_s = 0.0;
  bool clipped = false;
};
TrialStep NextTrialStep(double remaining_s, double dt_s, bool adaptive);

// The step size after an accepted trial step with local error ratio `error_ratio`
// (1 = at tolerance) when dt_s was the step size before it: the controller
// of a second-order method (error ~ dt^3), dt *= clamp(0.9 err^(-1/3), 0.2, 4),
// at most max_step_s; a clipped step does not shrink dt.
double StepSizeAfterAcceptance(double error_ratio, double trial_s, double dt_s, bool clipped, double max_step_s);

// The step size after a rejected trial step: the controller's reduction,
// clamp(0.9 err^(-1/3), 0.1, 0.9), when the Newton iteration converged (the
// error was too large), a quarter of the trial when it failed.
double StepSizeAfterRejection(bool newton_converged, double error_ratio, double trial_s);

// Why a rejected step ends the run; unset when a smaller step is tried.
// With a fixed time.dt there is no smaller step; with automatic steps the
// run ends when the next step would be below min_step_s.
std::optional<std::string> RejectionDivergence(bool adaptive, bool newton_converged, double trial_s, double next_dt_s,
                                               double min_step_s);

// A collapsed step size: steps so small, for so long, that the run could
// not reach its end within the step budget (SimulationOptions::max_steps).
// Every kWindowSteps accepted steps the pace of the last window projects the
// steps still needed; kSlowWindows windows in a row over budget end the run
// (a stiff instability, e.g. a gain far too high), within some thousands of
// steps instead of a hundred million. A passing transient of small steps
// (a contact) is shorter than that and resets the count.
class PaceWatch {
 public:
  static constexpr long kWindowSteps = 500;
  static constexpr int kSlowWindows = 8;

  // After accepted step number `steps` reaching t_s of a run to end_s;
  // why the run ends, or unset.
  std::optional<std::string> AfterStep(long steps, double t_s, double end_s, long max_steps);

 private:
  double window_start_s_ = 0.0;
  int slow_windows_ = 0;
};

// Why an obstacle contact ends the run: a penetration deeper than
// `blowup_ratio` of the local radius. Unset otherwise.
std::optional<std::string> ContactBlowUp(double penetration_ratio, double blowup_ratio);

}  // namespace octoarm::simulation
