// The six cases of the paper's Sec. V, each checked for
// what the paper says it shows. Distances and bearings are measured here
// from the output frames (closest point on the output polyline), not taken
// from the simulator's summary.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <vector>

#include "core/polyline.h"
#include "simulation/simulation.h"
#include "simulation/testing_cases.h"

namespace octoarm::simulation {
namespace {

Eigen::Vector2d Node(const ArmFrame& f, int i) { return {f.x_m[i], f.y_m[i]}; }

std::vector<Eigen::Vector2d> Centerline(const ArmFrame& f) {
  std::vector<Eigen::Vector2d> points;
  for (size_t i = 0; i < f.x_m.size(); ++i) points.push_back(Node(f, static_cast<int>(i)));
  return points;
}

// Distance from p to the frame's centerline polyline; *s_at the arc length.
double DistanceToArm(const ArmFrame& f, double length_m, const Eigen::Vector2d& p, double* s_at = nullptr) {
  const int n = static_cast<int>(f.x_m.size()) - 1;
  const PolylineProjection nearest = ProjectOntoPolyline(p, Centerline(f));
  if (s_at != nullptr) *s_at = (nearest.segment + nearest.fraction) * length_m / n;
  return nearest.distance;
}

// Arc length of the curvature peak over interior nodes.
double PeakArcLength(const ArmFrame& f, const std::vector<double>& s) {
  int best = 1;
  for (size_t i = 1; i + 1 < f.kappa_per_m.size(); ++i)
    if (std::abs(f.kappa_per_m[i]) > std::abs(f.kappa_per_m[best])) best = static_cast<int>(i);
  return s[best];
}

SimulationResult RunCase(const Scenario& s) {
  SimulationResult r = Simulate(s);
  std::printf("%s: %s\n", s.name.c_str(), r.summary.BriefReport().c_str());
  EXPECT_FALSE(r.summary.diverged) << r.summary.divergence_reason;
  EXPECT_NEAR(r.trajectory.frames.back().t_s, s.time.duration_s, 1e-12);
  return r;
}

// The target touches the arm when it lies within the local radius of the
// closest point: gamma(0.1 m) = 5.5 mm for the paper's taper (10 -> 1 mm).
TEST(TouchesTarget, WithinTheLocalRadiusAtTheClosestPoint) {
  const RodParameters rod = testing::PaperArm("touch").rod;
  EXPECT_TRUE(TouchesTarget(rod, 0.0, 0.1));
  EXPECT_TRUE(TouchesTarget(rod, 0.0054, 0.1));
  EXPECT_FALSE(TouchesTarget(rod, 0.0056, 0.1));
  EXPECT_TRUE(TouchesTarget(rod, 0.0099, 0.0));
  EXPECT_FALSE(TouchesTarget(rod, 0.0011, 0.2));
}

TEST(Cases, BendFormationReachesTheTarget) {
  const Scenario s = testing::BendFormation();
  const SimulationResult r = RunCase(s);
  const ArmFrame& last = r.trajectory.frames.back();
  const double d = DistanceToArm(last, s.rod.length_m, s.target->position_m);
  std::printf("bend formation: |rho(s_bar)| = %.3f mm at t = %.1f s\n", 1e3 * d, last.t_s);
  EXPECT_LT(d, 2e-3);  // Prop. 1(i).
  EXPECT_TRUE(r.summary.reached);
  // The arm curled toward the target (counter-clockwise): positive base curvature.
  EXPECT_GT(last.kappa_per_m[0], 0.0);
  // The part beyond s_bar stays passive: u vanishes a width past s_bar.
  for (size_t i = 0; i < r.trajectory.s_m.size(); ++i)
    if (r.trajectory.s_m[i] > last.s_bar_m + s.control->indicator_width_m) {
      EXPECT_EQ(last.u[i], 0.0);
    }
}

// The peak of |kappa| travels from near the base to the tip, and the arm
// ends pointing at `direction` (cos alpha(L) > 0.99, Prop. 1(ii)).
void ExpectBendPropagatesAndPoints(const SimulationResult& r, const Scenario& s) {
  const auto& frames = r.trajectory.frames;
  const double s0 = PeakArcLength(frames.front(), r.trajectory.s_m);
  double s_max = s0;
  for (const ArmFrame& f : frames) {
    // Until the bend has left the tip, the peak only moves distally (up to
    // one element of jitter).
    const double sp = PeakArcLength(f, r.trajectory.s_m);
    if (s_max < 0.95 * s.rod.length_m) {
      EXPECT_GE(sp, s_max - 2.0 * s.rod.length_m / s.rod.elements) << "t = " << f.t_s;
    }
    s_max = std::max(s_max, sp);
  }
  std::printf("%s: curvature peak from s = %.3f m to %.3f m\n", s.name.c_str(), s0, s_max);
  EXPECT_LT(s0, 0.07);
  EXPECT_GT(s_max, 0.18);
  const ArmFrame& last = frames.back();
  const int n = static_cast<int>(last.x_m.size()) - 1;
  const Eigen::Vector2d tangent(std::cos(last.theta_rad[n]), std::sin(last.theta_rad[n]));
  Eigen::Vector2d direction;
  if (s.target->AtInfinity()) {
    direction = Eigen::Vector2d(1.0, *s.target->at_infinity_slope).normalized();
  } else {
    direction = (s.target->position_m - Node(last, n)).normalized();
  }
  const double cos_alpha = tangent.dot(direction);
  std::printf("%s: cos alpha(L) = %.5f\n", s.name.c_str(), cos_alpha);
  EXPECT_GT(cos_alpha, 0.99);
}

TEST(Cases, BendPropagationEndsPointingAtTheTarget) {
  const Scenario s = testing::BendPropagation();
  const SimulationResult r = RunCase(s);
  ExpectBendPropagatesAndPoints(r, s);
  // Out of reach: the arm ends straight, s_bar at the tip.
  EXPECT_NEAR(r.trajectory.frames.back().s_bar_m, s.rod.length_m, 1e-9);
  EXPECT_FALSE(r.summary.reached);
}

TEST(Cases, TargetAtInfinityPropagatesTheBend) {
  const Scenario s = testing::TargetAtInfinity();
  const SimulationResult r = RunCase(s);
  ExpectBendPropagatesAndPoints(r, s);
  EXPECT_FALSE(r.summary.final_distance_to_target_m.has_value());
  EXPECT_FALSE(r.summary.reached);  // no point to reach
}

TEST(Cases, ObstacleIsPassedWithoutPenetration) {
  const Scenario s = testing::ObstacleCase();
  const SimulationResult r = RunCase(s);
  EXPECT_GT(r.summary.max_penetration_ratio, 0.0) << "the arm never touched the disc";
  EXPECT_LT(r.summary.max_penetration_ratio, 0.05);
  EXPECT_EQ(r.summary.warnings, 0);
  // Independently of the summary: no node is inside the disc at any frame.
  const Obstacle& disc = s.obstacles.front();
  for (const ArmFrame& f : r.trajectory.frames)
    for (size_t i = 0; i < f.x_m.size(); ++i)
      ASSERT_GT((Node(f, static_cast<int>(i)) - disc.center_m).norm(), disc.radius_m) << "t = " << f.t_s;
  const double d = DistanceToArm(r.trajectory.frames.back(), s.rod.length_m, s.target->position_m);
  std::printf("obstacle: |rho(s_bar)| = %.3f mm\n", 1e3 * d);
  EXPECT_LT(d, 2e-3);
}

// Where the centerline crosses the line through the disc centres a and b:
// the parameter u of each crossing (a + u (b - a)) and its arc length.
struct Crossing {
  double u = 0.0, s_m = 0.0;
};
std::vector<Crossing> LineCrossings(const ArmFrame& f, double length_m, const Eigen::Vector2d& a,
                                    const Eigen::Vector2d& b) {
  auto cross = [](const Eigen::Vector2d& p, const Eigen::Vector2d& q) { return p.x() * q.y() - p.y() * q.x(); };
  std::vector<Crossing> out;
  const int n = static_cast<int>(f.x_m.size()) - 1;
  for (int j = 0; j < n; ++j) {
    const Eigen::Vector2d p = Node(f, j), q = Node(f, j + 1);
    const double d1 = cross(b - a, p - a), d2 = cross(b - a, q - a);
    if (d1 == d2 || d1 * d2 > 0.0 || d2 == 0.0) continue;  // a node on the line counts once
    const double t = d1 / (d1 - d2);
    const Eigen::Vector2d x = p + t * (q - p);
    out.push_back({(x - a).dot(b - a) / (b - a).squaredNorm(), (j + t) * length_m / n});
  }
  return out;
}

// Deepest penetration of the centerline, thickened by the local radius, into
// the disc, relative to that radius (segment closest points, like the contact).
double PenetrationRatio(const ArmFrame& f, const Scenario& s, const Obstacle& disc) {
  const int n = static_cast<int>(f.x_m.size()) - 1;
  double worst = -std::numeric_limits<double>::infinity();
  for (int j = 0; j < n; ++j) {
    const SegmentProjection foot = ProjectOntoSegment(disc.center_m, Node(f, j), Node(f, j + 1));
    const double s_at = (j + foot.fraction) * s.rod.length_m / n;
    const double gamma = s.rod.base_radius_m + (s.rod.tip_radius_m - s.rod.base_radius_m) * s_at / s.rod.length_m;
    const double depth = disc.radius_m + gamma - std::sqrt(foot.squared_distance);
    worst = std::max(worst, depth / gamma);
  }
  return worst;
}

// Sec. V-A.4: the arm goes through the hole, not around the discs, and
// reaches the target beyond it. Every frame: the centerline crosses the line
// through the disc centres exactly once, and there inside the gap between the
// disc surfaces; the penetration (measured here) stays below 5 % of the local
// radius, and the arm does touch the discs. The distal part (beyond the
// crossing) holds s_bar and reaches the target (|rho(s_bar)| < 2 mm). The
// same arm without the discs would cross that line inside the left disc, so
// the discs really guide it.
TEST(Cases, HolePassesBetweenTheDiscs) {
  const Scenario s = testing::HoleCase();
  const SimulationResult r = RunCase(s);
  const Obstacle &left = s.obstacles[0], &right = s.obstacles[1];
  const Eigen::Vector2d a = left.center_m, b = right.center_m;
  const double span = (b - a).norm();
  const double u_lo = left.radius_m / span, u_hi = 1.0 - right.radius_m / span;  // the gap
  double max_pen = -1.0, u_min = 1.0, u_max = 0.0;
  for (const ArmFrame& f : r.trajectory.frames) {
    const std::vector<Crossing> c = LineCrossings(f, s.rod.length_m, a, b);
    ASSERT_EQ(c.size(), 1u) << "t = " << f.t_s;
    EXPECT_GT(c[0].u, u_lo) << "t = " << f.t_s;
    EXPECT_LT(c[0].u, u_hi) << "t = " << f.t_s;
    u_min = std::min(u_min, c[0].u);
    u_max = std::max(u_max, c[0].u);
    for (const Obstacle& disc : s.obstacles) max_pen = std::max(max_pen, PenetrationRatio(f, s, disc));
  }
  const ArmFrame& last = r.trajectory.frames.back();
  double s_bar = 0.0;
  const double d = DistanceToArm(last, s.rod.length_m, s.target->position_m, &s_bar);
  const double s_cross = LineCrossings(last, s.rod.length_m, a, b).front().s_m;
  std::printf(
      "hole: gap u in (%.3f, %.3f), crossings at u in [%.3f, %.3f] (s = %.4f m at the end), "
      "max penetration %.3f %% of the local radius (summary %.3f %%), |rho(s_bar)| = %.3f mm at s_bar = %.4f m\n",
      u_lo, u_hi, u_min, u_max, s_cross, 100.0 * max_pen, 100.0 * r.summary.max_penetration_ratio, 1e3 * d, s_bar);
  EXPECT_GT(max_pen, 0.0) << "the arm never touched a disc";
  EXPECT_LT(max_pen, 0.05);
  EXPECT_LT(r.summary.max_penetration_ratio, 0.05);
  EXPECT_EQ(r.summary.warnings, 0);
  EXPECT_GT(s_bar, s_cross);  // the part that reaches is the one beyond the hole
  EXPECT_LT(d, 2e-3);         // Prop. 1(i) beyond the hole

  Scenario free = s;
  free.obstacles.clear();
  const SimulationResult fr = Simulate(free);
  ASSERT_FALSE(fr.summary.diverged);
  const std::vector<Crossing> fc = LineCrossings(fr.trajectory.frames.back(), s.rod.length_m, a, b);
  ASSERT_EQ(fc.size(), 1u);
  const double x_free = (a + fc[0].u * (b - a)).x();
  std::printf("hole without the discs: crosses the centre line at x = %.4f m (left disc: %.4f .. %.4f m)\n", x_free,
              a.x() - left.radius_m, a.x() + left.radius_m);
  EXPECT_LT(std::abs(fc[0].u) * span, left.radius_m);  // where the left disc is
}

// Sec. V-B: the target starts above the mid-section and moves left at
// 0.2 m/s for 1 s. "Followed", measured from the frames: the distance from
// the target to the arm never exceeds its initial value after the start and
// has halved by the end; the closest point moves left with the target (most
// of the target's 0.2 m); s_bar moves toward the tip as the bend forms and
// propagates, and the curvature peak (the bend) travels distally, staying just
// beyond s_bar; the closest point's velocity points at the target (classical
// pursuit, Remark 2): its mean cosine with the line of sight is printed and
// asserted.
struct PursuitMetrics {
  double d0_m = 0.0, d_max_after_m = 0.0, d_final_m = 0.0;
  double closest_shift_m = 0.0;  // leftward displacement of r(s_bar)
  double s_bar0_m = 0.0, s_bar_final_m = 0.0, s_bar_min_m = 1.0;
  double peak_first_m = 0.0, peak_final_m = 0.0, peak_lag_median_m = 0.0;
  double pursuit_cos_mean = 0.0;
};

PursuitMetrics Pursuit(const Scenario& s, const SimulationResult& r) {
  const auto& frames = r.trajectory.frames;
  const double length = s.rod.length_m;
  const int n = s.rod.elements;
  PursuitMetrics m;
  std::vector<Eigen::Vector2d> closest;
  std::vector<double> s_bars, lags;
  for (const ArmFrame& f : frames) {
    double s_at = 0.0;
    const double d = DistanceToArm(f, length, f.target_m, &s_at);
    const double x = s_at / length * n;
    const int i = std::min(static_cast<int>(x), n - 1);
    closest.push_back(Node(f, i) + (x - i) * (Node(f, i + 1) - Node(f, i)));
    s_bars.push_back(s_at);
    if (&f == &frames.front()) m.d0_m = d;
    if (f.t_s >= 0.1) {
      m.d_max_after_m = std::max(m.d_max_after_m, d);
      m.s_bar_min_m = std::min(m.s_bar_min_m, s_at);
      // The bend: the |kappa| peak, once it has formed (t >= 0.1 s).
      const double peak = PeakArcLength(f, r.trajectory.s_m);
      if (m.peak_first_m == 0.0) m.peak_first_m = peak;
      m.peak_final_m = peak;
      lags.push_back(std::abs(peak - s_at));
    }
    m.d_final_m = d;
  }
  std::sort(lags.begin(), lags.end());
  m.peak_lag_median_m = lags[lags.size() / 2];
  m.s_bar0_m = s_bars.front();
  m.s_bar_final_m = s_bars.back();
  m.closest_shift_m = closest.front().x() - closest.back().x();
  // Classical pursuit: the closest point's velocity against the direction to
  // the target. s_bar jitters by up to 2 cm along the sharp bend from frame
  // to frame (the bend's outer corner is almost equidistant), so the velocity
  // is a central difference over +-5 frames (0.1 s).
  double sum = 0.0;
  int count = 0;
  const size_t half = 5;
  for (size_t k = half; k + half < frames.size(); ++k) {
    if (frames[k].t_s < 0.1) continue;
    const Eigen::Vector2d v = closest[k + half] - closest[k - half];
    const Eigen::Vector2d los = frames[k].target_m - closest[k];
    if (v.norm() == 0.0 || los.norm() == 0.0) continue;
    sum += v.normalized().dot(los.normalized());
    ++count;
  }
  m.pursuit_cos_mean = count > 0 ? sum / count : 0.0;
  std::printf(
      "%s (mu_tilde %.0f): distance %.1f mm at 0 s, max %.1f mm after 0.1 s, %.1f mm at %.1f s; closest point moved "
      "%.3f m left (target %.3f m); s_bar %.4f -> %.4f m (min %.4f after 0.1 s); bend (|kappa| peak) %.3f -> %.3f m, "
      "median %.1f mm from s_bar; mean cos(velocity of r(s_bar), line of sight) %.2f\n",
      s.name.c_str(), s.control->mu_tilde_per_m, 1e3 * m.d0_m, 1e3 * m.d_max_after_m, 1e3 * m.d_final_m,
      frames.back().t_s, m.closest_shift_m, std::abs(s.target->velocity_m_per_s.x()) * s.time.duration_s, m.s_bar0_m,
      m.s_bar_final_m, m.s_bar_min_m, m.peak_first_m, m.peak_final_m, 1e3 * m.peak_lag_median_m, m.pursuit_cos_mean);
  return m;
}

TEST(Cases, MovingTargetIsFollowed) {
  const Scenario s = testing::MovingTarget();
  const SimulationResult r = RunCase(s);
  for (const ArmFrame& f : r.trajectory.frames) EXPECT_NEAR(f.target_m.x(), s.target->PositionAt(f.t_s).x(), 1e-12);
  const PursuitMetrics m = Pursuit(s, r);
  const double target_shift = std::abs(s.target->velocity_m_per_s.x()) * s.time.duration_s;
  EXPECT_LT(m.d_max_after_m, m.d0_m);
  EXPECT_LT(m.d_final_m, 0.6 * m.d0_m);
  EXPECT_GT(m.closest_shift_m, 0.6 * target_shift);
  EXPECT_GT(m.s_bar_final_m - m.s_bar0_m, 0.05);  // toward the tip
  EXPECT_GT(m.s_bar_min_m, 0.05);                 // the target never gets behind the base
  // The bend travels toward the tip by more than the indicator's width.
  EXPECT_GT(m.peak_final_m - m.peak_first_m, s.control->indicator_width_m);
  EXPECT_LT(m.peak_lag_median_m, 0.01);  // the bend sits at s_bar (within the indicator width)
  EXPECT_GT(m.pursuit_cos_mean, 0.5);
  if (std::getenv("OCTOARM_PURSUIT_SWEEP") != nullptr) {
    for (double mu : {100.0, 150.0, 200.0, 250.0}) {
      for (double h : {0.05, 0.08, 0.1}) {
        Scenario v = s;
        v.control->mu_tilde_per_m = mu;
        v.target->position_m.y() = h;
        std::printf("height %.2f m: ", h);
        Pursuit(v, Simulate(v));
      }
    }
  }
}

}  // namespace
}  // namespace octoarm::simulation
