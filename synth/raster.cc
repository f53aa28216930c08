#include "synth/raster.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <opencv2/imgproc.hpp>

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

}  // namespace

cv::Rect ArmOutline::Bounds(cv::Size image) const {
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  for (std::size_t i = 0; i < center_px.size(); ++i) {
    x0 = std::min(x0, center_px[i].x() - radius_px[i]);
    y0 = std::min(y0, center_px[i].y() - radius_px[i]);
    x1 = std::max(x1, center_px[i].x() + radius_px[i]);
    y1 = std::max(y1, center_px[i].y() + radius_px[i]);
  }
  // Keep far-off coordinates in int range before clipping.
  auto clamp = [](double v) { return std::clamp(v, -1e6, 1e6); };
  const int left = static_cast<int>(std::floor(clamp(x0))) - 1;
  const int top = static_cast<int>(std::floor(clamp(y0))) - 1;
  const int right = static_cast<int>(std::ceil(clamp(x1))) + 2;
  const int bottom = static_cast<int>(std::ceil(clamp(y1))) + 2;
  return cv::Rect(left, top, right - left, bottom - top) & cv::Rect(0, 0, image.width, image.height);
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
        const double u = length2 > 0 ? std::clamp((qx * d.x() + qy * d.y()) / length2, 0.0, 1.0) : 0.0;
        const double ex = qx - u * d.x(), ey = qy - u * d.y();
        const double distance2 = ex * ex + ey * ey;
        if (distance2 >= best_row[column]) continue;
        best_row[column] = static_cast<float>(distance2);
        s_row[column] = static_cast<float>(outline.s_m[i] + u * ds);
        // The camera reflects (image y points down), so lab-left is a negative image cross product.
        const double cross = d.x() * qy - d.y() * qx;
        const double radius = std::max(outline.radius_px[i] + u * dr, 1e-6);
        w_row[column] = static_cast<float>((cross > 0 ? -1.0 : 1.0) * std::sqrt(distance2) / radius);
      }
    }
  }
}

}  // namespace octoarm::synth
