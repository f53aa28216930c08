#include "compare/figures.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace octoarm::compare {
namespace {

const ArmFrame& NearestFrame(const ArmTrajectory& arm, double t_s) {
  return *std::min_element(arm.frames.begin(), arm.frames.end(), [&](const ArmFrame& a, const ArmFrame& b) {
    return std::abs(a.t_s - t_s) < std::abs(b.t_s - t_s);
  });
}

// The outline's two edges r +- gamma n at the frame's nodes (n the left normal).
struct Outline {
  std::vector<Eigen::Vector2d> left, right;
};
Outline OutlineOf(const ArmFrame& frame, const std::vector<double>& s_m, const RodParameters& rod) {
  Outline outline;
  for (std::size_t i = 0; i < frame.x_m.size(); ++i) {
    const Eigen::Vector2d r(frame.x_m[i], frame.y_m[i]);
    const Eigen::Vector2d normal(-std::sin(frame.theta_rad[i]), std::cos(frame.theta_rad[i]));
    const double radius = rod.RadiusAt(s_m[i]);
    outline.left.push_back(r + radius * normal);
    outline.right.push_back(r - radius * normal);
  }
  return outline;
}

}  // namespace

std::vector<double> EvenInstants(const ArmTrajectory& arm, int count) {
  std::vector<double> times;
  if (arm.frames.empty() || count < 1) return times;
  const double t0 = arm.frames.front().t_s, t1 = arm.frames.back().t_s;
  for (int k = 0; k < count; ++k) times.push_back(count == 1 ? t0 : t0 + k * (t1 - t0) / (count - 1));
  return times;
}

std::string ArmSnapshotsSvg(const ArmScene& scene) {
  const double width = 420, height = 360, margin = 30, top = 30;
  if (scene.arm == nullptr || scene.arm->frames.empty()) return "";
  const ArmTrajectory& arm = *scene.arm;
  std::vector<const ArmFrame*> frames;
  for (double t : scene.times_s) frames.push_back(&NearestFrame(arm, t));

  // Bounds of everything drawn.
  double x0 = std::numeric_limits<double>::max(), x1 = -x0, y0 = x0, y1 = -x0;
  auto include = [&](const Eigen::Vector2d& p, double pad) {
    x0 = std::min(x0, p.x() - pad), x1 = std::max(x1, p.x() + pad);
    y0 = std::min(y0, p.y() - pad), y1 = std::max(y1, p.y() + pad);
  };
  std::vector<Outline> outlines;
  double u_scale = 0;
  for (const ArmFrame* f : frames) {
    outlines.push_back(OutlineOf(*f, arm.s_m, scene.rod));
    for (const auto& p : outlines.back().left) include(p, 0);
    for (const auto& p : outlines.back().right) include(p, 0);
    for (double u : f->u) u_scale = std::max(u_scale, std::abs(u));
  }
  for (double t : scene.bounds_times_s) {
    const ArmFrame& f = NearestFrame(arm, t);
    const Outline outline = OutlineOf(f, arm.s_m, scene.rod);
    for (double u : f.u) u_scale = std::max(u_scale, std::abs(u));
    for (const auto& p : outline.left) include(p, 0);
    for (const auto& p : outline.right) include(p, 0);
  }
  for (const Obstacle& o : scene.obstacles) include(o.center_m, o.radius_m);
  const bool point_target = scene.target && !scene.target->AtInfinity();
  if (point_target) {
    for (const ArmFrame* f : frames) include(scene.target->PositionAt(f->t_s), 0.005);
    for (double t : scene.bounds_times_s) include(scene.target->PositionAt(NearestFrame(arm, t).t_s), 0.005);
  }
  const double scale =
      std::min((width - 2 * margin) / std::max(x1 - x0, 1e-9), (height - top - margin) / std::max(y1 - y0, 1e-9));
  const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
  auto px = [&](double x) { return width / 2 + (x - cx) * scale; };
  auto py = [&](double y) { return top + (height - top - margin) / 2 - (y - cy) * scale; };
  auto point = [&](const Eigen::Vector2d& p) { return fmt::format("{:.1f},{:.1f} ", px(p.x()), py(p.y())); };

  std::string svg =
      fmt::format(R"svg(<svg viewBox="0 0 {} {}" width="{}" height="{}" role="img">)svg", width, height, width, height);
  svg += fmt::format(R"svg(<text x="{}" y="18" class="title">{}</text>)svg", margin, EscapeHtml(scene.title));
  for (const Obstacle& o : scene.obstacles) {
    svg += fmt::format(R"svg(<circle cx="{:.1f}" cy="{:.1f}" r="{:.1f}" fill="#9aa0a6" stroke="#555"/>)svg",
                       px(o.center_m.x()), py(o.center_m.y()), o.radius_m * scale);
  }
  const int count = static_cast<int>(frames.size());
  for (int k = 0; k < count; ++k) {
    const double opacity = count == 1 ? 1.0 : 0.2 + 0.8 * k / (count - 1);
    const Outline& outline = outlines[k];
    std::string polygon;
    for (const auto& p : outline.left) polygon += point(p);
    for (auto it = outline.right.rbegin(); it != outline.right.rend(); ++it) polygon += point(*it);
    svg += fmt::format(
        R"svg(<polygon points="{}" fill="#b39ddb" fill-opacity="{:.2f}" stroke="#6a4c9c" stroke-opacity="{:.2f}" stroke-width="0.8"/>)svg",
        polygon, 0.6 * opacity, opacity);
    // The contracting muscle on the side u bends the arm toward (kappa = -u / EI):
    // u < 0 on the left edge, u > 0 on the right.
    const std::vector<double>& u = frames[k]->u;
    for (std::size_t i = 0; u_scale > 0 && i + 1 < u.size(); ++i) {
      const double level = 0.5 * (u[i] + u[i + 1]) / u_scale;
      if (std::abs(level) < 0.02) continue;
      const auto& edge = level < 0 ? outline.left : outline.right;
      svg += fmt::format(
          R"svg(<line x1="{:.1f}" y1="{:.1f}" x2="{:.1f}" y2="{:.1f}" stroke="#d62728" stroke-width="2.2" stroke-opacity="{:.2f}"/>)svg",
          px(edge[i].x()), py(edge[i].y()), px(edge[i + 1].x()), py(edge[i + 1].y()),
          opacity * std::min(1.0, 0.3 + std::abs(level)));
    }
    if (point_target) {
      const Eigen::Vector2d t = scene.target->PositionAt(frames[k]->t_s);
      svg += fmt::format(
          R"svg(<circle cx="{:.1f}" cy="{:.1f}" r="5" fill="#f2c200" fill-opacity="{:.2f}" stroke="#8a6d00" stroke-opacity="{:.2f}"/>)svg",
          px(t.x()), py(t.y()), opacity, opacity);
    }
  }
  if (scene.target && scene.target->AtInfinity()) {
    // The direction (1, m) of a target at infinity, from the lower left corner.
    const Eigen::Vector2d d = Eigen::Vector2d(1.0, *scene.target->at_infinity_slope).normalized();
    const double ax = margin + 5, ay = height - margin - 5;
    svg += fmt::format(
        R"svg(<line x1="{:.1f}" y1="{:.1f}" x2="{:.1f}" y2="{:.1f}" stroke="#8a6d00" stroke-width="2"/><circle cx="{:.1f}" cy="{:.1f}" r="4" fill="#f2c200"/><text x="{:.1f}" y="{:.1f}" class="tick">target at infinity</text>)svg",
        ax, ay, ax + 40 * d.x(), ay - 40 * d.y(), ax + 40 * d.x(), ay - 40 * d.y(), ax + 46 * d.x(), ay - 40 * d.y());
  }
  std::string instants;
  for (const ArmFrame* f : frames) instants += fmt::format("{}{:.2g}", instants.empty() ? "" : ", ", f->t_s);
  svg += fmt::format(R"svg(<text x="{}" y="{}" class="tick">t = {} s{}; 1 cm = {:.0f} px</text>)svg", margin,
                     height - 8, instants, count > 1 ? " (faint to solid)" : "", 0.01 * scale);
  return svg + "</svg>";
}

std::string CurvatureSnapshotsPlot(const ArmScene& scene) {
  if (scene.arm == nullptr || scene.arm->frames.empty()) return "";
  std::vector<PlotSeries> series;
  const int count = static_cast<int>(scene.times_s.size());
  for (int k = 0; k < count; ++k) {
    const ArmFrame& f = NearestFrame(*scene.arm, scene.times_s[k]);
    const double shade = count == 1 ? 0.0 : 1.0 - static_cast<double>(k) / (count - 1);
    PlotSeries line{fmt::format("t = {:.2g} s", f.t_s),
                    fmt::format("rgb({},{},{})", static_cast<int>(40 + 170 * shade), static_cast<int>(90 + 130 * shade),
                                static_cast<int>(180 + 60 * shade)),
                    "", scene.arm->s_m, f.kappa_per_m};
    series.push_back(line);
  }
  return LinePlot(scene.title + ": curvature", "arc length s (m)", "kappa (1/m)", series);
}

}  // namespace octoarm::compare
