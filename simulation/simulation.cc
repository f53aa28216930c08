#include "simulation/simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "core/error.h"
#include "simulation/control.h"
#include "simulation/integrator.h"
#include "simulation/rod_model.h"

namespace octoarm::simulation {
namespace {

// Penetration beyond this fraction of the local radius violates the issue's
// contact requirement and counts as a warning.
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

// One output frame from the state (q, v) at time t; `eval` is scratch.
ArmFrame MakeFrame(const RodModel& model, double t_s, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                   bool with_control, RodEval* eval) {
  ComputeKinematics(model, q, v, eval);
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
  f.theta_rad = NodeAngles(model, q, NodeTip::kHalfElementTurn, eval->kappa_per_m[n - 1]);
  // Node k is couple point k (k = 0 the clamp cell's value); kappa(L) = 0.
  f.kappa_per_m.assign(eval->kappa_per_m.data(), eval->kappa_per_m.data() + n + 1);
  if (with_control) f.u.assign(eval->u_n_m.data(), eval->u_n_m.data() + n + 1);
  f.s_bar_m = eval->s_bar_m;
  f.target_m = eval->target_m.value_or(Eigen::Vector2d::Zero());
  f.has_target = eval->target_m.has_value();
  return f;
}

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

SimulationResult Simulate(const Scenario& scenario, const SimulationOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  options.Check();
  CheckScenario(scenario);

  RodModel model = RodModel::FromScenario(scenario);
  model.contact_stiffness_n_per_m = options.contact_stiffness_n_per_m;
  model.contact_damping_ratio = options.contact_damping_ratio;
  const bool with_control = model.control.has_value() && model.target.has_value();

  SimulationResult result;
  SimulationSummary& summary = result.summary;
  ArmTrajectory& trajectory = result.trajectory;
  trajectory.s_m = model.node_s_m;

  const double interval = scenario.time.output_interval_s;
  const long last_frame = static_cast<long>(std::floor(scenario.time.duration_s / interval + 1e-9));
  trajectory.frames.reserve(last_frame + 1);

  IntegratorSettings settings;
  settings.tolerance_m = scenario.time.tolerance;
  settings.max_newton_iterations = options.max_newton_iterations;
  TrBdf2Integrator integrator(model, settings);
  RodEval frame_eval;
  frame_eval.Resize(model.n);

  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  };
  auto diverge = [&](double t_s, const std::string& reason) {
    summary.diverged = true;
    summary.diverged_at_s = t_s;
    summary.divergence_reason = reason;
  };

  const Eigen::VectorXd q0 = model.InitialAngles(scenario.initial);
  const Eigen::VectorXd v0 = Eigen::VectorXd::Zero(model.n);
  trajectory.frames.push_back(MakeFrame(model, 0.0, q0, v0, with_control, &frame_eval));
  // Initialize first: it also sets the state the summary reads below.
  if (!integrator.Initialize(0.0, q0, v0) || !q0.allFinite()) diverge(0.0, "non-finite initial state");

  const bool adaptive = !scenario.time.dt_s.has_value();
  const double max_step = options.max_step_s.value_or(interval);
  double dt = adaptive ? std::min(options.initial_step_s, max_step) : *scenario.time.dt_s;
  summary.min_step_s = std::numeric_limits<double>::infinity();
  double last_progress = 0.0;

  for (long k = 1; k <= last_frame && !summary.diverged; ++k) {
    const double t_out = k * interval;
    while (!summary.diverged) {
      const double remaining = t_out - integrator.t_s();
      if (remaining <= 1e-12 * interval) break;
      // Land on the output time: the last step takes the rest, and a rest of
      // up to 1.5 dt is split in two so no sliver step follows.
      double trial = dt;
      bool clipped = false;
      if (remaining <= trial) {
        trial = remaining;
        clipped = true;
      } else if (adaptive && remaining < 1.5 * trial) {
        trial = 0.5 * remaining;
        clipped = true;
      }
      const StepStatus status = integrator.Attempt(trial, adaptive);
      summary.newton_iterations += integrator.last_newton_iterations();
      if (status == StepStatus::kNonFinite) {
        diverge(integrator.t_s(), "non-finite state");
        break;
      }
      const bool newton_ok = status == StepStatus::kAccepted;
      const double err = newton_ok ? integrator.error_ratio() : std::numeric_limits<double>::infinity();
      if (newton_ok && (!adaptive || err <= 1.0)) {
        integrator.Commit();
        ++summary.steps;
        if (!clipped) {
          summary.min_step_s = std::min(summary.min_step_s, trial);
          summary.max_step_s = std::max(summary.max_step_s, trial);
        }
        // Contact diagnostics at the end of the step (the last Newton evaluation).
        ComputeKinematics(model, integrator.q(), integrator.v(), &frame_eval);
        if (!model.obstacles.empty()) {
          ComputeForces(model, integrator.v(), &frame_eval);
          summary.max_penetration_ratio = std::max(summary.max_penetration_ratio, frame_eval.max_penetration_ratio);
          if (frame_eval.max_penetration_ratio > kPenetrationWarningRatio) ++summary.warnings;
          if (frame_eval.max_penetration_ratio > options.blowup_penetration_ratio) {
            std::ostringstream os;
            os << "contact blow-up: penetration " << frame_eval.max_penetration_ratio << " of the local radius";
            diverge(integrator.t_s(), os.str());
            break;
          }
        }
        if (adaptive) {
          // Step-size controller for a second-order method (error ~ dt^3).
          const double factor = std::clamp(0.9 * std::pow(std::max(err, 1e-10), -1.0 / 3.0), 0.2, 4.0);
          const double proposal = std::min(trial * factor, max_step);
          dt = clipped ? std::max(dt, std::min(proposal, max_step)) : proposal;
          dt = std::min(dt, max_step);
        }
        if (summary.steps >= options.max_steps) {
          diverge(integrator.t_s(), "step limit reached");
          break;
        }
      } else {
        ++summary.rejected_steps;
        if (!adaptive) {
          std::ostringstream os;
          os << "Newton iteration failed at the fixed time step " << trial
             << " s; leave time.dt unset for automatic steps";
          diverge(integrator.t_s(), os.str());
          break;
        }
        dt = newton_ok ? trial * std::clamp(0.9 * std::pow(err, -1.0 / 3.0), 0.1, 0.9) : 0.25 * trial;
        if (dt < options.min_step_s) {
          std::ostringstream os;
          os << "step size underflow (dt < " << options.min_step_s << " s"
             << (newton_ok ? "" : ", Newton iteration failing") << ")";
          diverge(integrator.t_s(), os.str());
          break;
        }
      }
      if (options.progress && (summary.steps & 63) == 0) {
        const double now = elapsed();
        if (now - last_progress >= options.progress_period_s) {
          last_progress = now;
          options.progress(integrator.t_s(), summary.steps);
        }
      }
    }
    if (summary.diverged) break;
    trajectory.frames.push_back(MakeFrame(model, t_out, integrator.q(), integrator.v(), with_control, &frame_eval));
  }

  summary.simulated_s = summary.diverged ? summary.diverged_at_s : trajectory.frames.back().t_s;
  if (!std::isfinite(summary.min_step_s)) summary.min_step_s = 0.0;
  const ArmFrame& last = trajectory.frames.back();
  summary.final_s_bar_m = last.s_bar_m;
  if (last.has_target) {
    double distance = 0.0;
    ComputeKinematics(model, integrator.q(), integrator.v(), &frame_eval);
    ClosestArcLength(frame_eval.position_m, model.h_m, last.target_m, &distance);
    summary.final_distance_to_target_m = distance;
  }
  summary.wall_seconds = elapsed();
  if (options.progress) options.progress(summary.simulated_s, summary.steps);
  return result;
}

}  // namespace octoarm::simulation
