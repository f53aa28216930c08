#include "synth/frame_renderer.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

namespace octoarm::synth {
namespace {

// Fixed stripes for the final pass: each reads the noise pool at its own
// offset drawn from the frame's seed, so a frame does not depend on the
// number of threads.
constexpr int kNoiseStripes = 8;

// SplitMix64: decorrelates the stripes' offsets drawn from one frame seed.
std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// `render` with an unset camera filled in with the defaults.
RenderParameters WithCamera(RenderParameters render) {
  if (!render.meters_per_pixel) render.meters_per_pixel = kDefaultMetersPerPixel;
  if (!render.base_px) render.base_px = DefaultBasePx();
  return render;
}

// The image rectangle `canvas` covers when its pixel (0, 0) is image pixel `origin`.
cv::Rect CanvasRect(const cv::Mat& canvas, cv::Point origin) { return {origin, canvas.size()}; }

}  // namespace

FrameRenderer::FrameRenderer(const RodParameters& rod, const RenderParameters& render,
                             const std::vector<double>& marker_arclengths_m, std::mt19937_64& rng,
                             const std::vector<Obstacle>& obstacles)
    : rod_(rod),
      render_(WithCamera(render)),
      camera_(*render_.meters_per_pixel, *render_.base_px, render_.base_direction_px),
      background_(MakeBackground(render_, rng)),
      skin_(rod, render_, SuckerArcLengths(rod.length_m, render_.suckers, marker_arclengths_m), rng) {
  background_.convertTo(background_f32_, CV_32FC3);
  std::mt19937_64 obstacle_rng(SplitMix64(render_.seed ^ 0x6f62737461636c65ull));  // "obstacle"
  for (const Obstacle& obstacle : obstacles) {
    ObstacleImage image =
        MakeObstacleImage(camera_.PixelFromLab(obstacle.center_m), obstacle.radius_m / camera_.meters_per_pixel(),
                          background_.size(), render_.supersample, obstacle_rng);
    if (!image.roi.empty()) obstacles_.push_back(std::move(image));
  }
  if (!obstacles_.empty()) {
    // The background is the empty scene: the obstacles belong to it.
    if (render_.obstacles_above_arm) scene_f32_ = background_f32_.clone();
    DrawObstacles(background_f32_);
    background_f32_.convertTo(background_, CV_8UC3);
    background_.convertTo(background_f32_, CV_32FC3);
  }
  if (render_.base_end == "body") {
    // A generator of its own, so the mantle leaves every other random choice unchanged.
    std::mt19937_64 mantle_rng(SplitMix64(render_.seed ^ 0x6d616e746c65ull));  // "mantle"
    mantle_.emplace(render_, mantle_rng);
  }
  flicker_phase_rad_ = std::uniform_real_distribution<double>(0.0, 2 * std::numbers::pi)(rng);
  // Sensor noise: a pool of standard normal values drawn once, read by each
  // frame stripe at a random offset. Drawing ~1M fresh normals per frame
  // costs half the frame time; offsets into a pool of at least 2M values
  // give noise no tracker can tell from fresh.
  const std::size_t stripe_values =
      static_cast<std::size_t>((render.height_px + kNoiseStripes - 1) / kNoiseStripes + 1) * render.width_px * 3;
  noise_pool_.create(1, static_cast<int>(std::max<std::size_t>(1 << 21, 4 * stripe_values)), CV_32F);
  cv::RNG pool_rng(rng());
  pool_rng.fill(noise_pool_, cv::RNG::NORMAL, 0.0, 1.0);
}

double FrameRenderer::GainAt(double t_s) const {
  return 1.0 + render_.flicker_amplitude *
                   std::sin(2 * std::numbers::pi * render_.flicker_frequency_hz * t_s + flicker_phase_rad_);
}

cv::Rect FrameRenderer::ArmBounds(const ArmPose& pose) const { return Outline(pose).Bounds(background_.size()); }

ArmOutline FrameRenderer::Outline(const ArmPose& pose) const { return ProjectArm(pose, rod_, camera_, render_); }

cv::Rect FrameRenderer::DistractorBounds(const Eigen::Vector2d& center_px) const {
  const double radius = render_.distractor_radius_px;
  return cv::Rect(static_cast<int>(std::floor(center_px.x() - radius)) - 1,
                  static_cast<int>(std::floor(center_px.y() - radius)) - 1, static_cast<int>(2 * radius) + 4,
                  static_cast<int>(2 * radius) + 4) &
         cv::Rect(0, 0, background_.cols, background_.rows);
}

void FrameRenderer::DrawArm(const ArmPose& pose, cv::Mat& canvas, cv::Point origin) const {
  const ArmOutline outline = Outline(pose);
  const cv::Rect roi = outline.Bounds(background_.size()) & CanvasRect(canvas, origin);
  if (roi.empty()) return;
  const cv::Mat coverage = RasterizeArmCoverage(outline, roi, render_.supersample);
  thread_local cv::Mat s_m, w;  // reused: see raster.cc's ScratchMask.
  MaterialCoordinates(outline, roi, coverage, s_m, w);
  for (int y = 0; y < roi.height; ++y) {
    const unsigned char* alpha = coverage.ptr<unsigned char>(y);
    const float* s_row = s_m.ptr<float>(y);
    const float* w_row = w.ptr<float>(y);
    cv::Vec3f* out = canvas.ptr<cv::Vec3f>(roi.y - origin.y + y) + (roi.x - origin.x);
    for (int x = 0; x < roi.width; ++x) {
      if (alpha[x] == 0) continue;
      const float a = alpha[x] * (1.0f / 255.0f);
      // Behind the base (s < 0) the skin is mirrored, so it stays continuous across s = 0.
      out[x] = (1.0f - a) * out[x] + a * skin_.Sample(std::abs(s_row[x]), w_row[x]);
    }
  }
  if (outline.mantle && mantle_) DrawMantle(*outline.mantle, canvas, origin);
}

void FrameRenderer::DrawMantle(const EllipsePx& mantle, cv::Mat& canvas, cv::Point origin) const {
  const cv::Rect roi = mantle.Bounds(background_.size()) & CanvasRect(canvas, origin);
  if (roi.empty()) return;
  const cv::Mat coverage = RasterizeEllipseCoverage(mantle, roi, render_.supersample);
  const Eigen::Vector2d across(-mantle.axis_px.y(), mantle.axis_px.x());
  for (int y = 0; y < roi.height; ++y) {
    const unsigned char* alpha = coverage.ptr<unsigned char>(y);
    cv::Vec3f* out = canvas.ptr<cv::Vec3f>(roi.y - origin.y + y) + (roi.x - origin.x);
    for (int x = 0; x < roi.width; ++x) {
      if (alpha[x] == 0) continue;
      const float a = alpha[x] * (1.0f / 255.0f);
      const Eigen::Vector2d d = Eigen::Vector2d(roi.x + x, roi.y + y) - mantle.center_px;
      const cv::Vec3f colour =
          mantle_->Sample(d.dot(mantle.axis_px) / mantle.radii_px.x(), d.dot(across) / mantle.radii_px.y());
      out[x] = (1.0f - a) * out[x] + a * colour;
    }
  }
}

void FrameRenderer::DrawDistractor(const Eigen::Vector2d& center_px, cv::Mat& canvas, cv::Point origin) const {
  const double radius = render_.distractor_radius_px;
  const cv::Rect roi = DistractorBounds(center_px) & CanvasRect(canvas, origin);
  if (roi.empty()) return;
  const cv::Mat coverage = RasterizeDiscCoverage(center_px, radius, roi, render_.supersample);
  for (int y = 0; y < roi.height; ++y) {
    const unsigned char* alpha = coverage.ptr<unsigned char>(y);
    cv::Vec3f* out = canvas.ptr<cv::Vec3f>(roi.y - origin.y + y) + (roi.x - origin.x);
    // A dark, pebble-like animal lit from above: brighter towards its top.
    const double dy = (roi.y + y - center_px.y()) / radius;
    const cv::Vec3f colour = cv::Vec3f(52, 60, 58) * static_cast<float>(0.8 - 0.25 * dy);
    for (int x = 0; x < roi.width; ++x) {
      if (alpha[x] == 0) continue;
      const float a = alpha[x] * (1.0f / 255.0f);
      out[x] = (1.0f - a) * out[x] + a * colour;
    }
  }
}

void FrameRenderer::DrawObstacles(cv::Mat& canvas, cv::Point origin) const {
  for (const ObstacleImage& obstacle : obstacles_) DrawObstacleImage(obstacle, canvas, origin);
}

cv::Mat FrameRenderer::Render(const std::vector<ArmPose>& exposure, const std::vector<Eigen::Vector2d>& distractor_px,
                              double gain, std::uint64_t noise_seed) const {
  cv::Mat out;
  Render(exposure, distractor_px, gain, noise_seed, out);
  return out;
}

void FrameRenderer::Render(const std::vector<ArmPose>& exposure, const std::vector<Eigen::Vector2d>& distractor_px,
                           double gain, std::uint64_t noise_seed, cv::Mat& out) const {
  // Only the rectangle the arm and the distractor touch is composited in
  // float; the rest of the frame is the static background. Buffers are kept
  // per thread: fresh multi-megabyte allocations cost page faults every frame.
  cv::Rect dirty;
  for (const ArmPose& pose : exposure) dirty |= ArmBounds(pose);
  for (const Eigen::Vector2d& center : distractor_px) dirty |= DistractorBounds(center);
  thread_local cv::Mat canvas, sample;
  // Obstacles over the arm: the arm is drawn on the scene without them, then they over it.
  const bool obstacles_over = !scene_f32_.empty();
  const cv::Mat& under = obstacles_over ? scene_f32_ : background_f32_;
  auto draw_sample = [&](std::size_t k, cv::Mat& target) {
    under(dirty).copyTo(target);
    DrawArm(exposure[k], target, dirty.tl());
    if (k < distractor_px.size()) DrawDistractor(distractor_px[k], target, dirty.tl());
    if (obstacles_over) DrawObstacles(target, dirty.tl());
  };
  if (!dirty.empty()) {
    draw_sample(0, canvas);
    if (exposure.size() > 1) {
      // Motion blur: the mean of the sub-frame renders over the exposure.
      for (std::size_t k = 1; k < exposure.size(); ++k) {
        draw_sample(k, sample);
        cv::add(canvas, sample, canvas);
      }
      canvas *= 1.0 / static_cast<double>(exposure.size());
    }
  }
  out.create(background_.size(), CV_8UC3);
  const float sigma = static_cast<float>(render_.sensor_noise_sigma);
  const float g = static_cast<float>(gain);
  const int rows = out.rows;
  const int row_values = out.cols * 3;  // floats per image row.
  const cv::Mat& composite = canvas;    // a thread_local name would mean each worker's own buffer.
  const std::size_t pool_size = noise_pool_.total();
  cv::parallel_for_(cv::Range(0, kNoiseStripes), [&](const cv::Range& range) {
    for (int stripe = range.start; stripe < range.end; ++stripe) {
      const int row_begin = rows * stripe / kNoiseStripes, row_end = rows * (stripe + 1) / kNoiseStripes;
      if (row_end == row_begin) continue;
      const std::size_t stripe_values = static_cast<std::size_t>(row_end - row_begin) * row_values;
      const std::size_t offset =
          SplitMix64(noise_seed ^ (static_cast<std::uint64_t>(stripe) << 56)) % (pool_size - stripe_values + 1);
      // A view of the pool shaped like the stripe (the pool is one continuous row).
      const cv::Mat noise(row_end - row_begin, out.cols, CV_32FC3,
                          const_cast<float*>(noise_pool_.ptr<float>()) + offset);
      // out = saturate(g * image + sigma * noise): the background everywhere,
      // then the composite over the dirty rectangle's rows of this stripe.
      cv::addWeighted(background_f32_.rowRange(row_begin, row_end), g, noise, sigma, 0.0,
                      out.rowRange(row_begin, row_end), CV_8U);
      const int a = std::max(row_begin, dirty.y), b = std::min(row_end, dirty.y + dirty.height);
      if (dirty.empty() || a >= b) continue;
      const cv::Range columns(dirty.x, dirty.x + dirty.width);
      cv::Mat target = out(cv::Range(a, b), columns);
      cv::addWeighted(composite.rowRange(a - dirty.y, b - dirty.y), g,
                      noise(cv::Range(a - row_begin, b - row_begin), columns), sigma, 0.0, target, CV_8U);
    }
  });
}

}  // namespace octoarm::synth
