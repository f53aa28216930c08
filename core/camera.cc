#include "core/camera.h"

#include "core/check.h"

namespace octoarm {

Camera::Camera(double meters_per_pixel, const Eigen::Vector2d& base_px, const Eigen::Vector2d& base_direction_px)
    : meters_per_pixel_(meters_per_pixel), base_px_(base_px) {
  const OptionsCheck check("camera");
  check.Positive("meters_per_pixel", meters_per_pixel).Positive("base_direction_px length", base_direction_px.norm());
  x_axis_px_ = base_direction_px.normalized();
  y_axis_px_ = Eigen::Vector2d(x_axis_px_.y(), -x_axis_px_.x());
}

Eigen::Vector2d Camera::PixelFromLab(const Eigen::Vector2d& lab_m) const {
  return base_px_ + (lab_m.x() * x_axis_px_ + lab_m.y() * y_axis_px_) / meters_per_pixel_;
}

Eigen::Vector2d Camera::LabFromPixel(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d offset = (pixel - base_px_) * meters_per_pixel_;
  // The axes are orthonormal, so the inverse is the transpose.
  return {offset.dot(x_axis_px_), offset.dot(y_axis_px_)};
}

}  // namespace octoarm
