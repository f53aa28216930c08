#include "synth/raster.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "synth/base_end.h"

namespace octoarm::synth {
namespace {

// Sub-pixel grid coordinates: sub-pixel j covers [j, j + 1) and is sampled
// at its centre; image pixel X covers [X - 0.5, X + 0.5).
Eigen::Vector2d ToSubpixel(const Eigen::Vector2d& p, cv::Rect roi, int supersample) {
  return {(p.x() - roi.x + 0.5) * supersample, (p.y() - roi.y + 0.5) * supersample};
}

// Sets every sub-pixel whose centre lies in the convex polygon. Written here
// rather than with cv::fillConvexPoly, which rounds edges outward (it grows a
// 200 px square by about a pixel per side) and would bias the area.
void FillConvex(cv::Mat& mask, const Eigen::Vector2d* points, int count) {
  double y_min = points[0].y(), y_max = points[0].y();
  for (int i = 1; i < count; ++i) {
    y_min = std::min(y_min, points[i].y());
    y_max = std::max(y_max, points[i].y());
  }
  const int row_begin = std::max(0, static_cast<int>(std::ceil(y_min - 0.5)));
  const int row_end = std::min(mask.rows, static_cast<int>(std::ceil(y_max - 0.5)));
  for (int row = row_begin; row < row_end; ++row) {
    const double y = row + 0.5;
    double x_left = std::numeric_limits<double>::infinity();
    double x_right = -x_left;
    for (int i = 0; i < count; ++i) {
      const Eigen::Vector2d& a = points[i];
      const Eigen::Vector2d& b = points[(i + 1) % count];
      if ((a.y() <= y) == (b.y() <= y)) continue;  // half-open: shared vertices count once.
      const double x = a.x() + (y - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      x_left = std::min(x_left, x);
      x_right = std::max(x_right, x);
    }
    if (!(x_left < x_right)) continue;
    const int begin = std::max(0, static_cast<int>(std::ceil(x_left - 0.5)));
    const int end = std::min(mask.cols, static_cast<int>(std::ceil(x_right - 0.5)));
    if (end > begin) std::memset(mask.ptr<unsigned char>(row) + begin, 255, end - begin);
  }
}

void FillDisc(cv::Mat& mask, const Eigen::Vector2d& center, double radius) {
  const int row_begin = std::max(0, static_cast<int>(std::ceil(center.y() - radius - 0.5)));
  const int row_end = std::min(mask.rows, static_cast<int>(std::ceil(center.y() + radius - 0.5)));
  for (int row = row_begin; row < row_end; ++row) {
    const double dy = row + 0.5 - center.y();
    const double half = std::sqrt(std::max(0.0, radius * radius - dy * dy));
    const int begin = std::max(0, static_cast<int>(std::ceil(center.x() - half - 0.5)));
    const int end = std::min(mask.cols, static_cast<int>(std::ceil(center.x() + half - 0.5)));
    if (end > begin) std::memset(mask.ptr<unsigned char>(row) + begin, 255, end - begin);
  }
}

// Sets every sub-pixel whose centre lies in the ellipse (sub-pixel units):
// per row, the span where the ellipse's quadratic form is at most 1.
void FillEllipse(cv::Mat& mask, const EllipsePx& ellipse) {
  const Eigen::Vector2d& c = ellipse.center_px;
  const Eigen::Vector2d e1 = ellipse.axis_px, e2(-e1.y(), e1.x());
  const double a2 = ellipse.radii_px.x() * ellipse.radii_px.x(), b2 = ellipse.radii_px.y() * ellipse.radii_px.y();
  if (!(a2 > 0 && b2 > 0)) return;
  // With d = (dx, dy) from the centre, (d.e1 / a)^2 + (d.e2 / b)^2 <= 1 is
  // xx dx^2 + 2 xy dx dy + yy dy^2 <= 1: a quadratic in dx per row.
  const double xx = e1.x() * e1.x() / a2 + e2.x() * e2.x() / b2;
  const double xy = e1.x() * e1.y() / a2 + e2.x() * e2.y() / b2;
  const double yy = e1.y() * e1.y() / a2 + e2.y() * e2.y() / b2;
  const double half_height = std::sqrt(a2 * e1.y() * e1.y() + b2 * e2.y() * e2.y());
  const int row_begin = std::max(0, static_cast<int>(std::ceil(c.y() - half_height - 0.5)));
  const int row_end = std::min(mask.rows, static_cast<int>(std::ceil(c.y() + half_height - 0.5)));
  for (int row = row_begin; row < row_end; ++row) {
    const double dy = row + 0.5 - c.y();
    const double qb = 2 * xy * dy, qc = yy * dy * dy - 1;
    const double discriminant = qb * qb - 4 * xx * qc;
    if (discriminant <= 0) continue;
    const double root = std::sqrt(discriminant);
    const double x_left = c.x() + (-qb - root) / (2 * xx), x_right = c.x() + (-qb + root) / (2 * xx);
    const int begin = std::max(0, static_cast<int>(std::ceil(x_left - 0.5)));
    const int end = std::min(mask.cols, static_cast<int>(std::ceil(x_right - 0.5)));
    if (end > begin) std::memset(mask.ptr<unsigned char>(row) + begin, 255, end - begin);
  }
}

// A zeroed sub-pixel mask for `roi`. The buffer is kept per thread: fresh
// multi-megabyte allocations every frame cost more in page faults than the
// rasterisation itself.
cv::Mat& ScratchMask(cv::Rect roi, int supersample) {
  thread_local cv::Mat mask;
  mask.create(roi.height * supersample, roi.width * supersample, CV_8U);
  mask.setTo(0);
  return mask;
}

// Averages supersample x supersample blocks (INTER_AREA at an integer factor is an exact box mean).
cv::Mat Downsample(const cv::Mat& mask, cv::Size size, int supersample) {
  if (supersample == 1) return mask.clone();
  cv::Mat coverage;
  cv::resize(mask, coverage, size, 0, 0, cv::INTER_AREA);
  return coverage;
}

// Unit tangent at node i from its neighbours (one-sided at the ends).
Eigen::Vector2d TangentAt(const std::vector<Eigen::Vector2d>& c, std::size_t i) {
  const std::size_t a = i == 0 ? 0 : i - 1;
  const std::size_t b = i + 1 == c.size() ? i : i + 1;
  Eigen::Vector2d d = c[b] - c[a];
  if (d.norm() == 0) d = Eigen::Vector2d(1, 0);  // coincident nodes: any direction.
  return d.normalized();
}

// The pixels of the box [low, high] (image coordinates), with a one-pixel margin, clipped to `image`.
cv::Rect PixelBox(const Eigen::Vector2d& low, const Eigen::Vector2d& high, cv::Size image) {
  // Keep far-off coordinates in int range before clipping.
  auto clamp = [](double v) { return std::clamp(v, -1e6, 1e6); };
  const int left = static_cast<int>(std::floor(clamp(low.x()))) - 1;
  const int top = static_cast<int>(std::floor(clamp(low.y()))) - 1;
  const int right = static_cast<int>(std::ceil(clamp(high.x()))) + 2;
  const int bottom = static_cast<int>(std::ceil(clamp(high.y()))) + 2;
  return cv::Rect(left, top, right - left, bottom - top) & cv::Rect(0, 0, image.width, image.height);
}

// How far the body continues beyond the image border with base_end "edge":
// enough that an end cut at up to about 75 degrees to the border is outside too.
constexpr double kEdgeOvershootRadii = 4.0;
constexpr double kEdgeOvershootPx = 3.0;

// The distance from `from` along the unit `direction` to the border of the
// image's pixel area [-0.5, size - 0.5]^2; 0 when `from` is outside it.
double DistanceToImageBorder(const Eigen::Vector2d& from, const Eigen::Vector2d& direction, cv::Size image) {
  const Eigen::Vector2d low(-0.5, -0.5), high(image.width - 0.5, image.height - 0.5);
  if ((from.array() < low.array()).any() || (from.array() > high.array()).any()) return 0.0;
  double distance = std::numeric_limits<double>::infinity();
  for (int axis = 0; axis < 2; ++axis) {
    if (direction[axis] > 0) distance = std::min(distance, (high[axis] - from[axis]) / direction[axis]);
    if (direction[axis] < 0) distance = std::min(distance, (low[axis] - from[axis]) / direction[axis]);
  }
  return std::isfinite(distance) ? distance : 0.0;
}

// Continues the body straight behind its first node for `length_px`, at
// that node's radius; the piece's arc lengths run below the base's.
void ExtendBehindBase(ArmOutline& outline, double length_px, double meters_per_pixel) {
  if (!(length_px > 0)) return;
  const Eigen::Vector2d back = -TangentAt(outline.center_px, 0);
  outline.center_px.insert(outline.center_px.begin(), outline.center_px.front() + length_px * back);
  outline.s_m.insert(outline.s_m.begin(), outline.s_m.front() - length_px * meters_per_pixel);
  outline.radius_px.insert(outline.radius_px.begin(), outline.radius_px.front());
}

// The lab mantle through the camera (a similarity, so an ellipse stays one).
EllipsePx ProjectMantle(const Mantle& mantle, const Camera& camera) {
  EllipsePx ellipse;
  ellipse.center_px = camera.PixelFromLab(mantle.center_m);
  ellipse.axis_px = (camera.PixelFromLab(mantle.center_m + mantle.axis) - ellipse.center_px).normalized();
  ellipse.radii_px = mantle.radii_m / camera.meters_per_pixel();
  return ellipse;
}

}  // namespace

cv::Rect EllipsePx::Bounds(cv::Size image) const {
  const Eigen::Vector2d e = axis_px;
  const double a = radii_px.x(), b = radii_px.y();
  const Eigen::Vector2d half(std::hypot(a * e.x(), b * e.y()), std::hypot(a * e.y(), b * e.x()));
  return PixelBox(center_px - half, center_px + half, image);
}

cv::Rect ArmOutline::Bounds(cv::Size image) const {
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  for (std::size_t i = 0; i < center_px.size(); ++i) {
    x0 = std::min(x0, center_px[i].x() - radius_px[i]);
    y0 = std::min(y0, center_px[i].y() - radius_px[i]);
    x1 = std::max(x1, center_px[i].x() + radius_px[i]);
    y1 = std::max(y1, center_px[i].y() + radius_px[i]);
  }
  const cv::Rect body = PixelBox({x0, y0}, {x1, y1}, image);
  return mantle ? body | mantle->Bounds(image) : body;
}

ArmOutline ProjectArm(const ArmPose& pose, const RodParameters& rod, const Camera& camera) {
  ArmOutline outline;
  outline.s_m = pose.s_m;
  outline.center_px.reserve(pose.s_m.size());
  outline.radius_px.reserve(pose.s_m.size());
  for (std::size_t i = 0; i < pose.s_m.size(); ++i) {
    outline.center_px.push_back(camera.PixelFromLab({pose.x_m[i], pose.y_m[i]}));
    outline.radius_px.push_back(rod.RadiusAt(pose.s_m[i]) / camera.meters_per_pixel());
  }
  return outline;
}

ArmOutline ProjectArm(const ArmPose& pose, const RodParameters& rod, const Camera& camera,
                      const RenderParameters& render) {
  ArmOutline outline = ProjectArm(pose, rod, camera);
  if (outline.center_px.size() < 2) return outline;
  const double mpp = camera.meters_per_pixel();
  if (render.base_end == "round") {
    outline.round_base = true;
  } else if (render.base_end == "edge") {
    const cv::Size image(render.width_px, render.height_px);
    const double r0_px = outline.radius_px.front();
    const double border = DistanceToImageBorder(outline.center_px.front(), -TangentAt(outline.center_px, 0), image);
    ExtendBehindBase(outline, border + kEdgeOvershootRadii * r0_px + kEdgeOvershootPx, mpp);
  } else if (render.base_end == "body") {
    const Mantle mantle = MantleAt(pose.x_m, pose.y_m, render);
    outline.mantle = ProjectMantle(mantle, camera);
    ExtendBehindBase(outline, std::max(0.0, -render.BodyOffset().x()) / mpp, mpp);
  }
  return outline;
}

cv::Mat RasterizeArmCoverage(const ArmOutline& outline, cv::Rect roi, int supersample) {
  const std::vector<Eigen::Vector2d>& c = outline.center_px;
  if (c.size() < 2 || roi.empty()) return cv::Mat::zeros(roi.size(), CV_8U);
  cv::Mat& mask = ScratchMask(roi, supersample);
  // Offsets along the node normals: neighbouring quads share their edge exactly, so there are no cracks.
  std::vector<Eigen::Vector2d> left(c.size()), right(c.size());
  for (std::size_t i = 0; i < c.size(); ++i) {
    const Eigen::Vector2d t = TangentAt(c, i);
    const Eigen::Vector2d n(-t.y(), t.x());
    left[i] = ToSubpixel(c[i] + outline.radius_px[i] * n, roi, supersample);
    right[i] = ToSubpixel(c[i] - outline.radius_px[i] * n, roi, supersample);
  }
  for (std::size_t i = 0; i + 1 < c.size(); ++i) {
    const Eigen::Vector2d quad[4] = {left[i], left[i + 1], right[i + 1], right[i]};
    FillConvex(mask, quad, 4);
  }
  FillDisc(mask, ToSubpixel(c.back(), roi, supersample), outline.radius_px.back() * supersample);
  if (outline.round_base) {
    FillDisc(mask, ToSubpixel(c.front(), roi, supersample), outline.radius_px.front() * supersample);
  }
  return Downsample(mask, roi.size(), supersample);
}

cv::Mat RenderCoverageMask(const ArmOutline& outline, cv::Size image, int supersample) {
  cv::Mat full = cv::Mat::zeros(image, CV_32F);
  const cv::Rect roi = outline.Bounds(image);
  if (roi.empty()) return full;
  cv::Mat coverage = RasterizeArmCoverage(outline, roi, supersample);
  coverage.convertTo(full(roi), CV_32F, 1.0 / 255.0);
  return full;
}

cv::Mat RasterizeDiscCoverage(const Eigen::Vector2d& center_px, double radius_px, cv::Rect roi, int supersample) {
  if (roi.empty()) return cv::Mat::zeros(roi.size(), CV_8U);
  cv::Mat& mask = ScratchMask(roi, supersample);
  FillDisc(mask, ToSubpixel(center_px, roi, supersample), radius_px * supersample);
  return Downsample(mask, roi.size(), supersample);
}

cv::Mat RasterizeEllipseCoverage(const EllipsePx& ellipse, cv::Rect roi, int supersample) {
  if (roi.empty()) return cv::Mat::zeros(roi.size(), CV_8U);
  cv::Mat& mask = ScratchMask(roi, supersample);
  EllipsePx subpixel = ellipse;
  subpixel.center_px = ToSubpixel(ellipse.center_px, roi, supersample);
  subpixel.radii_px = ellipse.radii_px * supersample;
  FillEllipse(mask, subpixel);
  return Downsample(mask, roi.size(), supersample);
}

void MaterialCoordinates(const ArmOutline& outline, cv::Rect roi, const cv::Mat& coverage, cv::Mat& s_m, cv::Mat& w) {
  // create() keeps a caller's buffer of the right size (see ScratchMask).
  s_m.create(roi.size(), CV_32F);
  s_m.setTo(0);
  w.create(roi.size(), CV_32F);
  w.setTo(0);
  thread_local cv::Mat best;
  best.create(roi.size(), CV_32F);
  best.setTo(std::numeric_limits<float>::infinity());
  const std::vector<Eigen::Vector2d>& c = outline.center_px;
  // Each pixel takes the nearest point of the centerline polyline (a z-buffer on the distance).
  // ProjectOntoSegment (core/polyline.h) written out: per pixel, the call
  // makes this loop 1.5 times slower, and its nearest point rounds
  // differently, which would change the rendered bytes.
  for (std::size_t i = 0; i + 1 < c.size(); ++i) {
    const Eigen::Vector2d a = c[i];
    const Eigen::Vector2d d = c[i + 1] - a;
    const double length2 = d.squaredNorm();
    const double reach = std::max(outline.radius_px[i], outline.radius_px[i + 1]) + 1.5;
    const int x0 = std::max(roi.x, static_cast<int>(std::floor(std::min(a.x(), c[i + 1].x()) - reach)));
    const int x1 = std::min(roi.x + roi.width - 1, static_cast<int>(std::ceil(std::max(a.x(), c[i + 1].x()) + reach)));
    const int y0 = std::max(roi.y, static_cast<int>(std::floor(std::min(a.y(), c[i + 1].y()) - reach)));
    const int y1 = std::min(roi.y + roi.height - 1, static_cast<int>(std::ceil(std::max(a.y(), c[i + 1].y()) + reach)));
    const double ds = outline.s_m[i + 1] - outline.s_m[i];
    const double dr = outline.radius_px[i + 1] - outline.radius_px[i];
    for (int y = y0; y <= y1; ++y) {
      const unsigned char* alpha = coverage.ptr<unsigned char>(y - roi.y);
      float* best_row = best.ptr<float>(y - roi.y);
      float* s_row = s_m.ptr<float>(y - roi.y);
      float* w_row = w.ptr<float>(y - roi.y);
      for (int x = x0; x <= x1; ++x) {
        const int column = x - roi.x;
        if (alpha[column] == 0) continue;
        const double qx = x - a.x(), qy = y - a.y();
        const double along = length2 > 0 ? (qx * d.x() + qy * d.y()) / length2 : 0.0;
        const double u = length2 > 0 ? std::clamp(along, 0.0, 1.0) : 0.0;
        const double ex = qx - u * d.x(), ey = qy - u * d.y();
        const double distance2 = ex * ex + ey * ey;
        if (distance2 >= best_row[column]) continue;
        best_row[column] = static_cast<float>(distance2);
        s_row[column] = static_cast<float>(outline.s_m[i] + u * ds);
        // The camera reflects (image y points down), so lab-left is a negative image cross product.
        const double cross = d.x() * qy - d.y() * qx;
        const double radius = std::max(outline.radius_px[i] + u * dr, 1e-6);
        // In a round base's cap, w is the offset across the axis, not the
        // distance to the base: the skin at s = 0 continues without a seam.
        const bool in_cap = i == 0 && outline.round_base && along < 0;
        const double offset = in_cap ? std::abs(cross) / std::sqrt(length2) : std::sqrt(distance2);
        w_row[column] = static_cast<float>((cross > 0 ? -1.0 : 1.0) * offset / radius);
      }
    }
  }
}

}  // namespace octoarm::synth
