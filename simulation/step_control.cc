#include "simulation/step_control.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace octoarm::simulation {

long LastOutputFrame(double duration_s, double interval_s) {
  return static_cast<long>(std::floor(duration_s / interval_s + 1e-9));
}

double NextStop(double t_s, double t_out_s, const std::vector<double>& breakpoints_s, double epsilon_s) {
  const auto next = std::upper_bound(breakpoints_s.begin(), breakpoints_s.end(), t_s + epsilon_s);
  if (next != breakpoints_s.end() && *next < t_out_s - epsilon_s) return *next;
  return t_out_s;
}

TrialStep NextTrialStep(double remaining_s, double dt_s, bool adaptive) {
  if (remaining_s <= dt_s) return {remaining_s, true};
  if (adaptive && remaining_s < 1.5 * dt_s) return {0.5 * remaining_s, true};
  return {dt_s, false};
}

double StepSizeAfterAcceptance(double error_ratio, double trial_s, double dt_s, bool clipped, double max_step_s) {
  const double factor = std::clamp(0.9 * std::pow(std::max(error_ratio, 1e-10), -1.0 / 3.0), 0.2, 4.0);
  const double proposal = std::min(trial_s * factor, max_step_s);
  const double dt = clipped ? std::max(dt_s, std::min(proposal, max_step_s)) : proposal;
  return std::min(dt, max_step_s);
}

double StepSizeAfterRejection(bool newton_converged, double error_ratio, double trial_s) {
  return newton_converged ? trial_s * std::clamp(0.9 * std::pow(error_ratio, -1.0 / 3.0), 0.1, 0.9) : 0.25 * trial_s;
}

std::optional<std::string> RejectionDivergence(bool adaptive, bool newton_converged, double trial_s, double next_dt_s,
                                               double min_step_s) {
  std::ostringstream os;
  if (!adaptive) {
    os << "Newton iteration failed at the fixed time step " << trial_s << " s; leave time.dt unset for automatic steps";
    return os.str();
  }
  if (!(next_dt_s < min_step_s)) return std::nullopt;
  os << "step size underflow (dt < " << min_step_s << " s" << (newton_converged ? "" : ", Newton iteration failing")
     << ")";
  return os.str();
}

std::optional<std::string> PaceWatch::AfterStep(long steps, double t_s, double end_s, long max_steps) {
  if (steps % kWindowSteps != 0) return std::nullopt;
  const double advanced_s = t_s - window_start_s_;
  window_start_s_ = t_s;
  const double mean_step_s = advanced_s / kWindowSteps;
  const double projected = steps + (end_s - t_s) / mean_step_s;
  slow_windows_ = mean_step_s > 0 && projected <= static_cast<double>(max_steps) ? 0 : slow_windows_ + 1;
  if (slow_windows_ < kSlowWindows) return std::nullopt;
  std::ostringstream os;
  os << "step size collapse (mean step " << mean_step_s << " s over the last " << kSlowWindows * kWindowSteps
     << " steps: the end would take about " << projected << " steps, more than the " << max_steps << " allowed)";
  return os.str();
}

std::optional<std::string> ContactBlowUp(double penetration_ratio, double blowup_ratio) {
  if (!(penetration_ratio > blowup_ratio)) return std::nullopt;
  std::ostringstream os;
  os << "contact blow-up: penetration " << penetration_ratio << " of the local radius";
  return os.str();
}

}  // namespace octoarm::simulation
