#pragma once
// Tracking-internal: the synthetic scene's appearance. The background is
// image-fixed; the skin is parametrised by material coordinates (s, w) so it
// moves with the arm, not with the image.

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <random>
#include <vector>

#include "core/scenario.h"
#include "synth/render.h"

namespace octoarm::synth {

// The empty tank, BGR CV_8UC3: flat grey, or low-frequency blotches plus
// `render.stones` stones when render.textured_background.
cv::Mat MakeBackground(const RenderParameters& render, std::mt19937_64& rng);

// One of the scene's rigid obstacle discs as filmed: its colour and
// anti-aliased coverage over the image rectangle it touches.
struct ObstacleImage {
  cv::Rect roi;   // image pixels, clipped to the image; empty when the disc is out of view.
  cv::Mat bgr;    // CV_32FC3 colour over roi.
  cv::Mat alpha;  // CV_32F coverage in [0, 1] over roi (supersample x supersample sub-pixels).
};

// An opaque grey stone of `radius_px` at `center_px`: mottled at two scales
// (a quarter and a twelfth of its radius), lit from the image's upper left
// like a flattened dome, its edge anti-aliased. Its grey and mottle come from `rng`.
ObstacleImage MakeObstacleImage(const Eigen::Vector2d& center_px, double radius_px, cv::Size image, int supersample,
                                std::mt19937_64& rng);

// Composites `obstacle` over a CV_32FC3 canvas whose pixel (0, 0) is image pixel `origin`.
void DrawObstacleImage(const ObstacleImage& obstacle, cv::Mat& canvas, cv::Point origin = {0, 0});

// Arc lengths [m] of the suckers: one at every marker, plus a regular row of
// `count` (skipping those that would crowd a marker's sucker).
std::vector<double> SuckerArcLengths(double arm_length_m, int count, const std::vector<double>& marker_arclengths_m);

// Skin colour over material coordinates, BGR CV_32F (grey levels): row k is
// s = k * ds_m, column j is w = -1 + 2 j / (cols - 1). Includes the
// cylinder's shading and the pale suckers along the lab-left side.
class SkinTexture {
 public:
  SkinTexture(const RodParameters& rod, const RenderParameters& render, const std::vector<double>& sucker_arclengths_m,
              std::mt19937_64& rng);

  // Bilinear lookup; s and w are clamped to the arm.
  cv::Vec3f Sample(float s_m, float w) const;
  const cv::Mat& image() const { return bgr_; }

  static constexpr double kSuckerW = 0.5;       // the sucker row's offset across the body (w).
  static constexpr double kSuckerRadius = 0.3;  // sucker radius as a fraction of the local r(s).

 private:
  cv::Mat bgr_;
  double ds_m_;
  float rows_scale_;  // 1 / ds
  float cols_scale_;  // (cols - 1) / 2
};

// The mantle of render.base_end = "body", BGR CV_32F (grey levels), over
// normalised ellipse coordinates (u, v) = (along, across) / semi-axis, so it
// moves and turns with the base: the skin's colour a little darker, mottled
// like the skin (flat with skin_texture false), shaded as a lit dome.
class MantleTexture {
 public:
  MantleTexture(const RenderParameters& render, std::mt19937_64& rng);

  // Bilinear lookup; (u, v) outside the unit disc take the rim's colour.
  cv::Vec3f Sample(double u, double v) const;

 private:
  cv::Mat bgr_;  // column j: u = -1 + 2 j / (cols - 1); row k: v likewise.
};

}  // namespace octoarm::synth
