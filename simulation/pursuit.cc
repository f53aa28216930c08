#include "simulation/pursuit.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/polyline.h"

namespace octoarm::simulation {
namespace {

double Wrap(double angle) { return std::remainder(angle, 2 * M_PI); }

// The target's position and velocity at t: linear between samples.
struct TargetState {
  Eigen::Vector2d position, velocity;
};
TargetState TargetAt(const PlanePath& target, double t) {
  const std::vector<double>& times = target.t_s;
  std::size_t i = static_cast<std::size_t>(std::upper_bound(times.begin(), times.end(), t) - times.begin());
  i = std::clamp<std::size_t>(i, 1, times.size() - 1);
  const double dt = times[i] - times[i - 1];
  const Eigen::Vector2d velocity = (target.position_m[i] - target.position_m[i - 1]) / dt;
  return {target.position_m[i - 1] + (t - times[i - 1]) * velocity, velocity};
}

}  // namespace

void PursuitOptions::Check(const OptionsCheck& check) const {
  check.Positive("chi_per_s", chi_per_s).AtLeast("substeps", substeps, 1);
}

PlanePath Pursue(PursuitLaw law, const Eigen::Vector2d& start, double heading_rad, double speed_m_per_s,
                 const PlanePath& target, const PursuitOptions& options) {
  options.Check();
  if (target.t_s.size() < 2) throw InputError("pursuit", "the target path has fewer than 2 samples");
  const double v = speed_m_per_s;
  // State (x, y, heading); the steering rate of the law at time t.
  auto rate = [&](double t, const Eigen::Vector3d& state) {
    const TargetState aim = TargetAt(target, t);
    const Eigen::Vector2d line = aim.position - state.head<2>();
    const double sigma = line.norm();
    const double v_target = aim.velocity.norm();
    double u = 0;
    if (sigma > 1e-12) {
      const double los = std::atan2(line.y(), line.x());
      const double phi = Wrap(los - state.z());
      const double psi = v_target > 0 ? Wrap(los + M_PI - std::atan2(aim.velocity.y(), aim.velocity.x())) : 0.0;
      const double cross = v * std::sin(phi) + v_target * std::sin(psi);
      u = law == PursuitLaw::kMotionCamouflage ? options.chi_per_s * cross / v
                                               : options.chi_per_s * std::sin(phi) + cross / sigma;
    }
    return Eigen::Vector3d(v * std::cos(state.z()), v * std::sin(state.z()), u);
  };
  PlanePath path;
  Eigen::Vector3d state(start.x(), start.y(), heading_rad);
  path.t_s.push_back(target.t_s.front());
  path.position_m.push_back(start);
  for (std::size_t k = 1; k < target.t_s.size(); ++k) {
    const double h = (target.t_s[k] - target.t_s[k - 1]) / options.substeps;
    double t = target.t_s[k - 1];
    for (int i = 0; i < options.substeps; ++i, t += h) {
      const Eigen::Vector3d k1 = rate(t, state);
      const Eigen::Vector3d k2 = rate(t + h / 2, state + h / 2 * k1);
      const Eigen::Vector3d k3 = rate(t + h / 2, state + h / 2 * k2);
      const Eigen::Vector3d k4 = rate(t + h, state + h * k3);
      state += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    path.t_s.push_back(target.t_s[k]);
    path.position_m.push_back(state.head<2>());
  }
  return path;
}

double DiscreteFrechetDistance(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b) {
  if (a.empty() || b.empty()) return std::numeric_limits<double>::infinity();
  // c(i, j): the shortest leash over a[0..i] and b[0..j], row by row.
  std::vector<double> previous(b.size()), current(b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (std::size_t j = 0; j < b.size(); ++j) {
      const double d = (a[i] - b[j]).norm();
      double reach;
      if (i == 0 && j == 0) {
        reach = d;
      } else if (i == 0) {
        reach = std::max(current[j - 1], d);
      } else if (j == 0) {
        reach = std::max(previous[j], d);
      } else {
        reach = std::max(std::min({previous[j], previous[j - 1], current[j - 1]}), d);
      }
      current[j] = reach;
    }
    std::swap(previous, current);
  }
  return previous.back();
}

PathAgreement ComparePaths(const PlanePath& reference, const PlanePath& other) {
  PathAgreement agreement;
  const std::size_t n = std::min(reference.position_m.size(), other.position_m.size());
  for (std::size_t k = 0; k < n; ++k) {
    const double d = (reference.position_m[k] - other.position_m[k]).norm();
    agreement.mean_distance_m += d / static_cast<double>(n);
    agreement.max_distance_m = std::max(agreement.max_distance_m, d);
  }
  agreement.frechet_distance_m = DiscreteFrechetDistance(reference.position_m, other.position_m);
  return agreement;
}

PursuitAnalysis AnalysePursuit(const ArmTrajectory& trajectory, const PursuitOptions& options) {
  options.Check();
  if (trajectory.frames.size() < 2) throw InputError("", "fewer than 2 frames: no path to compare");
  PursuitAnalysis analysis;
  for (const ArmFrame& frame : trajectory.frames) {
    if (!frame.has_target) throw InputError("", "no point target in the frames (s_bar and target are missing)");
    analysis.s_bar.t_s.push_back(frame.t_s);
    analysis.s_bar.position_m.push_back(PointAtArclength(trajectory.s_m, frame, frame.s_bar_m));
    analysis.target.t_s.push_back(frame.t_s);
    analysis.target.position_m.push_back(frame.target_m);
  }
  const std::vector<Eigen::Vector2d>& path = analysis.s_bar.position_m;
  const double length = PolylineLength(path);
  const double duration = analysis.s_bar.t_s.back() - analysis.s_bar.t_s.front();
  if (!(length > 0) || !(duration > 0)) throw InputError("", "the closest point does not move: no path to compare");
  analysis.speed_m_per_s = length / duration;
  // The heading of the path where it first moves.
  for (std::size_t k = 1; k < path.size(); ++k) {
    const Eigen::Vector2d step = path[k] - path[0];
    if (step.norm() > 1e-9 * length) {
      analysis.initial_heading_rad = std::atan2(step.y(), step.x());
      break;
    }
  }
  for (const PursuitLaw law : {PursuitLaw::kClassicalPursuit, PursuitLaw::kMotionCamouflage}) {
    PlanePath pursuer =
        Pursue(law, path.front(), analysis.initial_heading_rad, analysis.speed_m_per_s, analysis.target, options);
    const PathAgreement agreement = ComparePaths(analysis.s_bar, pursuer);
    if (law == PursuitLaw::kClassicalPursuit) {
      analysis.classical_pursuit = std::move(pursuer);
      analysis.classical_agreement = agreement;
    } else {
      analysis.motion_camouflage = std::move(pursuer);
      analysis.camouflage_agreement = agreement;
    }
  }
  return analysis;
}

}  // namespace octoarm::simulation
