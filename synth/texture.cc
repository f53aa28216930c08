#include "synth/texture.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "synth/raster.h"

namespace octoarm::synth {
namespace {

// Smooth random field in [-1, 1] of `size`, varying over about `cell_px`:
// uniform values on a coarse grid, interpolated bicubically.
cv::Mat SmoothNoise(cv::Size size, double cell_px, std::mt19937_64& rng) {
  const int cols = std::max(2, static_cast<int>(std::ceil(size.width / cell_px)) + 1);
  const int rows = std::max(2, static_cast<int>(std::ceil(size.height / cell_px)) + 1);
  cv::Mat grid(rows, cols, CV_32F);
  std::uniform_real_distribution<float> uniform(-1.0f, 1.0f);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) grid.at<float>(r, c) = uniform(rng);
  }
  cv::Mat field;
  cv::resize(grid, field, size, 0, 0, cv::INTER_CUBIC);
  return field;
}

}  // namespace

cv::Mat MakeBackground(const RenderParameters& render, std::mt19937_64& rng) {
  const cv::Size size(render.width_px, render.height_px);
  const double meters_per_pixel = render.meters_per_pixel.value_or(kDefaultMetersPerPixel);
  const cv::Vec3f tank(92, 108, 100);  // BGR, a greenish-grey tank floor.
  cv::Mat bgr(size, CV_32FC3, cv::Scalar(tank[0], tank[1], tank[2]));
  if (!render.textured_background) {
    cv::Mat flat;
    bgr.convertTo(flat, CV_8UC3);
    return flat;
  }
  // Blotches at two scales: broad (a fifth of the image) and finer (about 1 cm).
  const cv::Mat broad = SmoothNoise(size, std::max(size.width, size.height) / 5.0, rng);
  const cv::Mat fine = SmoothNoise(size, std::max(4.0, 0.01 / meters_per_pixel), rng);
  const cv::Mat tint = SmoothNoise(size, std::max(size.width, size.height) / 3.0, rng);
  for (int y = 0; y < size.height; ++y) {
    cv::Vec3f* row = bgr.ptr<cv::Vec3f>(y);
    for (int x = 0; x < size.width; ++x) {
      const float light = 1.0f + 0.16f * broad.at<float>(y, x) + 0.06f * fine.at<float>(y, x);
      const float t = 6.0f * tint.at<float>(y, x);
      row[x] = cv::Vec3f(row[x][0] * light + t, row[x][1] * light, row[x][2] * light - t);
    }
  }
  cv::Mat out;
  bgr.convertTo(out, CV_8UC3);
  // Stones: 4-15 mm pebbles, each with a soft shadow, in random greys.
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int k = 0; k < render.stones; ++k) {
    const cv::Point2d center(unit(rng) * size.width, unit(rng) * size.height);
    const double major_px = (0.004 + 0.011 * unit(rng)) / meters_per_pixel;
    const double minor_px = major_px * (0.5 + 0.4 * unit(rng));
    const double angle_deg = 180 * unit(rng);
    const double grey = 55 + 100 * unit(rng);
    const cv::Scalar colour(grey + 8 * (unit(rng) - 0.5), grey + 6 * (unit(rng) - 0.5), grey + 10 * (unit(rng) - 0.5));
    constexpr int kShift = 4;  // sub-pixel centres and axes.
    auto fixed = [](double v) { return static_cast<int>(std::lround(v * (1 << kShift))); };
    const cv::Size axes(fixed(major_px), fixed(minor_px));
    cv::Mat shadow = out.clone();
    cv::ellipse(shadow, cv::Point(fixed(center.x + 0.15 * minor_px), fixed(center.y + 0.2 * minor_px)), axes, angle_deg,
                0, 360, cv::Scalar(40, 48, 44), cv::FILLED, cv::LINE_AA, kShift);
    cv::addWeighted(out, 0.55, shadow, 0.45, 0, out);
    cv::ellipse(out, cv::Point(fixed(center.x), fixed(center.y)), axes, angle_deg, 0, 360, colour, cv::FILLED,
                cv::LINE_AA, kShift);
  }
  return out;
}

ObstacleImage MakeObstacleImage(const Eigen::Vector2d& center_px, double radius_px, cv::Size image, int supersample,
                                std::mt19937_64& rng) {
  ObstacleImage obstacle;
  const cv::Point corner(static_cast<int>(std::floor(center_px.x() - radius_px)) - 1,
                         static_cast<int>(std::floor(center_px.y() - radius_px)) - 1);
  const cv::Point far(static_cast<int>(std::ceil(center_px.x() + radius_px)) + 2,
                      static_cast<int>(std::ceil(center_px.y() + radius_px)) + 2);
  obstacle.roi = cv::Rect(corner, far) & cv::Rect(cv::Point(0, 0), image);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double grey = 132 + 28 * unit(rng);
  const cv::Vec3f colour(static_cast<float>(grey - 5), static_cast<float>(grey), static_cast<float>(grey + 4));
  // The mottle is drawn over the whole disc, so a disc cut by the border keeps its look.
  const cv::Size disc(far.x - corner.x, far.y - corner.y);
  const cv::Mat coarse = SmoothNoise(disc, std::max(3.0, radius_px / 4), rng);
  const cv::Mat fine = SmoothNoise(disc, std::max(2.0, radius_px / 12), rng);
  if (obstacle.roi.empty()) return obstacle;
  const cv::Mat coverage = RasterizeDiscCoverage(center_px, radius_px, obstacle.roi, supersample);
  coverage.convertTo(obstacle.alpha, CV_32F, 1.0 / 255.0);
  obstacle.bgr.create(obstacle.roi.size(), CV_32FC3);
  // Light from the upper left and above the tank (image y points down).
  const Eigen::Vector3d light = Eigen::Vector3d(-0.45, -0.55, 1.0).normalized();
  constexpr double kFlatten = 0.7;  // the dome's slope at its rim, relative to a hemisphere.
  for (int y = 0; y < obstacle.roi.height; ++y) {
    cv::Vec3f* row = obstacle.bgr.ptr<cv::Vec3f>(y);
    const int disc_y = obstacle.roi.y + y - corner.y;
    for (int x = 0; x < obstacle.roi.width; ++x) {
      const int disc_x = obstacle.roi.x + x - corner.x;
      Eigen::Vector2d d = (Eigen::Vector2d(obstacle.roi.x + x, obstacle.roi.y + y) - center_px) / radius_px;
      if (d.norm() > 1) d.normalize();
      const Eigen::Vector3d normal(kFlatten * d.x(), kFlatten * d.y(),
                                   std::sqrt(1 - kFlatten * kFlatten * d.squaredNorm()));
      const double shade = 0.6 + 0.45 * std::max(0.0, normal.dot(light));
      const double texture = 1.0 + 0.12 * coarse.at<float>(disc_y, disc_x) + 0.06 * fine.at<float>(disc_y, disc_x);
      row[x] = colour * static_cast<float>(shade * texture);
    }
  }
  return obstacle;
}

void DrawObstacleImage(const ObstacleImage& obstacle, cv::Mat& canvas, cv::Point origin) {
  const cv::Rect roi = obstacle.roi & cv::Rect(origin, canvas.size());
  for (int y = 0; y < roi.height; ++y) {
    const float* alpha = obstacle.alpha.ptr<float>(roi.y - obstacle.roi.y + y) + (roi.x - obstacle.roi.x);
    const cv::Vec3f* colour = obstacle.bgr.ptr<cv::Vec3f>(roi.y - obstacle.roi.y + y) + (roi.x - obstacle.roi.x);
    cv::Vec3f* out = canvas.ptr<cv::Vec3f>(roi.y - origin.y + y) + (roi.x - origin.x);
    for (int x = 0; x < roi.width; ++x) {
      if (alpha[x] == 0) continue;
      out[x] = (1.0f - alpha[x]) * out[x] + alpha[x] * colour[x];
    }
  }
}

std::vector<double> SuckerArcLengths(double arm_length_m, int count, const std::vector<double>& marker_arclengths_m) {
  std::vector<double> s = marker_arclengths_m;
  if (count > 0) {
    const double spacing = arm_length_m / count;
    for (int k = 0; k < count; ++k) {
      const double candidate = (k + 0.5) * spacing;
      const bool crowded = std::any_of(marker_arclengths_m.begin(), marker_arclengths_m.end(),
                                       [&](double m) { return std::abs(m - candidate) < 0.6 * spacing; });
      if (!crowded) s.push_back(candidate);
    }
  }
  std::sort(s.begin(), s.end());
  return s;
}

SkinTexture::SkinTexture(const RodParameters& rod, const RenderParameters& render,
                         const std::vector<double>& sucker_arclengths_m, std::mt19937_64& rng) {
  // 0.05 mm along the arm and 65 samples across resolve a sucker near the tip.
  ds_m_ = 5e-5;
  const int rows = static_cast<int>(std::ceil(rod.length_m / ds_m_)) + 1;
  const int cols = 65;
  rows_scale_ = static_cast<float>(1.0 / ds_m_);
  cols_scale_ = 0.5f * (cols - 1);
  const cv::Vec3f skin(78, 98, 158);      // BGR, a brownish-pink octopus skin.
  const cv::Vec3f sucker(196, 208, 226);  // pale sucker rims.
  cv::Mat mottle = cv::Mat::zeros(rows, cols, CV_32F), spots = mottle.clone();
  if (render.skin_texture) {
    // Blobs about 3 mm along and a third of the width across; finer 1 mm spots.
    mottle = SmoothNoise(cv::Size(cols, rows), 0.003 / ds_m_, rng);
    cv::Mat across = SmoothNoise(cv::Size(cols, rows / 60 + 2), 20, rng);  // decorrelates the two axes.
    cv::Mat across_full;
    cv::resize(across, across_full, cv::Size(cols, rows), 0, 0, cv::INTER_LINEAR);
    mottle = 0.7 * mottle + 0.3 * across_full;
    spots = SmoothNoise(cv::Size(cols, rows), 0.001 / ds_m_, rng);
  }
  bgr_.create(rows, cols, CV_32FC3);
  for (int r = 0; r < rows; ++r) {
    const double s = r * ds_m_;
    const double radius_m = rod.RadiusAt(std::min(s, rod.length_m));
    cv::Vec3f* row = bgr_.ptr<cv::Vec3f>(r);
    for (int c = 0; c < cols; ++c) {
      const double w = -1.0 + 2.0 * c / (cols - 1);
      // A lit cylinder: darker towards both edges.
      const float shade = static_cast<float>(0.55 + 0.45 * std::sqrt(std::max(0.0, 1.0 - w * w)));
      const float texture = 1.0f + 0.22f * mottle.at<float>(r, c) + 0.10f * std::max(0.0f, spots.at<float>(r, c));
      cv::Vec3f colour = skin * (texture * shade);
      // Nearest sucker in material distance (w scaled to metres by the local radius).
      for (double sk : sucker_arclengths_m) {
        const double rs = kSuckerRadius * rod.RadiusAt(sk);
        if (std::abs(s - sk) > rs) continue;
        const double dw_m = (w - kSuckerW) * radius_m;
        const double distance = std::hypot(s - sk, dw_m);
        // A soft rim, and a darker centre (the sucker's opening).
        const double edge = std::clamp((rs - distance) / (0.3 * rs), 0.0, 1.0);
        const double centre = distance < 0.35 * rs ? 0.82 : 1.0;
        colour = (1.0f - static_cast<float>(edge)) * colour + static_cast<float>(edge * centre * shade) * sucker;
      }
      row[c] = colour;
    }
  }
}

cv::Vec3f SkinTexture::Sample(float s_m, float w) const {
  const float fr = std::clamp(s_m * rows_scale_, 0.0f, static_cast<float>(bgr_.rows - 1));
  const float fc =
      std::clamp((std::clamp(w, -1.0f, 1.0f) + 1.0f) * cols_scale_, 0.0f, static_cast<float>(bgr_.cols - 1));
  const int r0 = std::min(static_cast<int>(fr), bgr_.rows - 2);
  const int c0 = std::min(static_cast<int>(fc), bgr_.cols - 2);
  const float a = fr - r0, b = fc - c0;
  const cv::Vec3f* row0 = bgr_.ptr<cv::Vec3f>(r0);
  const cv::Vec3f* row1 = bgr_.ptr<cv::Vec3f>(r0 + 1);
  return (1 - a) * ((1 - b) * row0[c0] + b * row0[c0 + 1]) + a * ((1 - b) * row1[c0] + b * row1[c0 + 1]);
}

MantleTexture::MantleTexture(const RenderParameters& render, std::mt19937_64& rng) {
  // Texels square in metres, at most 257 per axis; mottle at the skin's scales (3 mm blobs, 1 mm spots).
  const double a = render.body_radii_m.x(), b = render.body_radii_m.y();
  const double texel_m = std::max(2 * std::max(a, b) / 256, 1e-9);
  // Clamped, so unusable radii (RenderSession refuses them) still give 2 to 257 texels.
  auto texels = [&](double extent_m) {
    return static_cast<int>(std::clamp(std::ceil(extent_m / texel_m), 1.0, 256.0)) + 1;
  };
  const cv::Size size(texels(2 * a), texels(2 * b));
  cv::Mat mottle = cv::Mat::zeros(size, CV_32F), spots = mottle.clone();
  if (render.skin_texture) {
    mottle = SmoothNoise(size, std::max(2.0, 0.003 / texel_m), rng);
    spots = SmoothNoise(size, std::max(2.0, 0.001 / texel_m), rng);
  }
  const cv::Vec3f mantle = cv::Vec3f(78, 98, 158) * 0.85f;  // the skin's BGR, darker.
  bgr_.create(size, CV_32FC3);
  for (int r = 0; r < size.height; ++r) {
    const double v = -1.0 + 2.0 * r / (size.height - 1);
    cv::Vec3f* row = bgr_.ptr<cv::Vec3f>(r);
    for (int c = 0; c < size.width; ++c) {
      const double u = -1.0 + 2.0 * c / (size.width - 1);
      const float shade = static_cast<float>(0.55 + 0.45 * std::sqrt(std::max(0.0, 1.0 - u * u - v * v)));
      const float texture = 1.0f + 0.22f * mottle.at<float>(r, c) + 0.10f * std::max(0.0f, spots.at<float>(r, c));
      row[c] = mantle * (texture * shade);
    }
  }
}

cv::Vec3f MantleTexture::Sample(double u, double v) const {
  const double rho = std::hypot(u, v);
  if (rho > 1) {
    u /= rho;
    v /= rho;
  }
  const float fc = static_cast<float>((u + 1) * 0.5 * (bgr_.cols - 1));
  const float fr = static_cast<float>((v + 1) * 0.5 * (bgr_.rows - 1));
  const int c0 = std::clamp(static_cast<int>(fc), 0, bgr_.cols - 2);
  const int r0 = std::clamp(static_cast<int>(fr), 0, bgr_.rows - 2);
  const float a = fr - r0, b = fc - c0;
  const cv::Vec3f* row0 = bgr_.ptr<cv::Vec3f>(r0);
  const cv::Vec3f* row1 = bgr_.ptr<cv::Vec3f>(r0 + 1);
  return (1 - a) * ((1 - b) * row0[c0] + b * row0[c0 + 1]) + a * ((1 - b) * row1[c0] + b * row1[c0 + 1]);
}

}  // namespace octoarm::synth
