#include <algorithm>
#include <cmath>
#include <limits>

#include "core/camera.h"
#include "synth/base_end.h"
#include "synth/renderer.h"

namespace octoarm::synth {
namespace {

// `value` rounded up to three significant digits (0.000483217 -> 0.000484),
// as the nearest double to that decimal.
double RoundUpTo3Digits(double value) {
  const double inverse = std::pow(10.0, 2 - std::floor(std::log10(value)));
  return std::ceil(value * inverse - 1e-9) / inverse;
}

// `value` rounded to a tenth.
double RoundToTenth(double value) { return std::round(value * 10) / 10; }

// The camera for base_end "edge" without a base_px: the lab origin on the
// outermost pixel centres of the image border behind the base direction (of
// the image axis nearer to that direction), so the arm enters through that
// border; the box [low, high] (metres along the image axes from the origin)
// fitted in front of the border and centred along it. What lies behind the
// border is left out. A given meters_per_pixel is kept.
RenderParameters FrameFromEdge(RenderParameters framed, const Eigen::Vector2d& low, const Eigen::Vector2d& high) {
  const Eigen::Vector2d& direction = framed.base_direction_px;
  const int entry = std::abs(direction.x()) >= std::abs(direction.y()) ? 0 : 1;  // the axis the arm enters along.
  const int along = 1 - entry;
  const bool from_low = direction[entry] > 0;  // through the left (or top) border.
  const Eigen::Vector2d size(framed.width_px, framed.height_px);
  if (!framed.meters_per_pixel) {
    // In front of the border the box needs (size - 0.5) pixels from the border's pixel centres; along it, size.
    const double reach = from_low ? high[entry] : -low[entry];
    const double m = std::max(reach / (size[entry] - 0.5), (high[along] - low[along]) / size[along]);
    framed.meters_per_pixel = m > 0 ? RoundUpTo3Digits(m) : kDefaultMetersPerPixel;
  }
  Eigen::Vector2d base;
  base[entry] = from_low ? 0.0 : size[entry] - 1;
  base[along] = RoundToTenth(0.5 * (size[along] - 1) - 0.5 * (low[along] + high[along]) / *framed.meters_per_pixel);
  framed.base_px = base;
  return framed;
}

}  // namespace

RenderParameters FrameMotion(const RenderParameters& render, const ArmTrajectory& trajectory, const RodParameters& rod,
                             const std::vector<Obstacle>& obstacles) {
  RenderParameters framed = render;
  if (render.meters_per_pixel && render.base_px) return framed;
  // Lab points in metres along the image axes: a camera of 1 m/px with the lab origin at pixel (0, 0).
  const Camera axes(1.0, Eigen::Vector2d::Zero(), render.base_direction_px);
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  Eigen::Vector2d low(kInfinity, kInfinity), high(-kInfinity, -kInfinity);
  auto include = [&](const Eigen::Vector2d& lab_m, double radius_m) {
    const Eigen::Vector2d q = axes.PixelFromLab(lab_m);
    low = low.cwiseMin(q - radius_m * Eigen::Vector2d::Ones());
    high = high.cwiseMax(q + radius_m * Eigen::Vector2d::Ones());
  };
  for (const ArmFrame& frame : trajectory.frames) {
    for (std::size_t i = 0; i < frame.x_m.size() && i < frame.y_m.size(); ++i) include({frame.x_m[i], frame.y_m[i]}, 0);
  }
  for (const Obstacle& obstacle : obstacles) include(obstacle.center_m, std::max(0.0, obstacle.radius_m));
  if (render.base_end == "body") {
    // The mantle moves with the base: its circumscribed disc in every frame.
    for (const ArmFrame& frame : trajectory.frames) {
      if (frame.x_m.empty() || frame.y_m.empty()) continue;
      const Mantle mantle = MantleAt(frame.x_m, frame.y_m, render);
      include(mantle.center_m, mantle.radii_m.maxCoeff());
    }
  }
  if (!(low.x() <= high.x() && low.y() <= high.y())) include(Eigen::Vector2d::Zero(), 0);  // nothing to show.
  const double margin = std::max(0.08 * (high - low).maxCoeff(), rod.base_radius_m);
  low.array() -= margin;
  high.array() += margin;

  if (render.base_end == "edge" && !render.base_px) return FrameFromEdge(framed, low, high);
  // Pixel centres are at integer coordinates: the image spans [-0.5, size - 0.5] on each axis.
  const Eigen::Vector2d size(render.width_px, render.height_px);
  if (!render.meters_per_pixel && render.base_px) {
    // A pixel of the box is base + q / m: the least m that keeps both ends of each axis inside.
    const Eigen::Vector2d base = *render.base_px;
    double m = 0;
    for (int axis = 0; axis < 2; ++axis) {
      const double room_low = base[axis] + 0.5, room_high = size[axis] - 0.5 - base[axis];
      if (low[axis] < 0 && room_low > 0) m = std::max(m, -low[axis] / room_low);
      if (high[axis] > 0 && room_high > 0) m = std::max(m, high[axis] / room_high);
    }
    framed.meters_per_pixel = m > 0 ? RoundUpTo3Digits(m) : kDefaultMetersPerPixel;
    return framed;
  }
  if (!render.meters_per_pixel) {
    framed.meters_per_pixel = RoundUpTo3Digits(((high - low).array() / size.array()).maxCoeff());
  }
  const Eigen::Vector2d centre_px = 0.5 * (size - Eigen::Vector2d::Ones());
  const Eigen::Vector2d base = centre_px - 0.5 * (low + high) / *framed.meters_per_pixel;
  framed.base_px = Eigen::Vector2d(RoundToTenth(base.x()), RoundToTenth(base.y()));
  return framed;
}

}  // namespace octoarm::synth
