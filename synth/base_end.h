#pragma once
// The mantle of render.base_end = "body" in the lab frame, shared by the
// framing (which keeps it in the picture) and the renderer (which draws it).
// Eigen only: the framing is compiled without OpenCV.

#include <Eigen/Core>
#include <vector>

#include "synth/render.h"

namespace octoarm::synth {

// The mantle ellipse of one pose.
struct Mantle {
  Eigen::Vector2d center_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d axis = Eigen::Vector2d::UnitX();    // unit: the base's tangent, the first semi-axis's direction.
  Eigen::Vector2d radii_m = Eigen::Vector2d::Zero();  // [along axis, across].
};

// The unit tangent at the base of a centerline (first node to second); lab x
// when the two coincide.
inline Eigen::Vector2d BaseTangent(const std::vector<double>& x_m, const std::vector<double>& y_m) {
  if (x_m.size() < 2 || y_m.size() < 2) return Eigen::Vector2d::UnitX();
  const Eigen::Vector2d d(x_m[1] - x_m[0], y_m[1] - y_m[0]);
  return d.norm() > 0 ? Eigen::Vector2d(d.normalized()) : Eigen::Vector2d::UnitX();
}

// The mantle of the centerline (x_m, y_m): centred at the base plus
// render.BodyOffset() in the base's frame (along its tangent, to its left),
// its first semi-axis along the tangent.
inline Mantle MantleAt(const std::vector<double>& x_m, const std::vector<double>& y_m, const RenderParameters& render) {
  Mantle mantle;
  if (x_m.empty() || y_m.empty()) return mantle;
  mantle.axis = BaseTangent(x_m, y_m);
  const Eigen::Vector2d left(-mantle.axis.y(), mantle.axis.x());
  const Eigen::Vector2d offset = render.BodyOffset();
  mantle.center_m = Eigen::Vector2d(x_m[0], y_m[0]) + offset.x() * mantle.axis + offset.y() * left;
  mantle.radii_m = render.body_radii_m;
  return mantle;
}

}  // namespace octoarm::synth
