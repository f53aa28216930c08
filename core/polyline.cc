#include "core/polyline.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace octoarm {

using Vec = Eigen::Vector2d;

SegmentProjection ProjectOntoSegment(const Vec& point, const Vec& a, const Vec& b) {
  const Vec ab = b - a;
  const double length2 = ab.squaredNorm();
  SegmentProjection projection;
  projection.fraction = length2 > 0 ? std::clamp((point - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  projection.nearest = a + projection.fraction * ab;
  projection.squared_distance = (point - projection.nearest).squaredNorm();
  return projection;
}

namespace {

template <typename PointAt>
PolylineProjection ProjectOnto(const Vec& point, int count, PointAt at) {
  PolylineProjection best;
  best.distance = std::numeric_limits<double>::infinity();
  // The first point until a segment is nearer (also when every distance is NaN).
  if (count >= 1) best = {0, 0.0, at(0), count == 1 ? (point - at(0)).norm() : best.distance};
  double best_d2 = std::numeric_limits<double>::infinity();
  for (int i = 0; i + 1 < count; ++i) {
    const SegmentProjection p = ProjectOntoSegment(point, at(i), at(i + 1));
    // Strictly smaller: on a tie the proximal segment wins.
    if (p.squared_distance < best_d2) {
      best_d2 = p.squared_distance;
      best = {i, p.fraction, p.nearest, 0.0};
    }
  }
  if (count > 1) best.distance = std::sqrt(best_d2);
  return best;
}

}  // namespace

PolylineProjection ProjectOntoPolyline(const Vec& point, const std::vector<Vec>& polyline) {
  return ProjectOnto(point, static_cast<int>(polyline.size()), [&](int i) -> const Vec& { return polyline[i]; });
}

PolylineProjection ProjectOntoPolyline(const Vec& point, const Eigen::Matrix2Xd& polyline) {
  return ProjectOnto(point, static_cast<int>(polyline.cols()), [&](int i) -> Vec { return polyline.col(i); });
}

double PolylineLength(const std::vector<Vec>& polyline) {
  double length = 0.0;
  for (std::size_t i = 1; i < polyline.size(); ++i) length += (polyline[i] - polyline[i - 1]).norm();
  return length;
}

std::vector<Vec> ResampleUniform(const std::vector<Vec>& polyline, int count) {
  std::vector<Vec> out;
  if (polyline.empty() || count < 1) return out;
  std::vector<double> s(polyline.size(), 0.0);
  for (std::size_t i = 1; i < polyline.size(); ++i) s[i] = s[i - 1] + (polyline[i] - polyline[i - 1]).norm();
  const double total = s.back();
  if (count == 1 || total == 0) return std::vector<Vec>(count, polyline.front());
  std::size_t segment = 0;
  for (int k = 0; k < count; ++k) {
    const double target = total * k / (count - 1);
    while (segment + 2 < polyline.size() && s[segment + 1] < target) ++segment;
    const double length = s[segment + 1] - s[segment];
    const double f = length > 0 ? std::clamp((target - s[segment]) / length, 0.0, 1.0) : 0.0;
    out.push_back(polyline[segment] + f * (polyline[segment + 1] - polyline[segment]));
  }
  out.back() = polyline.back();
  return out;
}

std::vector<Vec> CutPolyline(const std::vector<Vec>& polyline, double length) {
  if (polyline.size() < 2) return polyline;
  length = std::max(0.0, length);
  std::vector<Vec> cut = {polyline.front()};
  double s = 0.0;
  for (std::size_t i = 1; i < polyline.size(); ++i) {
    const double segment = (polyline[i] - polyline[i - 1]).norm();
    if (s + segment >= length) {
      const double f = segment > 0 ? (length - s) / segment : 0.0;
      cut.push_back(polyline[i - 1] + f * (polyline[i] - polyline[i - 1]));
      break;
    }
    s += segment;
    cut.push_back(polyline[i]);
  }
  return ResampleUniform(cut, static_cast<int>(polyline.size()));
}

double InterpolateLinear(const std::vector<double>& x, const std::vector<double>& y, double at) {
  if (at <= x.front()) return y.front();
  if (at >= x.back()) return y.back();
  const std::size_t i = static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), at) - x.begin());
  const double f = (at - x[i - 1]) / (x[i] - x[i - 1]);
  return y[i - 1] + f * (y[i] - y[i - 1]);
}

}  // namespace octoarm
