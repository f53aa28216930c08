#pragma once
// The perspective (pinhole) camera of multi-view 3D: one calibrated camera
// of a rig, projecting world points to pixels through OpenCV's lens
// distortion, and the triangulation of a point seen by several of them.
// core/camera.h stays the orthographic planar view of the single-camera
// pipeline; this model is separate because nothing in it is planar.
//
// Conventions (those of OpenCV and anipose, so their calibrations read as
// they are):
//   - World frame: the calibration's, right-handed, in metres.
//   - Camera frame: x right, y down the image, z along the optical axis.
//     Pose world -> camera: x_cam = R X + t; the camera centre is C = -R^T t.
//   - Pixels: x right, y down; integer coordinates are pixel centres, so
//     (0, 0) is the centre of the top-left pixel and the image spans
//     [-0.5, width - 0.5] x [-0.5, height - 0.5].
//   - Normalised image coordinates: (x_cam / z_cam, y_cam / z_cam), before
//     distortion; distortion maps them to distorted normalised coordinates,
//     and the intrinsics to pixels.
// docs/cameras.md has the model's equations and the file formats.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace octoarm {

// Pinhole intrinsics [px]: pixel = (fx x_d + cx, fy y_d + cy) for distorted
// normalised coordinates (x_d, y_d). No skew (OpenCV calibrates none).
struct Intrinsics {
  double fx = 0.0, fy = 0.0;
  double cx = 0.0, cy = 0.0;
  int width = 0, height = 0;  // image size [px]; anipose's `size` is [width, height].
  bool operator==(const Intrinsics&) const = default;
};

// OpenCV's 5-coefficient radial-tangential model, in its order
// (k1, k2, p1, p2, k3): with r^2 = x^2 + y^2 and a = 1 + k1 r^2 + k2 r^4 + k3 r^6,
//   x_d = a x + 2 p1 x y + p2 (r^2 + 2 x^2),
//   y_d = a y + p1 (r^2 + 2 y^2) + 2 p2 x y.
struct Distortion {
  double k1 = 0.0, k2 = 0.0, p1 = 0.0, p2 = 0.0, k3 = 0.0;
  bool operator==(const Distortion&) const = default;
};

// The rotation of a Rodrigues vector (axis times angle [rad]), as
// cv::Rodrigues; anipose's `rotation` is one. And its inverse, the angle in [0, pi].
Eigen::Matrix3d RotationFromRodrigues(const Eigen::Vector3d& rodrigues);
Eigen::Vector3d RodriguesFromRotation(const Eigen::Matrix3d& rotation);

// A normalised point undistorted from a pixel, or why not.
struct Undistorted {
  // Undistorted normalised coordinates of the pixel's ray (x_cam / z_cam, y_cam / z_cam).
  Eigen::Vector2d normalized = Eigen::Vector2d::Zero();
  // False: the iteration did not reach the tolerance (the pixel has no
  // preimage, e.g. beyond the radius where the radial distortion folds
  // back); `normalized` is then not to be used.
  bool converged = false;
  int iterations = 0;
  double residual_px = 0.0;  // |distorted(normalized) - pixel|, the last iterate's.
};

class PerspectiveCamera {
 public:
  // Throws InputError (named "camera <name>") unless fx, fy, width and height
  // are positive, the other fields finite and `rotation` a rotation
  // (orthonormal to 1e-9, det +1).
  PerspectiveCamera(std::string name, const Intrinsics& intrinsics, const Distortion& distortion,
                    const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation_m);
  // The pose as anipose stores it: a Rodrigues vector and a translation.
  static PerspectiveCamera FromRodrigues(std::string name, const Intrinsics& intrinsics, const Distortion& distortion,
                                         const Eigen::Vector3d& rodrigues, const Eigen::Vector3d& translation_m);

  Eigen::Vector3d CameraFromWorld(const Eigen::Vector3d& world_m) const { return rotation_ * world_m + translation_m_; }
  // Whether the point is in front of the camera (z_cam > 0). Project gives
  // a pixel for a point behind too (the ray's other half): ask this first.
  bool InFront(const Eigen::Vector3d& world_m) const { return CameraFromWorld(world_m).z() > 0.0; }

  // The pixel of a world point, distortion applied (cv::projectPoints).
  // `jacobian`, when given, receives d pixel / d world [px/m].
  Eigen::Vector2d Project(const Eigen::Vector3d& world_m, Eigen::Matrix<double, 2, 3>* jacobian = nullptr) const;
  // The pixel of undistorted normalised coordinates; `jacobian`, when
  // given, receives d pixel / d normalized.
  Eigen::Vector2d Distort(const Eigen::Vector2d& normalized, Eigen::Matrix2d* jacobian = nullptr) const;
  // The inverse of Distort: OpenCV's fixed-point iteration (undistortPoints)
  // run until the distorted iterate is within `tolerance_px` of the pixel,
  // at most `max_iterations` times. The iteration contracts where the
  // distortion is mild (at most 17 iterations to 1e-11 px over a 640 x 480
  // image at fx = 600 with k1 = -0.2).
  Undistorted Undistort(const Eigen::Vector2d& pixel, double tolerance_px = 1e-11, int max_iterations = 100) const;

  // K [R | t]: the projection of the undistorted camera, pixel ~ P (X, 1).
  Eigen::Matrix<double, 3, 4> ProjectionMatrix() const;
  Eigen::Matrix3d CameraMatrix() const;            // K
  Eigen::Matrix<double, 3, 4> PoseMatrix() const;  // [R | t]
  Eigen::Vector3d Center() const { return -rotation_.transpose() * translation_m_; }

  const std::string& name() const { return name_; }
  const Intrinsics& intrinsics() const { return intrinsics_; }
  const Distortion& distortion() const { return distortion_; }
  const Eigen::Matrix3d& rotation() const { return rotation_; }
  const Eigen::Vector3d& translation_m() const { return translation_m_; }

 private:
  std::string name_;
  Intrinsics intrinsics_;
  Distortion distortion_;
  Eigen::Matrix3d rotation_;
  Eigen::Vector3d translation_m_;
};

// The 11-coefficient DLT camera of DLTdv and Argus:
//   u = (L1 X + L2 Y + L3 Z + L4) / (L9 X + L10 Y + L11 Z + 1),
//   v = (L5 X + L6 Y + L7 Z + L8) / (L9 X + L10 Y + L11 Z + 1),
// a projection matrix scaled so that its last entry is 1 (L1 is entry 0
// here). It has no distortion, and (u, v) are in whatever pixel frame the
// coefficients were fitted in (docs/cameras.md).
using DltCoefficients = Eigen::Matrix<double, 11, 1>;
// Throws InputError when P(2, 3) is 0 relative to P's size: the world
// origin lies in the camera's focal plane, which the DLT cannot represent.
DltCoefficients DltFromProjection(const Eigen::Matrix<double, 3, 4>& projection);
Eigen::Matrix<double, 3, 4> ProjectionFromDlt(const DltCoefficients& dlt);
Eigen::Vector2d ProjectDlt(const DltCoefficients& dlt, const Eigen::Vector3d& world_m);

struct TriangulationOptions {
  int max_iterations = 10;          // Gauss-Newton steps after the linear solution; 0: the linear solution alone.
  double step_tolerance_m = 1e-13;  // stop when a step is shorter.
  // Rays meeting at less than this angle (every pair) are parallel: no
  // point is triangulated.
  double min_ray_angle_rad = 1e-6;
};

// One point triangulated from its pixels in several cameras, or why not.
struct Triangulation {
  bool ok = false;
  // Why not ok: "fewer than 2 views (got 1)", "rays parallel (widest angle ...)", "view 1 (camera
  // B) does not undistort", "no finite point (degenerate views)".
  std::string reason;
  Eigen::Vector3d point_m = Eigen::Vector3d::Zero();  // world frame.
  std::vector<double> reprojection_error_px;          // per view, |Project(point) - pixel|.
  std::vector<bool> in_front;                         // per view, InFront(point).
  int iterations = 0;                                 // Gauss-Newton steps taken.
};

// `pixels[i]` is the point's (distorted) pixel in `cameras[i]`; the sizes
// must match (std::invalid_argument). The linear solution (homogeneous DLT,
// the SVD's least singular vector, on undistorted normalised coordinates)
// starts Gauss-Newton on the squared pixel reprojection errors, distortion
// included, which is the maximum-likelihood point under equal Gaussian pixel
// noise. A point behind a camera is still returned, with in_front false.
Triangulation Triangulate(const std::vector<PerspectiveCamera>& cameras, const std::vector<Eigen::Vector2d>& pixels,
                          const TriangulationOptions& options = {});

}  // namespace octoarm
