#include "core/perspective_camera.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/check.h"

namespace octoarm {
namespace {

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d skew;
  skew << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return skew;
}

// The sum of squared pixel residuals of `point` over the views, and the
// Gauss-Newton normal equations (J^T J, J^T r) there.
double ReprojectionNormalEquations(const std::vector<PerspectiveCamera>& cameras,
                                   const std::vector<Eigen::Vector2d>& pixels, const Eigen::Vector3d& point,
                                   Eigen::Matrix3d* hessian, Eigen::Vector3d* gradient) {
  double cost = 0.0;
  hessian->setZero();
  gradient->setZero();
  for (size_t i = 0; i < cameras.size(); ++i) {
    Eigen::Matrix<double, 2, 3> jacobian;
    const Eigen::Vector2d residual = cameras[i].Project(point, &jacobian) - pixels[i];
    cost += residual.squaredNorm();
    *hessian += jacobian.transpose() * jacobian;
    *gradient += jacobian.transpose() * residual;
  }
  return cost;
}

}  // namespace

Eigen::Matrix3d RotationFromRodrigues(const Eigen::Vector3d& rodrigues) {
  const double angle = rodrigues.norm();
  // Below this the second-order term is under a double's resolution of 1.
  if (angle < 1e-12) return Eigen::Matrix3d::Identity() + Skew(rodrigues);
  return Eigen::AngleAxisd(angle, rodrigues / angle).toRotationMatrix();
}

Eigen::Vector3d RodriguesFromRotation(const Eigen::Matrix3d& rotation) {
  const Eigen::AngleAxisd angle_axis(rotation);
  return angle_axis.angle() * angle_axis.axis();
}

PerspectiveCamera::PerspectiveCamera(std::string name, const Intrinsics& intrinsics, const Distortion& distortion,
                                     const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation_m)
    : name_(std::move(name)),
      intrinsics_(intrinsics),
      distortion_(distortion),
      rotation_(rotation),
      translation_m_(translation_m) {
  const OptionsCheck check("camera " + name_);
  check.Positive("fx", intrinsics.fx).Positive("fy", intrinsics.fy);
  check.Positive("width", intrinsics.width).Positive("height", intrinsics.height);
  check.Require(std::isfinite(intrinsics.cx), "cx", intrinsics.cx, "finite")
      .Require(std::isfinite(intrinsics.cy), "cy", intrinsics.cy, "finite");
  const Eigen::Matrix<double, 5, 1> coefficients(distortion.k1, distortion.k2, distortion.p1, distortion.p2,
                                                 distortion.k3);
  check.Require(coefficients.allFinite(), "distortions", coefficients.norm(), "finite");
  check.Require(translation_m.allFinite(), "translation", translation_m.norm(), "finite");
  const double orthonormality = (rotation * rotation.transpose() - Eigen::Matrix3d::Identity()).norm();
  check.Require(orthonormality < 1e-9, "rotation |R R^T - I|", orthonormality, "< 1e-9 (a rotation)")
      .Require(rotation.determinant() > 0, "rotation det", rotation.determinant(), "+1 (no reflection)");
}

PerspectiveCamera PerspectiveCamera::FromRodrigues(std::string name, const Intrinsics& intrinsics,
                                                   const Distortion& distortion, const Eigen::Vector3d& rodrigues,
                                                   const Eigen::Vector3d& translation_m) {
  const OptionsCheck check("camera " + name);
  check.Require(rodrigues.allFinite(), "rotation", rodrigues.norm(), "finite");
  return PerspectiveCamera(std::move(name), intrinsics, distortion, RotationFromRodrigues(rodrigues), translation_m);
}

Eigen::Vector2d PerspectiveCamera::Distort(const Eigen::Vector2d& normalized, Eigen::Matrix2d* jacobian) const {
  const Distortion& d = distortion_;
  const double x = normalized.x(), y = normalized.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
  const double xd = radial * x + 2.0 * d.p1 * x * y + d.p2 * (r2 + 2.0 * x * x);
  const double yd = radial * y + d.p1 * (r2 + 2.0 * y * y) + 2.0 * d.p2 * x * y;
  if (jacobian) {
    // d radial / d(r^2); d(r^2)/dx = 2x.
    const double radial_r2 = d.k1 + r2 * (2.0 * d.k2 + 3.0 * r2 * d.k3);
    const double radial_x = 2.0 * x * radial_r2, radial_y = 2.0 * y * radial_r2;
    *jacobian << intrinsics_.fx * (radial + x * radial_x + 2.0 * d.p1 * y + 6.0 * d.p2 * x),
        intrinsics_.fx * (x * radial_y + 2.0 * d.p1 * x + 2.0 * d.p2 * y),
        intrinsics_.fy * (y * radial_x + 2.0 * d.p1 * x + 2.0 * d.p2 * y),
        intrinsics_.fy * (radial + y * radial_y + 6.0 * d.p1 * y + 2.0 * d.p2 * x);
  }
  return {intrinsics_.fx * xd + intrinsics_.cx, intrinsics_.fy * yd + intrinsics_.cy};
}

Eigen::Vector2d PerspectiveCamera::Project(const Eigen::Vector3d& world_m,
                                           Eigen::Matrix<double, 2, 3>* jacobian) const {
  const Eigen::Vector3d camera = CameraFromWorld(world_m);
  const Eigen::Vector2d normalized = camera.head<2>() / camera.z();
  if (!jacobian) return Distort(normalized);
  Eigen::Matrix2d distort_jacobian;
  const Eigen::Vector2d pixel = Distort(normalized, &distort_jacobian);
  Eigen::Matrix<double, 2, 3> normalized_jacobian;  // d normalized / d camera
  normalized_jacobian << 1.0, 0.0, -normalized.x(), 0.0, 1.0, -normalized.y();
  *jacobian = distort_jacobian * (normalized_jacobian / camera.z()) * rotation_;
  return pixel;
}

Undistorted PerspectiveCamera::Undistort(const Eigen::Vector2d& pixel, double tolerance_px, int max_iterations) const {
  const Distortion& d = distortion_;
  // The distorted normalised coordinates of the pixel: the start, and the
  // fixed point's right-hand side.
  const Eigen::Vector2d distorted((pixel.x() - intrinsics_.cx) / intrinsics_.fx,
                                  (pixel.y() - intrinsics_.cy) / intrinsics_.fy);
  Undistorted result;
  Eigen::Vector2d current = distorted;
  for (int iteration = 0;; ++iteration) {
    result.iterations = iteration;
    result.residual_px = (Distort(current) - pixel).norm();
    if (result.residual_px <= tolerance_px) {  // false for NaN
      result.converged = true;
      break;
    }
    if (iteration == max_iterations || !std::isfinite(result.residual_px)) break;
    // x = (x_d - tangential(x)) / radial(x), as undistortPoints iterates.
    const double x = current.x(), y = current.y();
    const double r2 = x * x + y * y;
    const double radial = 1.0 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
    if (!(radial > 0.0)) break;  // beyond the fold of the radial distortion
    const double dx = 2.0 * d.p1 * x * y + d.p2 * (r2 + 2.0 * x * x);
    const double dy = d.p1 * (r2 + 2.0 * y * y) + 2.0 * d.p2 * x * y;
    current = Eigen::Vector2d(distorted.x() - dx, distorted.y() - dy) / radial;
  }
  result.normalized = current;
  return result;
}

Eigen::Matrix3d PerspectiveCamera::CameraMatrix() const {
  Eigen::Matrix3d k;
  k << intrinsics_.fx, 0, intrinsics_.cx, 0, intrinsics_.fy, intrinsics_.cy, 0, 0, 1;
  return k;
}

Eigen::Matrix<double, 3, 4> PerspectiveCamera::PoseMatrix() const {
  Eigen::Matrix<double, 3, 4> pose;
  pose << rotation_, translation_m_;
  return pose;
}

Eigen::Matrix<double, 3, 4> PerspectiveCamera::ProjectionMatrix() const { return CameraMatrix() * PoseMatrix(); }

DltCoefficients DltFromProjection(const Eigen::Matrix<double, 3, 4>& projection) {
  const double scale = projection(2, 3);
  OptionsCheck("projection matrix")
      .Require(std::abs(scale) > 1e-12 * projection.row(2).norm(), "P(3, 4)", scale,
               "!= 0 (the world origin off the camera's focal plane)");
  DltCoefficients dlt;
  dlt << projection.row(0).transpose(), projection.row(1).transpose(), projection.row(2).head<3>().transpose();
  return dlt / scale;
}

Eigen::Matrix<double, 3, 4> ProjectionFromDlt(const DltCoefficients& dlt) {
  Eigen::Matrix<double, 3, 4> projection;
  projection << dlt.segment<4>(0).transpose(), dlt.segment<4>(4).transpose(), dlt.segment<3>(8).transpose(), 1.0;
  return projection;
}

Eigen::Vector2d ProjectDlt(const DltCoefficients& dlt, const Eigen::Vector3d& world_m) {
  const double denominator = dlt.segment<3>(8).dot(world_m) + 1.0;
  return Eigen::Vector2d(dlt.segment<3>(0).dot(world_m) + dlt(3), dlt.segment<3>(4).dot(world_m) + dlt(7)) /
         denominator;
}

Triangulation Triangulate(const std::vector<PerspectiveCamera>& cameras, const std::vector<Eigen::Vector2d>& pixels,
                          const TriangulationOptions& options) {
  if (cameras.size() != pixels.size()) {
    throw std::invalid_argument("Triangulate: " + std::to_string(cameras.size()) + " cameras but " +
                                std::to_string(pixels.size()) + " pixels");
  }
  OptionsCheck("triangulation options")
      .NonNegative("max_iterations", options.max_iterations)
      .NonNegative("step_tolerance_m", options.step_tolerance_m)
      .NonNegative("min_ray_angle_rad", options.min_ray_angle_rad);
  Triangulation result;
  const int views = static_cast<int>(cameras.size());
  if (views < 2) {
    result.reason = "fewer than 2 views (got " + std::to_string(views) + ")";
    return result;
  }

  // Each view's ray, undistorted, and its two rows of the linear system
  // x (M3 . X) - (M1 . X) = 0, y (M3 . X) - (M2 . X) = 0 with M = [R | t].
  Eigen::MatrixXd system(2 * views, 4);
  std::vector<Eigen::Vector3d> rays(views);
  for (int i = 0; i < views; ++i) {
    const PerspectiveCamera& camera = cameras[i];
    const Undistorted undistorted = camera.Undistort(pixels[i]);
    if (!undistorted.converged) {
      result.reason = "view " + std::to_string(i) + " (camera " + camera.name() + ") does not undistort";
      return result;
    }
    const Eigen::Vector2d& n = undistorted.normalized;
    rays[i] = (camera.rotation().transpose() * Eigen::Vector3d(n.x(), n.y(), 1.0)).normalized();
    const Eigen::Matrix<double, 3, 4> pose = camera.PoseMatrix();
    system.row(2 * i) = n.x() * pose.row(2) - pose.row(0);
    system.row(2 * i + 1) = n.y() * pose.row(2) - pose.row(1);
  }
  // The widest angle between two rays (as lines: a ray's sign is immaterial).
  double widest_rad = 0.0;
  for (int i = 0; i < views; ++i) {
    for (int j = i + 1; j < views; ++j) {
      widest_rad = std::max(widest_rad, std::atan2(rays[i].cross(rays[j]).norm(), std::abs(rays[i].dot(rays[j]))));
    }
  }
  if (!(widest_rad >= options.min_ray_angle_rad)) {
    result.reason = "rays parallel (widest angle " + FormatNumber(widest_rad) + " rad)";
    return result;
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(system, Eigen::ComputeFullV);
  const Eigen::Vector4d homogeneous = svd.matrixV().col(3);
  Eigen::Vector3d point = homogeneous.head<3>() / homogeneous(3);

  // Gauss-Newton on the pixel residuals; a step that does not lower the
  // cost ends it (the linear start is near the minimum, so that is round-off).
  Eigen::Matrix3d hessian;
  Eigen::Vector3d gradient;
  double cost = ReprojectionNormalEquations(cameras, pixels, point, &hessian, &gradient);
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    const Eigen::Vector3d step = -hessian.ldlt().solve(gradient);
    if (!step.allFinite()) break;
    Eigen::Matrix3d next_hessian;
    Eigen::Vector3d next_gradient;
    const double next_cost = ReprojectionNormalEquations(cameras, pixels, point + step, &next_hessian, &next_gradient);
    if (!(next_cost <= cost)) break;
    point += step;
    cost = next_cost;
    hessian = next_hessian;
    gradient = next_gradient;
    ++result.iterations;
    if (step.norm() < options.step_tolerance_m) break;
  }
  if (!point.allFinite()) {
    result.reason = "no finite point (degenerate views)";
    return result;
  }

  result.ok = true;
  result.point_m = point;
  for (int i = 0; i < views; ++i) {
    result.reprojection_error_px.push_back((cameras[i].Project(point) - pixels[i]).norm());
    result.in_front.push_back(cameras[i].InFront(point));
  }
  return result;
}

}  // namespace octoarm
