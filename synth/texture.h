#pragma once
// Tracking-internal: the synthetic scene's appearance. The background is
// image-fixed; the skin is parametrised by material coordinates (s, w) so it
// moves with the arm, not with the image.

#include <opencv2/core.hpp>
#include <random>
#include <vector>

#include "core/scenario.h"
#include "synth/render.h"

namespace octoarm::synth {

// The empty tank, BGR CV_8UC3: flat grey, or low-frequency blotches plus
// `render.stones` stones when render.textured_background.
cv::Mat MakeBackground(const RenderParameters& render, std::mt19937_64& rng);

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

}  // namespace octoarm::synth
