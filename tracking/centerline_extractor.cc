#include "tracking/centerline_extractor.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include "core/polyline.h"

namespace octoarm::tracking {
namespace {

using Vec = Eigen::Vector2d;

// Bilinear sample of an 8-bit image at pixel-centre coordinates; 0 outside.
double Sample(const cv::Mat& image, const Vec& p) {
  const double x = p.x(), y = p.y();
  if (!(x >= 0 && y >= 0 && x <= image.cols - 1 && y <= image.rows - 1)) return 0.0;
  const int x0 = std::min(static_cast<int>(x), image.cols - 2 < 0 ? 0 : image.cols - 2);
  const int y0 = std::min(static_cast<int>(y), image.rows - 2 < 0 ? 0 : image.rows - 2);
  const int x1 = std::min(x0 + 1, image.cols - 1), y1 = std::min(y0 + 1, image.rows - 1);
  const double fx = x - x0, fy = y - y0;
  const double a = image.at<std::uint8_t>(y0, x0), b = image.at<std::uint8_t>(y0, x1);
  const double c = image.at<std::uint8_t>(y1, x0), d = image.at<std::uint8_t>(y1, x1);
  return (a * (1 - fx) + b * fx) * (1 - fy) + (c * (1 - fx) + d * fx) * fy;
}

double DistanceAt(const cv::Mat& distance, const Vec& p) {
  const int x = std::clamp(static_cast<int>(std::lround(p.x())), 0, distance.cols - 1);
  const int y = std::clamp(static_cast<int>(std::lround(p.y())), 0, distance.rows - 1);
  return distance.at<float>(y, x);
}

// The edge of the arm along `direction` from `start`: first a walk on the
// binary mask (immune to interior holes and texture), then the sub-pixel
// crossing of `threshold` on the difference image within 2 px of it.
// Returns the distance from `start`, or -1 when no edge is within `max_px`.
double EdgeDistance(const cv::Mat& mask, const cv::Mat& difference, double threshold, const Vec& start,
                    const Vec& direction, double max_px) {
  constexpr double kStep = 0.5;
  double outside = -1;
  for (double t = 0; t <= max_px; t += kStep) {
    if (Sample(mask, start + t * direction) < 127.5) {
      outside = t;
      break;
    }
  }
  if (outside < 0) return -1;
  constexpr double kFine = 0.25;
  double previous_t = outside + 2.0;
  double previous_v = Sample(difference, start + previous_t * direction);
  for (double t = previous_t - kFine; t >= std::max(0.0, outside - 2.0); t -= kFine) {
    const double v = Sample(difference, start + t * direction);
    if (v >= threshold && previous_v < threshold) {
      return t + (v - threshold) / std::max(1e-9, v - previous_v) * (previous_t - t);
    }
    previous_t = t;
    previous_v = v;
  }
  return std::max(0.0, outside - kStep / 2);
}

std::vector<Vec> MovingAverage(const std::vector<Vec>& points, int half_window, std::size_t keep_first) {
  std::vector<Vec> out = points;
  const int n = static_cast<int>(points.size());
  for (int i = static_cast<int>(keep_first); i < n; ++i) {
    const int h = std::min({half_window, i - static_cast<int>(keep_first), n - 1 - i});
    Vec sum = Vec::Zero();
    for (int k = -h; k <= h; ++k) sum += points[i + k];
    out[i] = sum / (2 * h + 1);
  }
  return out;
}

std::string FormatPoint(const Vec& p) { return fmt::format("({:.1f}, {:.1f})", p.x(), p.y()); }

}  // namespace

void CenterlineOptions::Check(const OptionsCheck& check) const {
  check.NonNegative("spur_radii", spur_radii)
      .Within("tip_inset_radii", tip_inset_radii, 0, 2)
      .AtLeast("points", points, 2)
      .Positive("mark_tolerance_radii", mark_tolerance_radii)
      .Within("min_mark_likelihood", min_mark_likelihood, 0, 1);
}

bool SelfIntersects(const std::vector<Vec>& p) {
  auto cross = [](const Vec& a, const Vec& b) { return a.x() * b.y() - a.y() * b.x(); };
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    for (std::size_t j = i + 2; j + 1 < p.size(); ++j) {
      const Vec r = p[i + 1] - p[i], s = p[j + 1] - p[j];
      const double denominator = cross(r, s);
      if (std::abs(denominator) < 1e-12) continue;
      const double t = cross(p[j] - p[i], s) / denominator, u = cross(p[j] - p[i], r) / denominator;
      if (t > 0 && t < 1 && u > 0 && u < 1) return true;
    }
  }
  return false;
}

CenterlineResult ExtractCenterline(const Segmentation& segmentation, const Eigen::Vector2d& base_frame_px,
                                   const std::vector<Mark>& frame_marks, const CenterlineOptions& options) {
  CenterlineResult result;
  if (!segmentation.found) {
    result.reason = "arm not found";
    return result;
  }
  const cv::Mat& mask = segmentation.mask;
  const Vec offset(segmentation.roi.x, segmentation.roi.y);
  const Vec base = base_frame_px - offset;
  std::vector<Vec> marks;
  for (const Mark& mark : frame_marks) {
    if (mark.likelihood >= options.min_mark_likelihood) marks.push_back(mark.position_px - offset);
  }

  cv::Mat distance;
  cv::distanceTransform(mask, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  SkeletonGraph graph = SkeletonGraph::FromMask(mask, options.thinning);
  graph.PruneSpurs([&](const cv::Point& junction) { return options.spur_radii * distance.at<float>(junction); }, 3);
  const int source = graph.Nearest(cv::Point2d(base.x(), base.y()));
  if (source < 0) {
    result.reason = "arm not found";
    return result;
  }
  std::vector<double> geodesic;
  std::vector<int> previous;
  graph.ShortestPaths(source, geodesic, previous);

  // Candidate tips: the skeleton's ends; without marks the farthest one
  // (the longest geodesic from the base), with marks the one whose path
  // passes closest to them (ties within a pixel: the longer).
  std::vector<int> ends;
  for (int v : graph.Endpoints()) {
    if (v != source && std::isfinite(geodesic[v])) ends.push_back(v);
  }
  if (ends.empty()) {
    int farthest = source;
    for (int v = 0; v < graph.size(); ++v) {
      if (!graph.removed(v) && std::isfinite(geodesic[v]) && geodesic[v] > geodesic[farthest]) farthest = v;
    }
    ends.push_back(farthest);
  }
  int tip = ends.front();
  double best_score = std::numeric_limits<double>::infinity();
  for (int end : ends) {
    double score = -geodesic[end] * 1e-3;  // tie-break: longer wins.
    if (!marks.empty()) {
      std::vector<Vec> path;
      for (int v : SkeletonGraph::PathTo(end, previous)) path.emplace_back(graph.pixel(v).x, graph.pixel(v).y);
      double sum = 0;
      for (const Vec& m : marks) sum += ProjectOntoPolyline(m, path).distance;
      score += sum / marks.size();
    } else {
      score = -geodesic[end];
    }
    if (score < best_score) {
      best_score = score;
      tip = end;
    }
  }
  const std::vector<int> path_vertices = SkeletonGraph::PathTo(tip, previous);
  std::vector<Vec> path;
  for (int v : path_vertices) path.emplace_back(graph.pixel(v).x, graph.pixel(v).y);

  // Base radius: thinning forks within about one radius of the cut base.
  double base_radius = std::max(1.0, DistanceAt(distance, path.front()));
  for (const Vec& p : path) {
    if ((p - base).norm() > 2 * base_radius + 2) break;
    base_radius = std::max(base_radius, DistanceAt(distance, p));
  }

  // Status checks on the mask and the skeleton.
  if (segmentation.border_distance_from_base_px > 2 * base_radius + 2) {
    result.reason = "touches the image border";
    return result;
  }
  // A remaining side branch that reaches beyond the arm's own width (more
  // than two local radii from the path) is another part of the arm lying
  // across it; shorter ones come from bumps of the outline.
  for (int end : graph.Endpoints()) {
    const Vec p(graph.pixel(end).x, graph.pixel(end).y);
    if (end == tip || end == source || (p - base).norm() <= 2 * base_radius + 2) continue;
    double nearest = std::numeric_limits<double>::infinity();
    Vec foot = path.front();
    for (const Vec& q : path) {
      if ((q - p).norm() < nearest) {
        nearest = (q - p).norm();
        foot = q;
      }
    }
    if (nearest <= 2 * DistanceAt(distance, foot) + 2) continue;
    result.reason = fmt::format("crosses itself (the skeleton branches at {})", FormatPoint(p + offset));
    return result;
  }

  // Ends: drop the base fork and join to the base; drop the tip's last
  // radii, where thinning bends towards the contour.
  std::vector<Vec> polyline = {base};
  for (const Vec& p : path) {
    if ((p - base).norm() > base_radius) polyline.push_back(p);
  }
  double end_radius = 1.0;
  for (std::size_t i = path.size() >= 5 ? path.size() - 5 : 0; i < path.size(); ++i) {
    end_radius = std::max(end_radius, static_cast<double>(DistanceAt(distance, path[i])));
  }
  const std::size_t trim = static_cast<std::size_t>(std::ceil(2 * end_radius));
  while (polyline.size() > 3 && trim > 0 && (polyline.back() - path.back()).norm() < trim) polyline.pop_back();
  if (polyline.size() < 3) {
    result.reason = "arm not found (too short to trace)";
    return result;
  }

  // Sub-pixel refinement: each point moves to the middle of the chord
  // across the mask along the local normal (edges at the difference
  // image's threshold crossing: an equal bias on both sides cancels).
  const double length_px = PolylineLength(polyline);
  std::vector<Vec> points = ResampleUniform(polyline, std::max(3, static_cast<int>(std::ceil(length_px)) + 1));
  const std::vector<Vec> smooth = MovingAverage(points, 3, 0);
  std::vector<double> half_width(points.size(), 0.0);
  for (std::size_t i = 1; i < points.size(); ++i) {
    const std::size_t a = i - 1, b = std::min(points.size() - 1, i + 1);
    Vec tangent = smooth[b] - smooth[a];
    if (tangent.norm() == 0) continue;
    tangent.normalize();
    const Vec normal(-tangent.y(), tangent.x());
    const double guess = DistanceAt(distance, points[i]);
    const double reach = 2 * guess + 4;
    const double plus = EdgeDistance(mask, segmentation.difference, segmentation.threshold, points[i], normal, reach);
    const double minus = EdgeDistance(mask, segmentation.difference, segmentation.threshold, points[i], -normal, reach);
    if (plus < 0 || minus < 0) {
      half_width[i] = guess;
      continue;
    }
    const double shift = 0.5 * (plus - minus);
    if (std::abs(shift) <= 0.5 * guess + 1.0) points[i] += shift * normal;
    half_width[i] = 0.5 * (plus + minus);
  }
  half_width[0] = base_radius;
  points = MovingAverage(points, 2, 1);

  // Tip: the arm is followed past the last refined point along its ridge
  // (it may bend there: a straight extension would leave it through the
  // side), re-centred step by step between the crossings of half the arm's
  // contrast near its end (faint specks and compression ringing joined to
  // the tip stay below that level, while the low binarization threshold
  // takes them into the mask); the end is where the ridge falls below that
  // level, and the tip lies the tip's radius (measured at that level) inside.
  //
  // The skeleton itself can run into a faint tail (specks, ringing that
  // blur and closing joined to the tip): first the last points are dropped
  // while the ridge there is below the binarization threshold, then the
  // longest tail whose ridge lies wholly below half its median over the few
  // radii before the tail (a sharp fall, not the arm's gradual taper;
  // points are about 1 px apart). The level that ends the arm is half the
  // ridge contrast at the last points kept: the half-maximum of the fall at
  // the arm's end.
  const cv::Mat& difference = segmentation.difference;
  const std::size_t window = static_cast<std::size_t>(std::ceil(std::max(4.0, 4 * end_radius)));
  auto median_ridge = [&](std::size_t begin, std::size_t end) {  // over points [begin, end).
    std::vector<double> values;
    for (std::size_t i = begin; i < end; ++i) values.push_back(Sample(difference, points[i]));
    std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
    return values[values.size() / 2];
  };
  while (points.size() > 3 && Sample(difference, points.back()) < segmentation.threshold) {
    points.pop_back();
    half_width.pop_back();
  }
  // The longest tail (up to the extension's reach) whose every point lies
  // below half the median over the window before it.
  const std::size_t max_tail = static_cast<std::size_t>(std::ceil(4 * end_radius + 6));
  std::size_t keep = points.size();
  double tail_max = 0;
  for (std::size_t k = points.size() - 1; k >= window + 2 && k + max_tail >= points.size(); --k) {
    tail_max = std::max(tail_max, Sample(difference, points[k]));  // over points [k, end).
    if (tail_max < 0.5 * median_ridge(k - window, k)) keep = k;
  }
  points.resize(keep);
  half_width.resize(keep);
  const std::size_t ridge_points = std::min<std::size_t>(points.size(), 3);
  const double level =
      std::max(segmentation.threshold, 0.5 * median_ridge(points.size() - ridge_points, points.size()));
  const std::size_t back = std::min(points.size() - 1, static_cast<std::size_t>(std::max(3.0, std::ceil(2 * end_radius))));
  Vec direction = points.back() - points[points.size() - 1 - back];
  if (direction.norm() == 0) direction = points.back() - points.front();
  direction.normalize();
  // Distance from `p` along `d` to where the difference falls below `level`; -1: not within `reach`.
  auto level_edge = [&](const Vec& p, const Vec& d, double reach) {
    constexpr double kFine = 0.25;
    double previous_v = Sample(difference, p);
    if (previous_v < level) return 0.0;
    for (double t = kFine; t <= reach; t += kFine) {
      const double v = Sample(difference, p + t * d);
      if (v < level) return t - kFine + (previous_v - level) / std::max(1e-9, previous_v - v) * kFine;
      previous_v = v;
    }
    return -1.0;
  };
  auto half_chord = [&](const Vec& p, const Vec& d, double reach, double* shift) {
    const Vec normal(-d.y(), d.x());
    const double plus = level_edge(p, normal, reach), minus = level_edge(p, -normal, reach);
    if (plus < 0 || minus < 0) return -1.0;
    if (shift) *shift = 0.5 * (plus - minus);
    return 0.5 * (plus + minus);
  };
  const double reach = 2 * end_radius + 4;
  double tip_radius = half_chord(points.back(), direction, reach, nullptr);
  if (!(tip_radius > 0)) tip_radius = half_width.back() > 0 ? half_width.back() : end_radius;
  std::vector<Vec> line(points.begin(), points.end());
  std::vector<double> widths(half_width.begin(), half_width.end());
  const double max_extension = 4 * end_radius + 6;
  Vec walker = points.back();
  double marched = 0;
  while (marched < max_extension) {
    Vec q = walker + direction;
    if (Sample(difference, q) < level) break;
    double shift = 0;
    const double r = half_chord(q, direction, reach, &shift);
    if (r > 0) q += std::clamp(shift, -0.5, 0.5) * Vec(-direction.y(), direction.x());
    const Vec step = q - walker;
    if (step.norm() == 0 || Sample(difference, q) < level) break;
    direction = (direction + step.normalized()).normalized();
    marched += step.norm();
    walker = q;
    line.push_back(walker);
    widths.push_back(r > 0 ? r : tip_radius);
  }
  const double end_t = level_edge(walker, direction, max_extension - marched + 2);
  if (end_t > 0) {
    line.push_back(walker + end_t * direction);
    widths.push_back(tip_radius);
  }
  // Back from the end by the inset, along the line.
  double cut = options.tip_inset_radii * tip_radius;
  while (line.size() > 2 && cut > 0) {
    const double segment = (line.back() - line[line.size() - 2]).norm();
    if (segment > cut) {
      line.back() = line.back() + cut / segment * (line[line.size() - 2] - line.back());
      break;
    }
    cut -= segment;
    line.pop_back();
    widths.pop_back();
  }

  // Uniform resampling, back in frame pixels.
  result.centerline_px = ResampleUniform(line, options.points);
  for (Vec& p : result.centerline_px) p += offset;
  std::vector<Vec> line_frame = line;
  for (Vec& p : line_frame) p += offset;
  for (const Vec& p : result.centerline_px) {
    const int segment = ProjectOntoPolyline(p, line_frame).segment;
    result.radius_px.push_back(std::max(0.5, widths[segment]));
  }

  // A loop of the arm encloses background about as wide as the arm's base
  // or more; smaller holes are texture that matched the background.
  if (segmentation.largest_hole_px > 4 * base_radius * base_radius) {
    result.reason = fmt::format("crosses itself (the mask encloses a hole of {:.0f} px)", segmentation.largest_hole_px);
    return result;
  }
  if (SelfIntersects(result.centerline_px)) {
    result.reason = "crosses itself (the centerline intersects itself)";
    return result;
  }
  for (const Mark& mark : frame_marks) {
    if (mark.likelihood < options.min_mark_likelihood) continue;
    const PolylineProjection nearest = ProjectOntoPolyline(mark.position_px, result.centerline_px);
    const double d = nearest.distance;
    const double limit = options.mark_tolerance_radii * result.radius_px[nearest.segment] + 1.0;
    if (d > limit) {
      result.reason = fmt::format("disagrees with the marks: marker {} at {} px is {:.1f} px from the centerline (limit {:.1f} px)",
                                  mark.marker, FormatPoint(mark.position_px), d, limit);
      return result;
    }
  }
  result.ok = true;
  return result;
}

}  // namespace octoarm::tracking
