#include "tracking/centerline_extractor.h"

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <string>
#include <utility>

#include "core/polyline.h"
#include "core/statistics.h"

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
// Returns the distance from `start`; nullopt when no edge is within `max_px`.
std::optional<double> EdgeDistance(const cv::Mat& mask, const cv::Mat& difference, double threshold, const Vec& start,
                                   const Vec& direction, double max_px) {
  constexpr double kStep = 0.5;
  std::optional<double> outside_at;
  for (double t = 0; t <= max_px; t += kStep) {
    if (Sample(mask, start + t * direction) < 127.5) {
      outside_at = t;
      break;
    }
  }
  if (!outside_at) return std::nullopt;
  const double outside = *outside_at;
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

// The chord across the arm through `p` along `normal`: EdgeDistance to each
// side. nullopt when either edge is not within `reach`.
struct MaskChord {
  double plus = 0, minus = 0;  // to the edge along +normal and -normal.
  double half() const { return 0.5 * (plus + minus); }
  double shift() const { return 0.5 * (plus - minus); }  // of its middle from p along normal.
};
std::optional<MaskChord> ChordAcross(const ArmComponent& component, double threshold, const Vec& p, const Vec& normal,
                                     double reach) {
  const std::optional<double> plus = EdgeDistance(component.mask, component.difference, threshold, p, normal, reach);
  if (!plus) return std::nullopt;
  const std::optional<double> minus = EdgeDistance(component.mask, component.difference, threshold, p, -normal, reach);
  if (!minus) return std::nullopt;
  return MaskChord{*plus, *minus};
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

// The frame's arm mask in its region of interest, and what the steps read from it.
struct ArmRegion {
  const ArmComponent& component;
  double threshold;  // of the difference image.
  Vec offset;        // of the region in the frame [px].
  Vec base;          // the arm's base in the region [px].
  cv::Mat distance;  // distance transform of the mask.
};

// A centerline in the region, and the local half-width of the arm at each point.
struct Line {
  std::vector<Vec> points;
  std::vector<double> half_widths;
};

std::vector<Vec> PathPixels(const SkeletonGraph& graph, const std::vector<int>& vertices) {
  std::vector<Vec> path;
  for (int v : vertices) path.emplace_back(graph.pixel(v).x, graph.pixel(v).y);
  return path;
}

// Candidate tips: the skeleton's ends; without marks the farthest one
// (the longest geodesic from the base), with marks the one whose path
// passes closest to them (ties within a pixel: the longer).
int ChooseTip(const SkeletonGraph& graph, int source, const std::vector<double>& geodesic,
              const std::vector<int>& previous, const std::vector<Vec>& marks) {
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
      const std::vector<Vec> path = PathPixels(graph, SkeletonGraph::PathTo(end, previous));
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
  return tip;
}

// The pruned skeleton and its path from the base to the chosen tip.
struct SkeletonPath {
  SkeletonGraph graph;
  int source = -1, tip = -1;
  std::vector<Vec> path;  // region pixels, base to tip.
};

// The mask's skeleton, spurs pruned.
SkeletonGraph PrunedSkeleton(const ArmRegion& arm, const CenterlineOptions& options) {
  SkeletonGraph graph = SkeletonGraph::FromMask(arm.component.mask, options.thinning);
  graph.PruneSpurs([&](const cv::Point& junction) { return options.spur_radii * arm.distance.at<float>(junction); }, 3);
  return graph;
}

// The arm without the mantle it leaves (a body drawn with the arm, or a
// real animal's web): a region near the base much wider than the arm. The
// arm's radius is the distance to the outline along the skeleton between 8
// and 15 % of its longest path from the base (past any cap, short of the
// taper); a mantle is there when the mask within 3 such radii of the base
// holds a point 1.5 radii deep. It is the mask's opening by a disc of 1.35
// radii (wider than the arm's own base, narrower than the mantle: the arm
// drops out, the mantle's outline stays), and the arm is the rest of the
// mask connected to the tip's side, less a margin along the mantle's
// outline of half the arm's radius and a pixel: where the arm meets a convex
// outline its mask ends in two horns, as deep as the outline's sagitta
// across the arm (a third of the radius for an outline as round as 1.5 arm
// radii), and slivers of an outline rougher than the disc remain; past the
// margin the arm ends as if cut. The mantle's outline where the arm leaves
// it is hidden under the arm, and the opening's runs forward into the arm's
// root (the arm widens the mask there, so discs reach past the outline):
// the outline is the ellipse fitted to the opening's outline away from the
// arm (farther than 1.5 arm radii from its mask). nullopt: no mantle.
struct ArmPart {
  cv::Mat mask;
  std::optional<cv::RotatedRect> mantle;  // the fitted outline, region pixels; nullopt: too little of it seen.
  double margin_px = 0;
};

// The ellipse through the opening's outline points farther than `clearance`
// from the arm's mask `arm`; nullopt with fewer than 20 such points.
std::optional<cv::RotatedRect> MantleOutline(const cv::Mat& opened, const cv::Mat& arm, double clearance) {
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(opened.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  if (contours.empty()) return std::nullopt;
  cv::Mat to_arm;
  cv::distanceTransform(~arm, to_arm, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  const auto largest = std::max_element(contours.begin(), contours.end(),
                                        [](const auto& a, const auto& b) { return a.size() < b.size(); });
  std::vector<cv::Point2f> free;
  for (const cv::Point& p : *largest) {
    if (to_arm.at<float>(p) > clearance) free.emplace_back(p);
  }
  if (free.size() < 20) return std::nullopt;
  return cv::fitEllipse(free);
}

// Where the ray from `from` along `direction` first enters `ellipse`; nullopt: it misses.
std::optional<double> EnterEllipse(const cv::RotatedRect& ellipse, const Vec& from, const Vec& direction) {
  const double angle = ellipse.angle * std::numbers::pi / 180;
  const Vec u(std::cos(angle), std::sin(angle)), v(-std::sin(angle), std::cos(angle));
  const double a = 0.5 * ellipse.size.width, b = 0.5 * ellipse.size.height;
  const Vec p = from - Vec(ellipse.center.x, ellipse.center.y);
  const double px = p.dot(u) / a, py = p.dot(v) / b, dx = direction.dot(u) / a, dy = direction.dot(v) / b;
  const double qa = dx * dx + dy * dy, qb = 2 * (px * dx + py * dy), qc = px * px + py * py - 1;
  const double discriminant = qb * qb - 4 * qa * qc;
  if (!(discriminant >= 0) || qa == 0) return std::nullopt;
  const double t = (-qb - std::sqrt(discriminant)) / (2 * qa);
  return t >= 0 ? std::optional<double>(t) : std::nullopt;
}

std::optional<ArmPart> ArmWithoutMantle(const ArmRegion& arm, const SkeletonGraph& graph) {
  const int source = graph.Nearest(cv::Point2d(arm.base.x(), arm.base.y()));
  if (source < 0) return std::nullopt;
  std::vector<double> geodesic;
  std::vector<int> previous;
  graph.ShortestPaths(source, geodesic, previous);
  int far_end = source;
  for (int v = 0; v < graph.size(); ++v) {
    if (!graph.removed(v) && std::isfinite(geodesic[v]) && geodesic[v] > geodesic[far_end]) far_end = v;
  }
  const double length = geodesic[far_end];
  std::vector<double> radii;
  for (int v : SkeletonGraph::PathTo(far_end, previous)) {
    if (geodesic[v] >= 0.08 * length && geodesic[v] <= 0.15 * length) {
      radii.push_back(arm.distance.at<float>(graph.pixel(v)));
    }
  }
  if (radii.size() < 3) return std::nullopt;
  const double radius = Median(radii);
  const cv::Rect near =
      cv::Rect(static_cast<int>(arm.base.x() - 3 * radius), static_cast<int>(arm.base.y() - 3 * radius),
               static_cast<int>(6 * radius) + 1, static_cast<int>(6 * radius) + 1) &
      cv::Rect(0, 0, arm.distance.cols, arm.distance.rows);
  double deepest = 0;
  if (!near.empty()) cv::minMaxLoc(arm.distance(near), nullptr, &deepest);
  if (deepest < 1.5 * radius) return std::nullopt;
  // The opening by distances: the points deeper than the disc's radius,
  // grown by it again.
  const double disc = 1.35 * radius;
  const cv::Mat outside_core = arm.distance <= disc;
  cv::Mat to_core;
  cv::distanceTransform(outside_core, to_core, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  const double margin = 0.5 * radius + 1;
  const cv::Mat mantle = (to_core <= disc + margin) & arm.component.mask;
  const cv::Mat opened = (to_core <= disc) & arm.component.mask;
  cv::Mat rest = arm.component.mask & ~mantle;
  cv::Mat labels;
  cv::connectedComponents(rest, labels, 8, CV_32S);
  const int tip_label = labels.at<int>(graph.pixel(far_end));
  if (tip_label == 0) return std::nullopt;
  cv::Mat arm_mask = labels == tip_label;
  std::optional<cv::RotatedRect> outline = MantleOutline(opened, arm_mask, 1.5 * radius);
  return ArmPart{std::move(arm_mask), outline, margin};
}

// The path of `graph` from the base to the tip; nullopt when the skeleton
// has no pixel to start from.
std::optional<SkeletonPath> TraceSkeleton(const ArmRegion& arm, SkeletonGraph graph_in, const std::vector<Vec>& marks) {
  SkeletonPath skeleton;
  skeleton.graph = std::move(graph_in);
  SkeletonGraph& graph = skeleton.graph;
  skeleton.source = graph.Nearest(cv::Point2d(arm.base.x(), arm.base.y()));
  if (skeleton.source < 0) return std::nullopt;
  std::vector<double> geodesic;
  std::vector<int> previous;
  graph.ShortestPaths(skeleton.source, geodesic, previous);
  skeleton.tip = ChooseTip(graph, skeleton.source, geodesic, previous, marks);
  skeleton.path = PathPixels(graph, SkeletonGraph::PathTo(skeleton.tip, previous));
  return skeleton;
}

// Base radius: thinning forks within about one radius of the cut base.
double BaseRadius(const ArmRegion& arm, const std::vector<Vec>& path) {
  double base_radius = std::max(1.0, DistanceAt(arm.distance, path.front()));
  for (const Vec& p : path) {
    if ((p - arm.base).norm() > 2 * base_radius + 2) break;
    base_radius = std::max(base_radius, DistanceAt(arm.distance, p));
  }
  return base_radius;
}

// Why the mask or the skeleton is not one arm lying free; nullopt when it is.
std::optional<std::string> SkeletonProblem(const ArmRegion& arm, const SkeletonPath& skeleton, double base_radius) {
  const std::optional<double>& border = arm.component.border_distance_from_base_px;
  if (border && *border > 2 * base_radius + 2) return "touches the image border";
  // A remaining side branch that reaches beyond the arm's own width (more
  // than two local radii from the path) is another part of the arm lying
  // across it; shorter ones come from bumps of the outline.
  for (int end : skeleton.graph.Endpoints()) {
    const Vec p(skeleton.graph.pixel(end).x, skeleton.graph.pixel(end).y);
    if (end == skeleton.tip || end == skeleton.source || (p - arm.base).norm() <= 2 * base_radius + 2) continue;
    double nearest = std::numeric_limits<double>::infinity();
    Vec foot = skeleton.path.front();
    for (const Vec& q : skeleton.path) {
      if ((q - p).norm() < nearest) {
        nearest = (q - p).norm();
        foot = q;
      }
    }
    if (nearest <= 2 * DistanceAt(arm.distance, foot) + 2) continue;
    return fmt::format("crosses itself (the skeleton branches at {})", FormatPoint(p + arm.offset));
  }
  return std::nullopt;
}

// The largest local radius over the path's last points.
double EndRadius(const ArmRegion& arm, const std::vector<Vec>& path) {
  double end_radius = 1.0;
  for (std::size_t i = path.size() >= 5 ? path.size() - 5 : 0; i < path.size(); ++i) {
    end_radius = std::max(end_radius, static_cast<double>(DistanceAt(arm.distance, path[i])));
  }
  return end_radius;
}

// Ends: drop the base fork and join to the base; drop the tip's last
// radii, where thinning bends towards the contour.
std::vector<Vec> TrimEnds(const std::vector<Vec>& path, const Vec& base, double base_radius, double end_radius) {
  std::vector<Vec> polyline = {base};
  for (const Vec& p : path) {
    if ((p - base).norm() > base_radius) polyline.push_back(p);
  }
  const std::size_t trim = static_cast<std::size_t>(std::ceil(2 * end_radius));
  while (polyline.size() > 3 && trim > 0 && (polyline.back() - path.back()).norm() < trim) polyline.pop_back();
  return polyline;
}

// Sub-pixel refinement: each point moves to the middle of the chord
// across the mask along the local normal (edges at the difference
// image's threshold crossing: an equal bias on both sides cancels). Within
// a radius of the base the distance to the outline is the distance to the
// arm's end (a cut's edge), not to its sides, so the chord's reach and the
// shift it may make are the base's radius there. The first normals come
// from the skeleton path and its straight join to the base, which leans off
// the axis by the skeleton's error over a radius (the base fork dropped), so
// chords near the base cross the arm's end instead of its side: a second
// pass measures every chord again along the normals of the first pass's
// line. Chords closer to the base than a quarter of its radius would still
// cross an end cut at an angle of more than a quarter radian to them; those
// points lie on the line from the base to the first chord's middle (the
// arm's curvature bends it less than a pixel's fraction over that length).
Line RefineAcrossTheMask(const ArmRegion& arm, const std::vector<Vec>& polyline, double base_radius) {
  const ArmComponent& component = arm.component;
  const double length_px = PolylineLength(polyline);
  Line line;
  std::vector<Vec>& points = line.points;
  points = ResampleUniform(polyline, std::max(3, static_cast<int>(std::ceil(length_px)) + 1));
  const std::size_t n = points.size();
  std::size_t first = 1;
  while (first + 1 < n && (points[first] - points.front()).norm() < 0.25 * base_radius) ++first;
  std::vector<double>& half_width = line.half_widths;
  for (int pass = 0; pass < 2; ++pass) {
    const std::vector<Vec> smooth = MovingAverage(points, 3, 0);
    std::vector<Vec> moved = points;
    half_width.assign(n, base_radius);
    for (std::size_t i = first; i < n; ++i) {
      const std::size_t a = i - 1, b = std::min(n - 1, i + 1);
      Vec tangent = smooth[b] - smooth[a];
      if (tangent.norm() == 0) continue;
      tangent.normalize();
      const Vec normal(-tangent.y(), tangent.x());
      const double to_outline = DistanceAt(arm.distance, points[i]);
      const double guess = std::max(to_outline, (points[i] - points.front()).norm() < base_radius ? base_radius : 0.0);
      const double reach = 2 * guess + 4;
      const std::optional<MaskChord> chord = ChordAcross(component, arm.threshold, points[i], normal, reach);
      if (!chord) {
        half_width[i] = guess;
        continue;
      }
      // A larger shift is a chord across another part of the mask.
      if (std::abs(chord->shift()) <= 0.5 * to_outline + 1.0) moved[i] += chord->shift() * normal;
      half_width[i] = chord->half();
    }
    for (std::size_t i = 1; i < first; ++i) {
      moved[i] = points.front() + static_cast<double>(i) / first * (moved[first] - points.front());
    }
    points = std::move(moved);
  }
  points = MovingAverage(points, 2, 1);
  return line;
}

// Median of the difference image over points [begin, end) of a line.
double MedianRidge(const cv::Mat& difference, const std::vector<Vec>& points, std::size_t begin, std::size_t end) {
  std::vector<double> values;
  for (std::size_t i = begin; i < end; ++i) values.push_back(Sample(difference, points[i]));
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

// The skeleton can run into a faint tail (specks, ringing that blur and
// closing joined to the tip): first the last points are dropped while the
// ridge there is below the binarization threshold, then the longest tail
// whose ridge lies wholly below half its median over the few radii before
// the tail (a sharp fall, not the arm's gradual taper; points are about
// 1 px apart).
void DropFaintTail(const ArmRegion& arm, double end_radius, Line& line) {
  const cv::Mat& difference = arm.component.difference;
  std::vector<Vec>& points = line.points;
  while (points.size() > 3 && Sample(difference, points.back()) < arm.threshold) {
    points.pop_back();
    line.half_widths.pop_back();
  }
  const std::size_t window = static_cast<std::size_t>(std::ceil(std::max(4.0, 4 * end_radius)));
  // Up to the extension's reach.
  const std::size_t max_tail = static_cast<std::size_t>(std::ceil(4 * end_radius + 6));
  std::size_t keep = points.size();
  double tail_max = 0;
  for (std::size_t k = points.size() - 1; k >= window + 2 && k + max_tail >= points.size(); --k) {
    tail_max = std::max(tail_max, Sample(difference, points[k]));  // over points [k, end).
    if (tail_max < 0.5 * MedianRidge(difference, points, k - window, k)) keep = k;
  }
  points.resize(keep);
  line.half_widths.resize(keep);
}

// The difference image against the level that ends the arm.
class RidgeLevel {
 public:
  RidgeLevel(const cv::Mat& difference, double level) : difference_(difference), level_(level) {}

  bool Above(const Vec& p) const { return Sample(difference_, p) >= level_; }

  // Distance from `p` along `d` to where the difference falls below the
  // level (0 when it is below at `p`); nullopt: not within `reach`.
  std::optional<double> Edge(const Vec& p, const Vec& d, double reach) const {
    constexpr double kFine = 0.25;
    double previous_v = Sample(difference_, p);
    if (previous_v < level_) return 0.0;
    for (double t = kFine; t <= reach; t += kFine) {
      const double v = Sample(difference_, p + t * d);
      if (v < level_) return t - kFine + (previous_v - level_) / std::max(1e-9, previous_v - v) * kFine;
      previous_v = v;
    }
    return std::nullopt;
  }

  // The chord across `d` through `p` between the level's crossings.
  struct Chord {
    double half = 0;   // half its length.
    double shift = 0;  // of its middle from `p` along the normal (-d.y, d.x).
  };
  std::optional<Chord> Across(const Vec& p, const Vec& d, double reach) const {
    const Vec normal(-d.y(), d.x());
    const std::optional<double> plus = Edge(p, normal, reach), minus = Edge(p, -normal, reach);
    if (!plus || !minus) return std::nullopt;
    return Chord{0.5 * (*plus + *minus), 0.5 * (*plus - *minus)};
  }

 private:
  const cv::Mat& difference_;
  double level_;
};

// Tip: the arm is followed past the last refined point along its ridge
// (it may bend there: a straight extension would leave it through the
// side), re-centred step by step between the crossings of the level
// (faint specks and compression ringing joined to the tip stay below it,
// while the low binarization threshold takes them into the mask); the end
// is where the ridge falls below the level. Returns the tip's radius: the
// half chord at the level at the last refined point.
double ExtendToTheEnd(const RidgeLevel& ridge, double end_radius, Line& line) {
  const std::vector<Vec>& points = line.points;
  const std::size_t back =
      std::min(points.size() - 1, static_cast<std::size_t>(std::max(3.0, std::ceil(2 * end_radius))));
  Vec direction = points.back() - points[points.size() - 1 - back];
  if (direction.norm() == 0) direction = points.back() - points.front();
  direction.normalize();
  const double reach = 2 * end_radius + 4;
  const std::optional<RidgeLevel::Chord> tip_chord = ridge.Across(points.back(), direction, reach);
  double tip_radius = tip_chord ? tip_chord->half : -1.0;
  if (!(tip_radius > 0)) tip_radius = line.half_widths.back() > 0 ? line.half_widths.back() : end_radius;
  const double max_extension = 4 * end_radius + 6;
  Vec walker = points.back();
  double marched = 0;
  while (marched < max_extension) {
    Vec q = walker + direction;
    if (!ridge.Above(q)) break;
    const std::optional<RidgeLevel::Chord> chord = ridge.Across(q, direction, reach);
    const bool centred = chord && chord->half > 0;
    if (centred) q += std::clamp(chord->shift, -0.5, 0.5) * Vec(-direction.y(), direction.x());
    const Vec step = q - walker;
    if (step.norm() == 0 || !ridge.Above(q)) break;
    direction = (direction + step.normalized()).normalized();
    marched += step.norm();
    walker = q;
    line.points.push_back(walker);
    line.half_widths.push_back(centred ? chord->half : tip_radius);
  }
  const std::optional<double> end_t = ridge.Edge(walker, direction, max_extension - marched + 2);
  if (end_t && *end_t > 0) {
    line.points.push_back(walker + *end_t * direction);
    line.half_widths.push_back(tip_radius);
  }
  return tip_radius;
}

// The axis over the last radius before the end: a line through the chords'
// middles there (those within 2 px of a first fit), so a notch of the
// outline (a sucker at the edge) moves it little. Moves `walker` onto it
// and turns `direction` along it; unchanged with fewer than 4 middles.
void FitAxisOverTheLastRadius(const std::vector<Vec>& middles, double radius, Vec& walker, Vec& direction) {
  std::vector<Vec> last;
  for (const Vec& m : middles) {
    if ((m - walker).norm() <= radius + 1) last.push_back(m);
  }
  if (last.size() < 4) return;
  const Vec normal(-direction.y(), direction.x());
  auto fit = [&](const std::vector<Vec>& points, double& c0, double& c1) {
    double sa = 0, so = 0, saa = 0, sao = 0;
    for (const Vec& m : points) {
      const double a = (m - walker).dot(direction), o = (m - walker).dot(normal);
      sa += a, so += o, saa += a * a, sao += a * o;
    }
    const double n = static_cast<double>(points.size()), det = n * saa - sa * sa;
    c1 = std::abs(det) > 1e-9 ? (n * sao - sa * so) / det : 0.0;
    c0 = (so - c1 * sa) / n;
  };
  double c0 = 0, c1 = 0;
  fit(last, c0, c1);
  std::vector<Vec> kept;
  for (const Vec& m : last) {
    const double a = (m - walker).dot(direction), o = (m - walker).dot(normal);
    if (std::abs(o - (c0 + c1 * a)) <= 2.0) kept.push_back(m);
  }
  if (kept.size() >= 4) fit(kept, c0, c1);
  walker += c0 * normal;
  direction = (direction + c1 * normal).normalized();
}

// A point of the arm's axis and its tangent there.
struct AxisPoint {
  Vec point, tangent;
};

// The axis where the arm's sides stop running parallel: the line through
// the walk's chords' middles (`middles`, base-wards in order; the walk
// heading `heading`) within 1.5 radii of the last one, at the last one. The
// chords past it are a cap's, or a cut's at an angle to them. nullopt:
// fewer than 6 middles there.
std::optional<AxisPoint> AxisBeforeTheEnd(const std::vector<Vec>& middles, const Vec& heading, double radius) {
  if (middles.empty()) return std::nullopt;
  const Vec end = middles.back();
  const Vec normal(-heading.y(), heading.x());
  Eigen::Matrix3d normal_matrix = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  int count = 0;
  for (const Vec& m : middles) {
    const double a = (m - end).dot(heading) / radius, o = (m - end).dot(normal);
    if (a < -1.5) continue;
    const Eigen::Vector3d basis(1, a, 0.0);
    normal_matrix += basis * basis.transpose();
    rhs += basis * o;
    ++count;
  }
  if (count < 6) return std::nullopt;
  normal_matrix(2, 2) = 1;  // the line's two coefficients alone.
  const Eigen::Vector3d c = normal_matrix.ldlt().solve(rhs);
  return AxisPoint{end + c(0) * normal, (heading + c(1) / radius * normal).normalized()};
}

// A round cap at the arm's end: its circle's centre lies `length` inside the
// end, on the axis, with radius `radius`.
struct RoundCap {
  double length = 0, radius = 0;
};

// The outline within 1.1 radii of the end `end` (heading out along
// `heading`), as the edges of chords at the end's level every quarter pixel
// (found on the mask first, so pale suckers and texture inside do not end them),
// fitted with a circle (Kasa's algebraic fit). A round cap is a circle about
// as wide as the arm (0.6 to 1.5 radii) centred on the axis (within 0.3
// radii) and passing through the end (its centre 0.75 to 1.25 of its radius
// inside it), fitting to 5 % of the radius RMS (at least 0.25 px); a flat
// cut (also an oblique one, whose chords fall along a line: a circle through
// its corners lies half a radius off the end), a mantle's concave outline or
// an image edge is none. nullopt: not round.
std::optional<RoundCap> FitRoundCap(const ArmComponent& component, double level, const Vec& end, const Vec& heading,
                                    double radius, double reach) {
  const Vec normal(-heading.y(), heading.x());
  std::vector<Vec> points;  // (along, across) in the end's frame.
  for (double x = -1.1 * radius; x <= 0; x += 0.25) {
    const Vec p = end + x * heading;
    if (Sample(component.mask, p) < 127.5) continue;
    if (const std::optional<MaskChord> chord = ChordAcross(component, level, p, normal, reach);
        chord && chord->half() > 0.25) {
      points.emplace_back(x, chord->plus);
      points.emplace_back(x, -chord->minus);
    }
  }
  points.emplace_back(0.0, 0.0);
  if (points.size() < 12) return std::nullopt;
  Eigen::Matrix3d normal_matrix = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (const Vec& p : points) {
    const Eigen::Vector3d basis(p.x(), p.y(), 1);
    normal_matrix += basis * basis.transpose();
    rhs -= basis * p.squaredNorm();
  }
  const Eigen::Vector3d d = normal_matrix.ldlt().solve(rhs);
  const Vec centre(-d(0) / 2, -d(1) / 2);
  const double squared = centre.squaredNorm() - d(2);
  if (!(squared > 0)) return std::nullopt;
  const double circle_radius = std::sqrt(squared);
  double residuals = 0;
  for (const Vec& p : points) residuals += std::pow((p - centre).norm() - circle_radius, 2);
  const double rms = std::sqrt(residuals / points.size());
  const bool round = circle_radius >= 0.6 * radius && circle_radius <= 1.5 * radius &&
                     std::abs(centre.y()) <= 0.3 * radius && -centre.x() >= 0.75 * circle_radius &&
                     -centre.x() <= 1.25 * circle_radius && rms <= std::max(0.25, 0.05 * radius);
  if (!round) return std::nullopt;
  return RoundCap{-centre.x(), circle_radius};
}

// The proximal end of the arm (region pixels). From the skeleton end
// nearest to `arm.base`, the skeleton between 2 and 3 local radii inwards
// (past the fork that thinning makes towards the corners of a cut base)
// gives a point on the arm's axis and its direction; from there the arm is
// followed outwards in 1-px steps, each re-centred between the mask's edges
// across it (as the centerline's sub-pixel step), to where the mask ends;
// the end is the crossing of half the arm's contrast on the difference
// image (a cut base; an image edge the arm enters from ends the mask
// there). The base lies a cap's length inside that end: at the end for a
// cut or an image edge, one radius inside it for a round cap.
// nullopt: no skeleton.
struct ProximalEnd {
  Vec base;               // where the arm's axis starts.
  Vec mask_end;           // where the mask ends along the axis.
  std::vector<Vec> axis;  // the walk from inside the arm to mask_end.
  double radius = 0;      // the arm's radius over its parallel sides there.
  double cap_px = 0;      // from mask_end back to base.
};

// The skeleton's vertex farthest along it from `from`, with the distances.
int Farthest(const SkeletonGraph& graph, int from, std::vector<double>& geodesic, std::vector<int>& previous) {
  graph.ShortestPaths(from, geodesic, previous);
  int farthest = from;
  for (int v = 0; v < graph.size(); ++v) {
    if (!graph.removed(v) && std::isfinite(geodesic[v]) && geodesic[v] > geodesic[farthest]) farthest = v;
  }
  return farthest;
}

// The proximal end of the skeleton: of the two ends of its longest path (the
// arm from its base to its tip), the thicker one over the path's first
// fifth, as an arm tapers towards its tip; then the vertex farthest along
// the skeleton from the tip. Independent of where the base was looked for: a
// seed off the arm's end (a base that moved) does not move it. -1: no skeleton.
int ProximalSkeletonEnd(const SkeletonGraph& graph, const cv::Mat& distance, const Vec& seed) {
  const int start = graph.Nearest(cv::Point2d(seed.x(), seed.y()));
  if (start < 0) return -1;
  std::vector<double> geodesic;
  std::vector<int> previous;
  const int one = Farthest(graph, start, geodesic, previous);
  const int other = Farthest(graph, one, geodesic, previous);
  const std::vector<int> path = SkeletonGraph::PathTo(other, previous);
  if (path.size() < 10) return one;
  const std::size_t fifth = path.size() / 5;
  double near_one = 0, near_other = 0;
  for (std::size_t k = 0; k < fifth; ++k) {
    near_one += distance.at<float>(graph.pixel(path[k]));
    near_other += distance.at<float>(graph.pixel(path[path.size() - 1 - k]));
  }
  // The end farthest from the tip: of the forks a cut or a mantle leaves at
  // the base, the same one whichever vertex the search started from.
  const int tip = near_one >= near_other ? other : one;
  return Farthest(graph, tip, geodesic, previous);
}

// `mantle` (nullable): the outline of the mantle the arm leaves, left out of
// its mask; the base is then where the arm's axis, continued past the
// mask's end, crosses it.
std::optional<ProximalEnd> MeasureProximalEnd(const ArmRegion& arm, const SkeletonGraph& graph,
                                              const cv::RotatedRect* mantle) {
  const int end = ProximalSkeletonEnd(graph, arm.distance, arm.base);
  if (end < 0) return std::nullopt;
  const Vec end_px(graph.pixel(end).x, graph.pixel(end).y);
  std::vector<double> geodesic;
  std::vector<int> previous;
  graph.ShortestPaths(end, geodesic, previous);
  // The arm's radius there: the largest distance to the outline along the
  // skeleton within 3 radii + 3 px of the end (the end of a fork lies near
  // the outline), grown until it holds (at most 10 times: from the tip of a
  // fork or of a horn where the arm meets a mantle, the first few rounds
  // see only the fork).
  double radius = std::max(1.0, DistanceAt(arm.distance, end_px));
  for (int round = 0; round < 10; ++round) {
    double grown = radius;
    for (int v = 0; v < graph.size(); ++v) {
      if (!graph.removed(v) && geodesic[v] <= 3 * radius + 3) {
        grown = std::max(grown, DistanceAt(arm.distance, Vec(graph.pixel(v).x, graph.pixel(v).y)));
      }
    }
    if (grown == radius) break;
    radius = grown;
  }
  // The vertices nearest to 3 and 4 radii inwards.
  auto at_depth = [&](double depth) {
    int best = end;
    for (int v = 0; v < graph.size(); ++v) {
      if (!graph.removed(v) && std::isfinite(geodesic[v]) && geodesic[v] <= depth && geodesic[v] > geodesic[best]) {
        best = v;
      }
    }
    return Vec(graph.pixel(best).x, graph.pixel(best).y);
  };
  const Vec start = at_depth(3 * radius), inner = at_depth(4 * radius);
  Vec direction = start - inner;
  if (direction.norm() == 0) direction = end_px - inner;
  ProximalEnd result{end_px, end_px, {inner, end_px}, radius, 0};
  if (direction.norm() == 0) return result;
  direction.normalize();
  const ArmComponent& component = arm.component;
  const double reach = 2 * radius + 4;
  Vec walker = start;
  std::vector<Vec> axis = {inner, walker};
  std::vector<Vec> middles;  // of the chords across the mask, one per step.
  bool narrowed = false;
  for (double marched = 0; marched < 6 * radius + 6; marched += 1.0) {
    Vec q = walker + direction;
    if (Sample(component.mask, q) < 127.5) break;
    const Vec normal(-direction.y(), direction.x());
    const std::optional<MaskChord> chord = ChordAcross(component, arm.threshold, q, normal, reach);
    // Where the chord half a radius ahead is narrower than this one (by 5 %,
    // and at least a pixel), the sides stop running parallel there (a cap,
    // or a cut at an angle to the chords; proximally an arm only widens):
    // the walk goes on straight from here, as re-centring in a cap would
    // circle its centre. Both chords lie across one heading, so a heading
    // off the axis lengthens both alike.
    if (chord && !narrowed) {
      const std::optional<MaskChord> ahead =
          ChordAcross(component, arm.threshold, q + 0.5 * radius * direction, normal, reach);
      narrowed = !ahead || ahead->half() < chord->half() - std::max(1.0, 0.05 * chord->half());
    }
    if (chord && !narrowed) {
      middles.push_back(q + chord->shift() * normal);
      q += std::clamp(chord->shift(), -0.5, 0.5) * normal;
    }
    const Vec step = q - walker;
    if (step.norm() == 0) break;
    if (!narrowed) direction = (direction + step.normalized()).normalized();
    walker = q;
    axis.push_back(walker);
  }
  const double level = std::max(arm.threshold, 0.5 * MedianRidge(component.difference, axis, 1, axis.size()));
  // The axis one radius before the walk's end, from the parallel sides;
  // else (a short arm) the line through the chords' middles over the last radius.
  Vec from = walker, along = direction;
  if (const std::optional<AxisPoint> axis_point = AxisBeforeTheEnd(middles, direction, radius)) {
    from = axis_point->point;
    along = axis_point->tangent;
  } else {
    FitAxisOverTheLastRadius(middles, radius, from, along);
  }
  const std::optional<double> end_t = EdgeDistance(component.mask, component.difference, level, from, along, reach);
  result.mask_end = end_t ? Vec(from + *end_t * along) : from;
  result.axis = std::move(axis);
  result.axis.push_back(result.mask_end);
  result.radius = radius;
  const bool at_image_edge = result.mask_end.x() < 1.5 || result.mask_end.y() < 1.5 ||
                             result.mask_end.x() > component.mask.cols - 2.5 ||
                             result.mask_end.y() > component.mask.rows - 2.5;
  if (mantle) {
    if (const std::optional<double> t = EnterEllipse(*mantle, result.mask_end, along); t && *t <= 4 * radius) {
      result.mask_end += *t * along;
    }
    result.axis.back() = result.mask_end;
  } else if (!at_image_edge) {
    if (const std::optional<RoundCap> cap = FitRoundCap(component, level, result.mask_end, along, radius, reach)) {
      result.radius = cap->radius;
      result.cap_px = cap->length;
    }
  }
  result.base = result.mask_end - result.cap_px * along;
  return result;
}

// How far `base` lies from the arm's proximal axis: the walk of
// MeasureProximalEnd from inside the arm to the mask's end, continued 2 radii
// past that end (a mask that ends short of the base, as an estimated
// background can leave it). Independent of the end's shape: a base on a cut,
// inside a round cap, or where the arm leaves the mantle or the image lies
// on it.
double AxisOffset(const ProximalEnd& end, const Vec& base) {
  std::vector<Vec> axis = end.axis;
  const std::size_t n = axis.size();
  if (n >= 2) {
    Vec out = axis[n - 1] - axis[n >= 4 ? n - 4 : 0];
    if (out.norm() > 0) axis.push_back(axis.back() + 2 * end.radius * out.normalized());
  }
  return ProjectOntoPolyline(base, axis).distance;
}

// Back from the end by `inset` [px], along the line.
void InsetTip(double inset, Line& line) {
  std::vector<Vec>& points = line.points;
  double cut = inset;
  while (points.size() > 2 && cut > 0) {
    const double segment = (points.back() - points[points.size() - 2]).norm();
    if (segment > cut) {
      points.back() = points.back() + cut / segment * (points[points.size() - 2] - points.back());
      break;
    }
    cut -= segment;
    points.pop_back();
    line.half_widths.pop_back();
  }
}

// The tip from the refined line: faint tail dropped, extended to the arm's
// end along its ridge, and set back by the tip inset.
void FindTheTip(const ArmRegion& arm, double end_radius, double tip_inset_radii, Line& line) {
  DropFaintTail(arm, end_radius, line);
  const cv::Mat& difference = arm.component.difference;
  // The level that ends the arm: half the ridge contrast at the last points
  // kept, the half-maximum of the fall at the arm's end.
  const std::size_t ridge_points = std::min<std::size_t>(line.points.size(), 3);
  const double level = std::max(
      arm.threshold, 0.5 * MedianRidge(difference, line.points, line.points.size() - ridge_points, line.points.size()));
  const double tip_radius = ExtendToTheEnd(RidgeLevel(difference, level), end_radius, line);
  InsetTip(tip_inset_radii * tip_radius, line);
}

// Uniform resampling into frame pixels, with the local radius at each point.
void Resample(const Line& line, const Vec& offset, int count, CenterlineResult& result) {
  result.centerline_px = ResampleUniform(line.points, count);
  for (Vec& p : result.centerline_px) p += offset;
  std::vector<Vec> line_frame = line.points;
  for (Vec& p : line_frame) p += offset;
  for (const Vec& p : result.centerline_px) {
    const int segment = ProjectOntoPolyline(p, line_frame).segment;
    result.radius_px.push_back(std::max(0.5, line.half_widths[segment]));
  }
}

// Why the centerline is not the arm's; nullopt when it is.
std::optional<std::string> CenterlineProblem(const ArmComponent& component, double base_radius,
                                             const std::vector<Mark>& frame_marks, const CenterlineOptions& options,
                                             const CenterlineResult& result) {
  // A loop of the arm encloses background about as wide as the arm's base
  // or more; smaller holes are texture that matched the background.
  if (component.largest_hole_px > 4 * base_radius * base_radius) {
    return fmt::format("crosses itself (the mask encloses a hole of {:.0f} px)", component.largest_hole_px);
  }
  if (SelfIntersects(result.centerline_px)) return "crosses itself (the centerline intersects itself)";
  for (const Mark& mark : frame_marks) {
    if (mark.likelihood < options.min_mark_likelihood) continue;
    const PolylineProjection nearest = ProjectOntoPolyline(mark.position_px, result.centerline_px);
    const double limit = options.mark_tolerance_radii * result.radius_px[nearest.segment] + 1.0;
    if (nearest.distance > limit) {
      return fmt::format(
          "disagrees with the marks: marker {} at {} px is {:.1f} px from the centerline (limit {:.1f} px)",
          mark.marker, FormatPoint(mark.position_px), nearest.distance, limit);
    }
  }
  return std::nullopt;
}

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
                                   const std::vector<Mark>& frame_marks, const CenterlineOptions& options,
                                   bool start_at_tracked_base) {
  CenterlineResult result;
  result.base_px = base_frame_px;
  if (!segmentation.arm) {
    result.reason = "arm not found";
    return result;
  }
  const ArmComponent& whole = *segmentation.arm;
  const Vec offset(whole.roi.x, whole.roi.y);
  ArmRegion whole_arm{whole, segmentation.threshold, offset, base_frame_px - offset, cv::Mat()};
  cv::distanceTransform(whole.mask, whole_arm.distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  SkeletonGraph graph = PrunedSkeleton(whole_arm, options);
  const std::optional<ArmPart> arm_mask = ArmWithoutMantle(whole_arm, graph);
  ArmComponent without_mantle;
  if (arm_mask) {
    without_mantle = whole;
    without_mantle.mask = arm_mask->mask;
  }
  const ArmComponent& component = arm_mask ? without_mantle : whole;
  ArmRegion arm{component, segmentation.threshold, offset, whole_arm.base, whole_arm.distance};
  if (arm_mask) {
    cv::distanceTransform(component.mask, arm.distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
    graph = PrunedSkeleton(arm, options);
  }
  std::vector<Vec> marks;
  for (const Mark& mark : frame_marks) {
    if (mark.likelihood >= options.min_mark_likelihood) marks.push_back(mark.position_px - arm.offset);
  }

  if (const std::optional<ProximalEnd> proximal =
          MeasureProximalEnd(arm, graph, arm_mask && arm_mask->mantle ? &*arm_mask->mantle : nullptr)) {
    result.tracked_base_px = proximal->base + arm.offset;
    result.tracked_base_radius_px = proximal->radius;
    result.base_axis_offset_px = AxisOffset(*proximal, arm.base);
    if (start_at_tracked_base) {
      arm.base = proximal->base;
      result.base_px = *result.tracked_base_px;
    }
  }
  const std::optional<SkeletonPath> skeleton = TraceSkeleton(arm, std::move(graph), marks);
  if (!skeleton) {
    result.reason = "arm not found";
    return result;
  }
  // Past a mantle the path starts on a horn of the arm's end, up to a radius
  // beside the base and the margin beyond it: all of that is the base fork.
  const double path_base_radius = BaseRadius(arm, skeleton->path);
  const double base_radius =
      arm_mask ? std::max(path_base_radius, result.tracked_base_radius_px + arm_mask->margin_px) : path_base_radius;
  if (std::optional<std::string> problem = SkeletonProblem(arm, *skeleton, base_radius)) {
    result.reason = std::move(*problem);
    return result;
  }
  const double end_radius = EndRadius(arm, skeleton->path);
  const std::vector<Vec> polyline = TrimEnds(skeleton->path, arm.base, base_radius, end_radius);
  if (polyline.size() < 3) {
    result.reason = "arm not found (too short to trace)";
    return result;
  }
  Line line = RefineAcrossTheMask(arm, polyline, base_radius);
  FindTheTip(arm, end_radius, options.tip_inset_radii, line);
  Resample(line, arm.offset, options.points, result);
  if (std::optional<std::string> problem = CenterlineProblem(component, base_radius, frame_marks, options, result)) {
    result.reason = std::move(*problem);
    return result;
  }
  result.ok = true;
  return result;
}

}  // namespace octoarm::tracking
