#pragma once
// Tracking-internal: the arm's body in pixels. The body is the rod's
// centerline swept by its local radius r(s) along the normal, cut flat at the
// base and closed by a half disc at the tip, so its area is
// integral 2 r(s) ds + pi r(L)^2 / 2 exactly (for r kappa < 1). The
// render-aware ProjectArm shapes the base end as render.base_end says.

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "core/camera.h"
#include "core/scenario.h"
#include "synth/renderer.h"

namespace octoarm::synth {

// An ellipse in image pixels.
struct EllipsePx {
  Eigen::Vector2d center_px = Eigen::Vector2d::Zero();
  Eigen::Vector2d axis_px = Eigen::Vector2d::UnitX();  // unit: the first semi-axis's direction.
  Eigen::Vector2d radii_px = Eigen::Vector2d::Zero();  // [along axis_px, across].

  // Pixels it can touch, with a one-pixel margin, clipped to `image`.
  cv::Rect Bounds(cv::Size image) const;
};

struct ArmOutline {
  std::vector<Eigen::Vector2d> center_px;  // nodes, base to tip (pixel centres at integer coordinates).
  std::vector<double> s_m;                 // arc length of each node; < 0 on a piece continued behind the base.
  std::vector<double> radius_px;           // body radius r(s) in pixels.
  bool round_base = false;                 // a half disc of the first node's radius closes the body behind it.
  std::optional<EllipsePx> mantle;         // the mantle drawn over the body (base_end "body").

  // Pixels the body and its mantle can touch, with a one-pixel margin, clipped to `image`.
  cv::Rect Bounds(cv::Size image) const;
};

// The body cut flat at the base.
ArmOutline ProjectArm(const ArmPose& pose, const RodParameters& rod, const Camera& camera);

// The body with its base end shaped as render.base_end says: "cut" as
// above; "round" with round_base; "edge" continued straight behind the base,
// at radius r(0), to the image border and 4 r(0) + 3 px beyond (so an end
// cut at a slant leaves the image too); "body" with the mantle, the body
// continued the same way to the mantle centre's position along the base's
// tangent, where the mantle is widest, so the continuation's end is hidden
// under it.
ArmOutline ProjectArm(const ArmPose& pose, const RodParameters& rod, const Camera& camera,
                      const RenderParameters& render);

// Anti-aliased coverage inside `roi` (image pixels): CV_8U, 255 * the fraction
// of each pixel's supersample x supersample sub-pixel centres inside the body.
cv::Mat RasterizeArmCoverage(const ArmOutline& outline, cv::Rect roi, int supersample);

// The same over the whole image as CV_32F fractions in [0, 1].
cv::Mat RenderCoverageMask(const ArmOutline& outline, cv::Size image, int supersample);

// Coverage of a disc (centre and radius in image pixels) inside `roi`, as RasterizeArmCoverage.
cv::Mat RasterizeDiscCoverage(const Eigen::Vector2d& center_px, double radius_px, cv::Rect roi, int supersample);

// Coverage of an ellipse inside `roi`, as RasterizeArmCoverage.
cv::Mat RasterizeEllipseCoverage(const EllipsePx& ellipse, cv::Rect roi, int supersample);

// Material coordinates of every pixel of `roi` where `coverage` > 0: the arc
// length s [m] of the nearest centerline point (< 0 on a piece continued
// behind the base, 0 in a round base's cap) and w = v / r(s), the signed
// offset across the body (+1 the lab-left edge, -1 the lab-right edge; may
// exceed 1 on partly covered edge pixels; in the cap, the offset across the
// base's axis). CV_32F each; 0 elsewhere.
void MaterialCoordinates(const ArmOutline& outline, cv::Rect roi, const cv::Mat& coverage, cv::Mat& s_m, cv::Mat& w);

}  // namespace octoarm::synth
