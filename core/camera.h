#pragma once
// The one camera model shared by the renderer (lab -> pixels) and the
// tracker (pixels -> lab): an orthographic view of the arm's plane, a
// similarity transform with a reflection because image y points down.
//
// Lab frame (core/units.h): origin at the base, x along the base direction,
// y to its left as seen in the image. With the base direction d in pixels
// (unit), the lab y axis is n = (d.y, -d.x) in pixels: for d = (1, 0) the lab
// y axis points up the image.

#include <Eigen/Core>

namespace octoarm {

class Camera {
 public:
  // `base_direction_px` need not be unit length; it must not be zero.
  Camera(double meters_per_pixel, const Eigen::Vector2d& base_px, const Eigen::Vector2d& base_direction_px);

  Eigen::Vector2d PixelFromLab(const Eigen::Vector2d& lab_m) const;
  Eigen::Vector2d LabFromPixel(const Eigen::Vector2d& pixel) const;

  double meters_per_pixel() const { return meters_per_pixel_; }
  const Eigen::Vector2d& base_px() const { return base_px_; }
  const Eigen::Vector2d& base_direction_px() const { return x_axis_px_; }

 private:
  double meters_per_pixel_;
  Eigen::Vector2d base_px_;
  Eigen::Vector2d x_axis_px_;  // lab x in pixels (unit)
  Eigen::Vector2d y_axis_px_;  // lab y in pixels (unit)
};

}  // namespace octoarm
