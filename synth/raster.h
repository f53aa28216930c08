#pragma once
// Tracking-internal: the arm's body in pixels. The body is the rod's
// centerline swept by its local radius r(s) along the normal, cut flat at the
// base and closed by a half disc at the tip, so its area is
// integral 2 r(s) ds + pi r(L)^2 / 2 exactly (for r kappa < 1).

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "core/camera.h"
#include "core/scenario.h"
#include "synth/renderer.h"

namespace octoarm::synth {

struct ArmOutline {
  std::vector<Eigen::Vector2d> center_px;  // nodes, base to tip (pixel centres at integer coordinates).
  std::vector<double> s_m;                 // arc length of each node.
  std::vector<double> radius_px;           // body radius r(s) in pixels.

  // Pixels the body can touch, with a one-pixel margin, clipped to `image`.
  cv::Rect Bounds(cv::Size image) const;
};

ArmOutline ProjectArm(const ArmPose& pose, const RodParameters& rod, const Camera& camera);

// Anti-aliased coverage inside `roi` (image pixels): CV_8U, 255 * the fraction
// of each pixel's supersample x supersample sub-pixel centres inside the body.
cv::Mat RasterizeArmCoverage(const ArmOutline& outline, cv::Rect roi, int supersample);

// The same over the whole image as CV_32F fractions in [0, 1].
cv::Mat RenderCoverageMask(const ArmOutline& outline, cv::Size image, int supersample);

// Coverage of a disc (centre and radius in image pixels) inside `roi`, as RasterizeArmCoverage.
cv::Mat RasterizeDiscCoverage(const Eigen::Vector2d& center_px, double radius_px, cv::Rect roi, int supersample);

// Material coordinates of every pixel of `roi` where `coverage` > 0: the arc
// length s [m] of the nearest centerline point and w = v / r(s), the signed
// offset across the body (+1 the lab-left edge, -1 the lab-right edge; may
// exceed 1 on partly covered edge pixels). CV_32F each; 0 elsewhere.
void MaterialCoordinates(const ArmOutline& outline, cv::Rect roi, const cv::Mat& coverage, cv::Mat& s_m, cv::Mat& w);

}  // namespace octoarm::synth
