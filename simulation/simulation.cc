#include "simulation/simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <sstream>

#include "core/error.h"
#include "simulation/control.h"
#include "simulation/integrator.h"
#include "simulation/rod_model.h"
#include "simulation/step_control.h"

namespace octoarm::simulation {
namespace {

// Penetration beyond this fraction of the local radius violates the contact
// requirement (docs/simulation.md, the cases) and counts as a warning.
constexpr double kPenetrationWarningRatio = 0.05;

void CheckScenario(const Scenario& s) {
  const char* where = "scenario";
  if (s.rod.elements < 2) throw InputError(where, "rod.elements must be at least 2");
  if (!(s.rod.length_m > 0.0)) throw InputError(where, "rod.length must be positive");
  if (!(s.rod.base_radius_m > 0.0) || !(s.rod.tip_radius_m > 0.0))
    throw InputError(where, "rod radii must be positive");
  if (!(s.rod.density_kg_per_m3 > 0.0)) throw InputError(where, "rod.density must be positive");
  if (!(s.rod.youngs_modulus_pa > 0.0)) throw InputError(where, "rod.youngs_modulus must be positive");
  if (!(s.rod.damping >= 0.0)) throw InputError(where, "rod.damping must be non-negative");
  if (!(s.time.duration_s >= 0.0)) throw InputError(where, "time.duration must be non-negative");
  if (!(s.time.output_interval_s > 0.0)) throw InputError(where, "time.output_interval must be positive");
  if (s.time.dt_s.has_value() && !(*s.time.dt_s > 0.0)) throw InputError(where, "time.dt must be positive");
  if (!(s.time.tolerance > 0.0)) throw InputError(where, "time.tolerance must be positive");
  if (s.control.has_value() && !(s.control->indicator_width_m >= 0.0))
    throw InputError(where, "control.indicator_width must be non-negative");
}

// One output frame from the state (q, v) at time t, the base at `base`;
// `eval` is scratch.
ArmFrame MakeFrame(const RodModel& model, const BaseState& base, double t_s, const Eigen::VectorXd& q,
                   const Eigen::VectorXd& v, bool with_control, RodEval* eval) {
  ComputeKinematics(model, base, q, v, eval);
  ComputeControl(model, t_s, eval);
  const int n = model.n;
  ArmFrame f;
  f.t_s = t_s;
  f.x_m.resize(n + 1);
  f.y_m.resize(n + 1);
  f.vx_m_per_s.resize(n + 1);
  f.vy_m_per_s.resize(n + 1);
  for (int i = 0; i <= n; ++i) {
    f.x_m[i] = eval->position_m(0, i);
    f.y_m[i] = eval->position_m(1, i);
    f.vx_m_per_s[i] = eval->velocity_m_per_s(0, i);
    f.vy_m_per_s[i] = eval->velocity_m_per_s(1, i);
  }
  f.theta_rad = NodeAngles(model, base.angle_rad, q, NodeTip::kHalfElementTurn, eval->kappa_per_m[n - 1]);
  // Node k is couple point k (k = 0 the clamp cell's value); kappa(L) = 0.
  f.kappa_per_m.assign(eval->kappa_per_m.data(), eval->kappa_per_m.data() + n + 1);
  if (with_control) f.u.assign(eval->u_n_m.data(), eval->u_n_m.data() + n + 1);
  f.s_bar_m = eval->s_bar_m;
  f.target_m = eval->target_m.value_or(Eigen::Vector2d::Zero());
  f.has_target = eval->target_m.has_value();
  return f;
}

// The time loop of one run: the integrator, the step size and the summary
// it fills. Each attempted step is accepted or rejected; a step that ends
// the run records why in the summary (step_control.h has the rules).
class TimeLoop {
 public:
  TimeLoop(const RodModel& model, const Scenario& scenario, const SimulationOptions& options,
           std::chrono::steady_clock::time_point wall_start, SimulationSummary* summary)
      : model_(model),
        rod_(scenario.rod),
        options_(options),
        summary_(*summary),
        integrator_(model, Settings(scenario, options)),
        wall_start_(wall_start),
        with_control_(model.control.has_value() && model.target.has_value()),
        adaptive_(!scenario.time.dt_s.has_value()),
        interval_s_(scenario.time.output_interval_s),
        end_s_(scenario.time.duration_s),
        max_step_s_(options.max_step_s.value_or(interval_s_)),
        dt_s_(adaptive_ ? std::min(options.initial_step_s, max_step_s_) : *scenario.time.dt_s) {
    scratch_.Resize(model.n);
    summary_.min_step_s = std::numeric_limits<double>::infinity();
  }

  const TrBdf2Integrator& integrator() const { return integrator_; }

  // The output frame of the state (q, v) at t_s, the base moving at
  // `base_velocity` (the velocity the state was integrated with: at a kink
  // of the base's path, the one it arrived with).
  ArmFrame Frame(double t_s, const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::Vector2d& base_velocity) {
    BaseState base = model_.BaseAt(t_s);
    base.velocity_m_per_s = base_velocity;
    return MakeFrame(model_, base, t_s, q, v, with_control_, &scratch_);
  }

  // Sets the initial state; false (the run diverged) when it is not finite.
  bool Start(const Eigen::VectorXd& q0, const Eigen::VectorXd& v0) {
    // Initialize first: it also sets the state Finish reads.
    if (!integrator_.Initialize(0.0, q0, v0) || !q0.allFinite()) return Diverge(0.0, "non-finite initial state");
    return true;
  }

  // Integrates up to the output time t_out_s; false when the run diverged on the way.
  // Steps also end at the base tables' breakpoints.
  bool AdvanceTo(double t_out_s) {
    const double epsilon_s = 1e-12 * interval_s_;
    while (t_out_s - integrator_.t_s() > epsilon_s) {
      const double t_s = integrator_.t_s();
      const double stop_s = NextStop(t_s, t_out_s, model_.base_breakpoints_s, epsilon_s);
      if (!AttemptStep(NextTrialStep(stop_s - t_s, dt_s_, adaptive_))) return false;
      ReportProgress(false);
    }
    return true;
  }

  // Completes the summary from the last frame and the final state.
  void Finish(const ArmFrame& last) {
    summary_.simulated_s = summary_.diverged ? summary_.diverged_at_s : last.t_s;
    if (!std::isfinite(summary_.min_step_s)) summary_.min_step_s = 0.0;
    summary_.final_s_bar_m = last.s_bar_m;
    if (last.has_target) {
      double distance = 0.0;
      ComputeKinematics(model_, integrator_.base(), integrator_.q(), integrator_.v(), &scratch_);
      ClosestArcLength(scratch_.position_m, model_.h_m, last.target_m, &distance);
      summary_.final_distance_to_target_m = distance;
      summary_.reached = TouchesTarget(rod_, distance, summary_.final_s_bar_m);
    }
    summary_.wall_seconds = Elapsed();
    ReportProgress(true);
  }

 private:
  static IntegratorSettings Settings(const Scenario& scenario, const SimulationOptions& options) {
    IntegratorSettings settings;
    settings.tolerance_m = scenario.time.tolerance;
    settings.max_newton_iterations = options.max_newton_iterations;
    return settings;
  }

  // One attempted step; false when it ends the run.
  bool AttemptStep(const TrialStep& trial) {
    const StepStatus status = integrator_.Attempt(trial.dt_s, adaptive_);
    summary_.newton_iterations += integrator_.last_newton_iterations();
    if (status == StepStatus::kNonFinite) return Diverge(integrator_.t_s(), "non-finite state");
    const bool newton_ok = status == StepStatus::kAccepted;
    const double err = newton_ok ? integrator_.error_ratio() : std::numeric_limits<double>::infinity();
    if (newton_ok && (!adaptive_ || err <= 1.0)) return Accept(trial, err);
    return Reject(trial, newton_ok, err);
  }

  bool Accept(const TrialStep& trial, double err) {
    integrator_.Commit();
    ++summary_.steps;
    if (!trial.clipped) {
      summary_.min_step_s = std::min(summary_.min_step_s, trial.dt_s);
      summary_.max_step_s = std::max(summary_.max_step_s, trial.dt_s);
    }
    if (!CheckContact()) return false;
    if (adaptive_) dt_s_ = StepSizeAfterAcceptance(err, trial.dt_s, dt_s_, trial.clipped, max_step_s_);
    if (summary_.steps >= options_.max_steps) return Diverge(integrator_.t_s(), "step limit reached");
    if (adaptive_) {
      const auto collapse = pace_.AfterStep(summary_.steps, integrator_.t_s(), end_s_, options_.max_steps);
      if (collapse) return Diverge(integrator_.t_s(), *collapse);
    }
    return true;
  }

  bool Reject(const TrialStep& trial, bool newton_ok, double err) {
    ++summary_.rejected_steps;
    if (adaptive_) dt_s_ = StepSizeAfterRejection(newton_ok, err, trial.dt_s);
    const std::optional<std::string> reason =
        RejectionDivergence(adaptive_, newton_ok, trial.dt_s, dt_s_, options_.min_step_s);
    return reason ? Diverge(integrator_.t_s(), *reason) : true;
  }

  // Contact diagnostics at the end of an accepted step (the last Newton
  // evaluation); false on a contact blow-up.
  bool CheckContact() {
    if (model_.obstacles.empty()) return true;
    ComputeKinematics(model_, integrator_.base(), integrator_.q(), integrator_.v(), &scratch_);
    ComputeForces(model_, integrator_.v(), &scratch_);
    const double ratio = scratch_.max_penetration_ratio;
    summary_.max_penetration_ratio = std::max(summary_.max_penetration_ratio, ratio);
    if (ratio > kPenetrationWarningRatio) ++summary_.warnings;
    const std::optional<std::string> reason = ContactBlowUp(ratio, options_.blowup_penetration_ratio);
    return reason ? Diverge(integrator_.t_s(), *reason) : true;
  }

  // Records the divergence; returns false for the callers to pass on.
  bool Diverge(double t_s, const std::string& reason) {
    summary_.diverged = true;
    summary_.diverged_at_s = t_s;
    summary_.divergence_reason = reason;
    return false;
  }

  // At most once per progress_period_s of wall time, checked every 64 steps;
  // `last` reports unconditionally.
  void ReportProgress(bool last) {
    if (!options_.progress) return;
    if (last) {
      options_.progress(summary_.simulated_s, summary_.steps);
      return;
    }
    if ((summary_.steps & 63) != 0) return;
    const double now = Elapsed();
    if (now - last_progress_s_ < options_.progress_period_s) return;
    last_progress_s_ = now;
    options_.progress(integrator_.t_s(), summary_.steps);
  }

  double Elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
  }

  const RodModel& model_;
  const RodParameters& rod_;
  const SimulationOptions& options_;
  SimulationSummary& summary_;
  TrBdf2Integrator integrator_;
  RodEval scratch_;  // frames and diagnostics
  std::chrono::steady_clock::time_point wall_start_;
  bool with_control_;
  bool adaptive_;
  double interval_s_;
  double end_s_;
  PaceWatch pace_;
  double max_step_s_;
  double dt_s_;
  double last_progress_s_ = 0.0;
};

}  // namespace

void SimulationOptions::Check(const OptionsCheck& check) const {
  check.NonNegative("progress_period_s", progress_period_s)
      .Positive("contact_stiffness_n_per_m", contact_stiffness_n_per_m)
      .NonNegative("contact_damping_ratio", contact_damping_ratio)
      .Positive("blowup_penetration_ratio", blowup_penetration_ratio)
      .Positive("initial_step_s", initial_step_s)
      .Positive("min_step_s", min_step_s)
      .Require(min_step_s <= initial_step_s, "min_step_s", FormatNumber(min_step_s),
               "<= initial_step_s = " + FormatNumber(initial_step_s))
      .AtLeast("max_newton_iterations", max_newton_iterations, 1)
      .AtLeast("max_steps", static_cast<double>(max_steps), 1);
  if (max_step_s.has_value()) check.Positive("max_step_s", *max_step_s);
}

std::string SimulationSummary::BriefReport() const {
  std::ostringstream os;
  os.precision(4);
  os << "simulated " << simulated_s << " s in " << steps << " steps (" << rejected_steps << " rejected, "
     << newton_iterations << " Newton iterations), " << wall_seconds << " s wall";
  if (wall_seconds > 0.0) os << " (" << simulated_s / wall_seconds << "x real time)";
  if (max_penetration_ratio > 0.0) os << ", max penetration " << 100.0 * max_penetration_ratio << " % of radius";
  if (warnings > 0) os << ", " << warnings << " warnings";
  if (diverged) os << "; DIVERGED at t = " << diverged_at_s << " s (" << divergence_reason << ")";
  return os.str();
}

bool TouchesTarget(const RodParameters& rod, double distance_m, double s_bar_m) {
  return distance_m <= rod.RadiusAt(s_bar_m);
}

SimulationResult Simulate(const Scenario& scenario, const SimulationOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  options.Check();
  CheckScenario(scenario);

  RodModel model = RodModel::FromScenario(scenario);
  model.contact_stiffness_n_per_m = options.contact_stiffness_n_per_m;
  model.contact_damping_ratio = options.contact_damping_ratio;
  SimulationResult result;
  ArmTrajectory& trajectory = result.trajectory;
  trajectory.s_m = model.node_s_m;
  const double interval = scenario.time.output_interval_s;
  const long last_frame = LastOutputFrame(scenario.time.duration_s, interval);
  trajectory.frames.reserve(last_frame + 1);

  TimeLoop loop(model, scenario, options, wall_start, &result.summary);
  for (const auto& [name, values] : {std::pair{"initial_angles", &options.initial_angles_rad},
                                     std::pair{"initial_rates", &options.initial_rates_rad_per_s}}) {
    if (*values && (*values)->size() != model.n) {
      throw InputError("simulation options", std::string(name) +
                                                 ": must have rod.elements = " + std::to_string(model.n) +
                                                 " entries, got " + std::to_string((*values)->size()));
    }
  }
  const Eigen::VectorXd q0 = options.initial_angles_rad.value_or(model.InitialAngles(scenario.initial));
  // The arm starts at rest relative to its base: every element turns with
  // the base's angular velocity and, node 0 moving with the base, every node
  // has the rigid velocity u + omega x (r - r_0). A base moving at constant
  // velocity from t = 0 is then a Galilean boost of the arm at rest.
  const BaseState base0 = model.BaseAt(0.0);
  const Eigen::VectorXd v0 = options.initial_rates_rad_per_s.value_or(
      Eigen::VectorXd::Constant(model.n, model.base_motion.AngularVelocityAt(0.0)));
  trajectory.frames.push_back(loop.Frame(0.0, q0, v0, base0.velocity_m_per_s));
  if (loop.Start(q0, v0)) {
    for (long k = 1; k <= last_frame; ++k) {
      const double t_out = k * interval;
      if (!loop.AdvanceTo(t_out)) break;
      trajectory.frames.push_back(
          loop.Frame(t_out, loop.integrator().q(), loop.integrator().v(), loop.integrator().base().velocity_m_per_s));
    }
  }
  loop.Finish(trajectory.frames.back());
  return result;
}

}  // namespace octoarm::simulation
