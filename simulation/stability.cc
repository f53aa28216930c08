#include "simulation/stability.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.h"
#include "simulation/control.h"
#include "simulation/equilibrium.h"
#include "simulation/integrator.h"
#include "simulation/simulation.h"

namespace octoarm::simulation {
namespace {

// The scenario the analysis linearises: obstacles ignored (equilibrium.h).
Scenario WithoutObstacles(Scenario scenario) {
  scenario.obstacles.clear();
  return scenario;
}

// a(q, v) at t = 0, the integrator's own right-hand side.
class RightHandSide {
 public:
  explicit RightHandSide(const Scenario& scenario)
      : model_(RodModel::FromScenario(scenario)), integrator_(model_, IntegratorSettings{}) {}

  const RodModel& model() const { return model_; }

  // False when the acceleration is not finite.
  bool Evaluate(const Eigen::VectorXd& q, const Eigen::VectorXd& v, Eigen::VectorXd* a) {
    if (!integrator_.Initialize(0.0, q, v)) return false;
    *a = integrator_.acceleration();
    return true;
  }

  // da/dq (or da/dv when `by_rate`) by central differences at (q, v).
  bool Jacobian(const Eigen::VectorXd& q, const Eigen::VectorXd& v, bool by_rate, double step, Eigen::MatrixXd* j) {
    const int n = model_.n;
    j->resize(n, n);
    Eigen::VectorXd plus, minus, qq = q, vv = v;
    for (int k = 0; k < n; ++k) {
      Eigen::VectorXd& x = by_rate ? vv : qq;
      const double saved = x[k];
      x[k] = saved + step;
      if (!Evaluate(qq, vv, &plus)) return false;
      x[k] = saved - step;
      if (!Evaluate(qq, vv, &minus)) return false;
      x[k] = saved;
      j->col(k) = (plus - minus) / (2.0 * step);
    }
    return true;
  }

  bool System(const Eigen::VectorXd& q, const StabilityOptions& options, Eigen::MatrixXd* system) {
    const int n = model_.n;
    const Eigen::VectorXd rest = Eigen::VectorXd::Zero(n);
    Eigen::MatrixXd k, c;
    if (!Jacobian(q, rest, false, options.angle_step_rad, &k) ||
        !Jacobian(q, rest, true, options.rate_step_rad_per_s, &c))
      return false;
    system->setZero(2 * n, 2 * n);
    system->topRightCorner(n, n).setIdentity();
    system->bottomLeftCorner(n, n) = k;
    system->bottomRightCorner(n, n) = c;
    return true;
  }

 private:
  RodModel model_;
  TrBdf2Integrator integrator_;
};

// The continuous equilibrium's angles at the element centres: Newton's start.
Eigen::VectorXd EquilibriumGuess(const Scenario& scenario) {
  const EquilibriumSolution solution = SolveEquilibrium(scenario);
  const int n = scenario.rod.elements;
  Eigen::VectorXd q(n);
  for (int j = 0; j < n; ++j) q[j] = 0.5 * (solution.theta_rad[j] + solution.theta_rad[j + 1]);
  return q;
}

// Node positions of element angles q from the clamp at the origin.
Eigen::Matrix2Xd NodePositions(const Eigen::VectorXd& q, double h_m) {
  Eigen::Matrix2Xd r = Eigen::Matrix2Xd::Zero(2, q.size() + 1);
  for (int j = 0; j < q.size(); ++j) r.col(j + 1) = r.col(j) + h_m * Eigen::Vector2d(std::cos(q[j]), std::sin(q[j]));
  return r;
}

}  // namespace

void StabilityOptions::Check(const OptionsCheck& check) const {
  check.Positive("angle_step_rad", angle_step_rad)
      .Positive("rate_step_rad_per_s", rate_step_rad_per_s)
      .Positive("equilibrium_tolerance_rad", equilibrium_tolerance_rad)
      .AtLeast("max_newton_iterations", max_newton_iterations, 1)
      .AtLeast("reported_modes", reported_modes, 1);
}

double StabilityMode::FrequencyHz() const { return std::abs(eigenvalue.imag()) / (2.0 * std::numbers::pi); }

double StabilityMode::DampingRatio() const {
  const double magnitude = std::abs(eigenvalue);
  return magnitude > 0.0 ? -eigenvalue.real() / magnitude : 0.0;
}

void RequireEquilibrium(const Scenario& scenario, const std::string& where) {
  if (scenario.base_motion && (!scenario.base_motion->angle.empty() || !scenario.base_motion->position.empty())) {
    throw InputError(where, "base_motion: a driven base has no equilibrium; stability needs a fixed clamp");
  }
  if (scenario.target && !scenario.target->AtInfinity() && scenario.target->velocity_m_per_s.norm() > 0.0) {
    throw InputError(where, "target.velocity: a moving target has no equilibrium; stability needs a fixed target");
  }
}

StabilityAnalysis AnalyseStability(const Scenario& input, const StabilityOptions& options) {
  options.Check();
  RequireEquilibrium(input, "scenario");
  const Scenario scenario = WithoutObstacles(input);
  RightHandSide rhs(scenario);
  const int n = rhs.model().n;
  StabilityAnalysis analysis;
  analysis.obstacles_ignored = !input.obstacles.empty();

  // Newton on a(q, 0) = 0, halving a step that does not lower |a|.
  const Eigen::VectorXd rest = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd q = EquilibriumGuess(scenario), a, a_try;
  Eigen::MatrixXd k;
  if (!rhs.Evaluate(q, rest, &a)) {
    analysis.message = "the acceleration is not finite at the continuous equilibrium";
    return analysis;
  }
  for (int iteration = 1; iteration <= options.max_newton_iterations && !analysis.converged; ++iteration) {
    analysis.newton_iterations = iteration;
    if (!rhs.Jacobian(q, rest, false, options.angle_step_rad, &k)) break;
    const Eigen::VectorXd delta = k.partialPivLu().solve(-a);
    if (!delta.allFinite()) break;
    double step = 1.0;
    while (true) {
      const Eigen::VectorXd q_try = q + step * delta;
      const bool finite = rhs.Evaluate(q_try, rest, &a_try);
      if ((finite && a_try.norm() <= a.norm()) || step < 1.0 / 64) {
        if (!finite) break;
        q = q_try;
        a = a_try;
        break;
      }
      step *= 0.5;
    }
    analysis.converged = step * delta.cwiseAbs().maxCoeff() < options.equilibrium_tolerance_rad;
  }
  analysis.equilibrium_angles_rad = q;
  analysis.residual_rad_per_s2 = a.cwiseAbs().maxCoeff();
  if (!analysis.converged) {
    analysis.message = "Newton on the discrete equilibrium did not converge in " +
                       std::to_string(analysis.newton_iterations) + " iterations";
    return analysis;
  }
  if (scenario.target && !scenario.target->AtInfinity()) {
    analysis.s_bar_m =
        ClosestArcLength(NodePositions(q, rhs.model().h_m), rhs.model().h_m, scenario.target->position_m);
  } else if (scenario.target) {
    analysis.s_bar_m = scenario.rod.length_m;
  }

  Eigen::MatrixXd system;
  if (!rhs.System(q, options, &system)) {
    analysis.converged = false;
    analysis.message = "the acceleration is not finite near the equilibrium";
    return analysis;
  }
  const Eigen::EigenSolver<Eigen::MatrixXd> eigen(system, true);
  std::vector<int> order;
  for (int i = 0; i < 2 * n; ++i) {
    if (eigen.eigenvalues()[i].imag() >= 0.0) order.push_back(i);
  }
  std::sort(order.begin(), order.end(),
            [&](int x, int y) { return eigen.eigenvalues()[x].real() > eigen.eigenvalues()[y].real(); });
  for (std::size_t rank = 0; rank < order.size(); ++rank) {
    StabilityMode mode;
    mode.eigenvalue = eigen.eigenvalues()[order[rank]];
    if (static_cast<int>(rank) < options.reported_modes) {
      mode.theta = eigen.eigenvectors().col(order[rank]).head(n);
      Eigen::Index largest = 0;
      mode.theta.cwiseAbs().maxCoeff(&largest);
      mode.theta /= mode.theta[largest];
    }
    analysis.modes.push_back(std::move(mode));
  }
  return analysis;
}

StabilityBoundary BisectStabilityBoundary(const std::function<StabilityAnalysis(double)>& analyse, double stable_value,
                                          double unstable_value, double tolerance) {
  StabilityBoundary boundary;
  double stable = stable_value, unstable = unstable_value;
  while (std::abs(unstable - stable) > tolerance) {
    const double middle = 0.5 * (stable + unstable);
    const StabilityAnalysis analysis = analyse(middle);
    ++boundary.analyses;
    if (!analysis.converged)
      throw InputError("stability", "no equilibrium at " + FormatNumber(middle) + ": " + analysis.message);
    if (analysis.Stable()) {
      stable = middle;
    } else {
      unstable = middle;
      boundary.mode = analysis.Leading();
    }
  }
  if (boundary.analyses == 0 || boundary.mode.theta.size() == 0) {
    const StabilityAnalysis analysis = analyse(unstable);
    ++boundary.analyses;
    if (analysis.converged) boundary.mode = analysis.Leading();
  }
  boundary.value = 0.5 * (stable + unstable);
  return boundary;
}

DynamicCheck CheckDynamically(const Scenario& input, const StabilityAnalysis& analysis, double duration_s,
                              double perturbation_rad) {
  if (!analysis.converged || analysis.modes.empty() || analysis.Leading().theta.size() == 0) {
    throw InputError("stability", "a dynamic check needs a converged analysis with its leading mode");
  }
  Scenario scenario = WithoutObstacles(input);
  scenario.time.duration_s = duration_s;
  scenario.time.output_interval_s = std::min(0.01, duration_s / 8);
  // The mode's own solution Re(e^{lambda t} phi) at t = 0: angles Re(phi),
  // rates Re(lambda phi), so no other mode is excited to first order.
  const StabilityMode& lead = analysis.Leading();
  const double scale = perturbation_rad / lead.theta.real().cwiseAbs().maxCoeff();
  SimulationOptions options;
  options.initial_angles_rad = analysis.equilibrium_angles_rad + scale * lead.theta.real();
  options.initial_rates_rad_per_s = scale * (lead.eigenvalue * lead.theta).real();
  const SimulationResult run = Simulate(scenario, options);

  DynamicCheck check;
  check.duration_s = duration_s;
  check.perturbation_rad = perturbation_rad;
  check.diverged = run.summary.diverged;
  const double angular_frequency = analysis.Leading().eigenvalue.imag();
  const double period_s = angular_frequency > 1e-9 ? 2.0 * std::numbers::pi / angular_frequency : 1.0;
  check.window_s = std::clamp(1.5 * period_s, std::min(0.5, duration_s / 4), duration_s / 4);
  const double h = scenario.rod.length_m / scenario.rod.elements;
  const Eigen::Matrix2Xd equilibrium = NodePositions(analysis.equilibrium_angles_rad, h);
  const double end_s = run.trajectory.frames.back().t_s;
  for (const ArmFrame& frame : run.trajectory.frames) {
    double sum = 0.0;
    for (int i = 0; i < equilibrium.cols(); ++i) {
      sum += (Eigen::Vector2d(frame.x_m[i], frame.y_m[i]) - equilibrium.col(i)).squaredNorm();
    }
    const double deviation = std::sqrt(sum / equilibrium.cols());
    if (frame.t_s <= check.window_s) check.early_amplitude_m = std::max(check.early_amplitude_m, deviation);
    if (frame.t_s >= end_s - check.window_s) check.late_amplitude_m = std::max(check.late_amplitude_m, deviation);
  }
  if (check.early_amplitude_m > 0.0 && check.late_amplitude_m > 0.0 && end_s > check.window_s) {
    check.growth_rate_per_s = std::log(check.late_amplitude_m / check.early_amplitude_m) / (end_s - check.window_s);
  }
  return check;
}

}  // namespace octoarm::simulation
