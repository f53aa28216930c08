#include "core/perspective_camera.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <random>

#include "core/error.h"
#include "core/random.h"

// OpenCV is the oracle: every expected pixel, rotation and undistorted point
// below is OpenCV's (or written by hand), never this model's own.

namespace octoarm {
namespace {

using Vec3 = Eigen::Vector3d;
using Vec2 = Eigen::Vector2d;

// 640 x 480, fx ~ 600, and the distortion of a typical wide lens.
const Intrinsics kIntrinsics{600.0, 602.0, 321.3, 238.6, 640, 480};
const Distortion kDistortion{-0.2, 0.05, 1e-3, -5e-4, 0.01};

// A camera on a circle of radius 0.5 m about the world z axis, `angle_deg`
// around it and 0.1 m up, looking at the origin, image y pointing down the world z.
PerspectiveCamera RigCamera(double angle_deg, const Distortion& distortion = kDistortion) {
  const double angle = angle_deg * std::numbers::pi / 180.0;
  const Vec3 center(0.5 * std::cos(angle), 0.5 * std::sin(angle), 0.1);
  const Vec3 forward = -center.normalized();
  const Vec3 down = (Vec3(0, 0, -1) - Vec3(0, 0, -1).dot(forward) * forward).normalized();
  Eigen::Matrix3d rotation;  // rows: the camera's axes in the world
  rotation.row(0) = down.cross(forward);
  rotation.row(1) = down;
  rotation.row(2) = forward;
  return PerspectiveCamera("cam" + std::to_string(static_cast<int>(angle_deg)), kIntrinsics, distortion, rotation,
                           -rotation * center);
}

std::vector<Vec3> PointsInCube(int count, double half_side_m, std::mt19937_64& rng) {
  std::vector<Vec3> points;
  for (int i = 0; i < count; ++i) {
    points.emplace_back(half_side_m * (2 * UnitDraw(rng) - 1), half_side_m * (2 * UnitDraw(rng) - 1),
                        half_side_m * (2 * UnitDraw(rng) - 1));
  }
  return points;
}

cv::Mat CvCameraMatrix(const Intrinsics& k) {
  return (cv::Mat_<double>(3, 3) << k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
}

cv::Mat CvDistortion(const Distortion& d) { return (cv::Mat_<double>(1, 5) << d.k1, d.k2, d.p1, d.p2, d.k3); }

// The pixels OpenCV projects the points to, through `camera`'s pose (turned
// into a Rodrigues vector by cv::Rodrigues) and intrinsics, with or without
// its distortion.
std::vector<Vec2> CvProject(const PerspectiveCamera& camera, const std::vector<Vec3>& points, bool distorted = true) {
  cv::Mat rotation(3, 3, CV_64F), rodrigues;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) rotation.at<double>(r, c) = camera.rotation()(r, c);
  }
  cv::Rodrigues(rotation, rodrigues);
  const Vec3& t = camera.translation_m();
  const cv::Mat translation = (cv::Mat_<double>(3, 1) << t.x(), t.y(), t.z());
  std::vector<cv::Point3d> object;
  for (const Vec3& p : points) object.emplace_back(p.x(), p.y(), p.z());
  std::vector<cv::Point2d> image;
  cv::projectPoints(object, rodrigues, translation, CvCameraMatrix(camera.intrinsics()),
                    distorted ? CvDistortion(camera.distortion()) : cv::Mat(), image);
  std::vector<Vec2> pixels;
  for (const cv::Point2d& p : image) pixels.emplace_back(p.x, p.y);
  return pixels;
}

TEST(PerspectiveCamera, ProjectsAsOpenCvProjectPointsWithDistortion) {
  std::mt19937_64 rng(11);
  const std::vector<Vec3> points = PointsInCube(400, 0.1, rng);
  for (const PerspectiveCamera& camera :
       {RigCamera(0), RigCamera(75),
        PerspectiveCamera::FromRodrigues("tilted", kIntrinsics, kDistortion, Vec3(0.3, -0.2, 0.1),
                                         Vec3(0.01, -0.02, 0.6))}) {
    const std::vector<Vec2> expected = CvProject(camera, points);
    double worst_px = 0.0;
    int inside = 0;
    for (size_t i = 0; i < points.size(); ++i) {
      ASSERT_TRUE(camera.InFront(points[i]));
      worst_px = std::max(worst_px, (camera.Project(points[i]) - expected[i]).norm());
      inside += expected[i].x() > 0 && expected[i].x() < 640 && expected[i].y() > 0 && expected[i].y() < 480;
    }
    std::printf("%s: largest difference from cv::projectPoints %.3g px\n", camera.name().c_str(), worst_px);
    EXPECT_LT(worst_px, 1e-9) << camera.name();
    EXPECT_EQ(inside, static_cast<int>(points.size())) << camera.name() << ": the points fill the image";
  }
}

TEST(PerspectiveCamera, ThePoseAndItsCentre) {
  const PerspectiveCamera camera = RigCamera(30);
  // The rig camera sits at 0.5 m on the circle, 0.1 m up, and sees the origin on its axis.
  const Vec3 center(0.5 * std::cos(std::numbers::pi / 6), 0.5 * std::sin(std::numbers::pi / 6), 0.1);
  EXPECT_LT((camera.Center() - center).norm(), 1e-15);
  EXPECT_LT(camera.CameraFromWorld(Vec3::Zero()).head<2>().norm(), 1e-15);
  EXPECT_NEAR(camera.CameraFromWorld(Vec3::Zero()).z(), std::sqrt(0.25 + 0.01), 1e-15);
  EXPECT_LT((camera.Project(Vec3::Zero()) - Vec2(321.3, 238.6)).norm(), 1e-12);  // the principal point
  EXPECT_TRUE(camera.InFront(Vec3::Zero()));
  EXPECT_FALSE(camera.InFront(2 * center));
}

TEST(PerspectiveCamera, RejectsWhatIsNotACamera) {
  Eigen::Matrix3d reflection = Eigen::Matrix3d::Identity();
  reflection(2, 2) = -1;
  EXPECT_THROW(PerspectiveCamera("a", kIntrinsics, kDistortion, reflection, Vec3(0, 0, 1)), InputError);
  EXPECT_THROW(PerspectiveCamera("a", kIntrinsics, kDistortion, 1.01 * Eigen::Matrix3d::Identity(), Vec3(0, 0, 1)),
               InputError);
  Intrinsics zero_focal = kIntrinsics;
  zero_focal.fx = 0;
  EXPECT_THROW(PerspectiveCamera("a", zero_focal, kDistortion, Eigen::Matrix3d::Identity(), Vec3(0, 0, 1)), InputError);
  try {
    PerspectiveCamera("left", kIntrinsics, Distortion{std::nan(""), 0, 0, 0, 0}, Eigen::Matrix3d::Identity(),
                      Vec3(0, 0, 1));
    FAIL() << "a NaN distortion was accepted";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), testing::HasSubstr("camera left: distortions: must be finite"));
  }
}

TEST(Rodrigues, BothWaysAsCvRodrigues) {
  std::mt19937_64 rng(3);
  std::vector<Vec3> vectors = {Vec3::Zero(), Vec3(1e-14, -2e-14, 0), Vec3(0, 0, std::numbers::pi - 1e-6),
                               Vec3(1, 2, 2).normalized() * 3.0};
  for (int i = 0; i < 200; ++i) {
    const Vec3 axis = Vec3(GaussianDraw(rng), GaussianDraw(rng), GaussianDraw(rng)).normalized();
    vectors.push_back(axis * std::numbers::pi * UnitDraw(rng));
  }
  for (const Vec3& r : vectors) {
    const cv::Mat rodrigues = (cv::Mat_<double>(3, 1) << r.x(), r.y(), r.z());
    cv::Mat expected;
    cv::Rodrigues(rodrigues, expected);
    const Eigen::Matrix3d rotation = RotationFromRodrigues(r);
    for (int row = 0; row < 3; ++row) {
      for (int col = 0; col < 3; ++col) EXPECT_NEAR(rotation(row, col), expected.at<double>(row, col), 1e-14);
    }
    // Back from OpenCV's matrix, compared with OpenCV's vector of it.
    Eigen::Matrix3d cv_rotation;
    for (int row = 0; row < 3; ++row) {
      for (int col = 0; col < 3; ++col) cv_rotation(row, col) = expected.at<double>(row, col);
    }
    cv::Mat back;
    cv::Rodrigues(expected, back);
    const Vec3 ours = RodriguesFromRotation(cv_rotation);
    EXPECT_LT((ours - r).norm(), 1e-13) << r.transpose();
    // cv::Rodrigues' own inverse loses digits within 1e-5 of pi (it takes
    // the axis from the diagonal there: 2e-6 off at pi - 1e-6 about z), so
    // it is the oracle away from pi only.
    if (r.norm() < 3.1) {
      EXPECT_LT((ours - Vec3(back.at<double>(0), back.at<double>(1), back.at<double>(2))).norm(), 1e-13)
          << r.transpose();
    }
  }
}

TEST(PerspectiveCamera, UndistortsAsCvUndistortPointsOverTheWholeImage) {
  const PerspectiveCamera camera = RigCamera(0);
  std::vector<Vec2> pixels;
  for (double v = -0.5; v <= 479.5; v += 479.0 / 40) {
    for (double u = -0.5; u <= 639.5; u += 639.0 / 50) pixels.emplace_back(u, v);
  }
  std::vector<cv::Point2d> source, expected;
  for (const Vec2& p : pixels) source.emplace_back(p.x(), p.y());
  // Iterated far past convergence: OpenCV's default is 5 steps.
  cv::undistortPoints(source, expected, CvCameraMatrix(kIntrinsics), CvDistortion(kDistortion), cv::noArray(),
                      cv::noArray(), cv::TermCriteria(cv::TermCriteria::COUNT, 500, 0));
  double worst_vs_cv_px = 0.0, worst_round_trip_px = 0.0;
  int most_iterations = 0;
  for (size_t i = 0; i < pixels.size(); ++i) {
    const Undistorted undistorted = camera.Undistort(pixels[i]);
    ASSERT_TRUE(undistorted.converged) << pixels[i].transpose();
    most_iterations = std::max(most_iterations, undistorted.iterations);
    const Vec2 difference = undistorted.normalized - Vec2(expected[i].x, expected[i].y);
    worst_vs_cv_px =
        std::max(worst_vs_cv_px, Vec2(kIntrinsics.fx * difference.x(), kIntrinsics.fy * difference.y()).norm());
    // The round trip through a world point on the ray, and through Distort.
    const Vec3 on_ray =
        camera.rotation().transpose() *
        (0.7 * Vec3(undistorted.normalized.x(), undistorted.normalized.y(), 1) - camera.translation_m());
    worst_round_trip_px = std::max(worst_round_trip_px, (camera.Project(on_ray) - pixels[i]).norm());
    worst_round_trip_px = std::max(worst_round_trip_px, (camera.Distort(undistorted.normalized) - pixels[i]).norm());
  }
  std::printf("%zu pixels: from cv::undistortPoints %.3g px, round trip %.3g px, at most %d iterations\n",
              pixels.size(), worst_vs_cv_px, worst_round_trip_px, most_iterations);
  EXPECT_LT(worst_vs_cv_px, 1e-9);
  EXPECT_LT(worst_round_trip_px, 1e-9);
}

TEST(PerspectiveCamera, UndistortReportsAPixelWithoutPreimage) {
  // k1 = -0.5 alone: the distorted radius r (1 - r^2 / 2) peaks at r^2 = 2/3,
  // at 0.544; a pixel at distorted radius 0.8 (240 px at f = 300) has no ray.
  const PerspectiveCamera camera("folded", {300, 300, 320, 240, 640, 480}, {-0.5, 0, 0, 0, 0},
                                 Eigen::Matrix3d::Identity(), Vec3(0, 0, 1));
  const Undistorted beyond = camera.Undistort(Vec2(320 + 240, 240));
  EXPECT_FALSE(beyond.converged);
  EXPECT_GT(beyond.residual_px, 1.0);
  // Inside the fold it converges: distorted radius 0.5 (150 px).
  const Undistorted inside = camera.Undistort(Vec2(320 + 150, 240), 1e-11, 1000);
  EXPECT_TRUE(inside.converged);
  const double r = inside.normalized.x();
  EXPECT_NEAR(r * (1 - 0.5 * r * r), 0.5, 1e-13);
  EXPECT_FALSE(camera.Undistort(Vec2(std::nan(""), 240)).converged);
}

TEST(PerspectiveCamera, JacobianMatchesFiniteDifferences) {
  std::mt19937_64 rng(5);
  const PerspectiveCamera camera = RigCamera(40);
  for (const Vec3& point : PointsInCube(50, 0.1, rng)) {
    Eigen::Matrix<double, 2, 3> jacobian;
    camera.Project(point, &jacobian);
    const double h = 1e-6;
    for (int k = 0; k < 3; ++k) {
      const Vec3 step = h * Vec3::Unit(k);
      const Vec2 central = (camera.Project(point + step) - camera.Project(point - step)) / (2 * h);
      EXPECT_LT((jacobian.col(k) - central).norm(), 1e-6 * jacobian.norm()) << point.transpose();
    }
  }
}

TEST(PerspectiveCamera, ProjectionMatrixIsTheUndistortedCamera) {
  std::mt19937_64 rng(13);
  const std::vector<Vec3> points = PointsInCube(300, 0.1, rng);
  const PerspectiveCamera camera = RigCamera(20);
  const std::vector<Vec2> expected = CvProject(camera, points, /*distorted=*/false);
  const Eigen::Matrix<double, 3, 4> projection = camera.ProjectionMatrix();
  const DltCoefficients dlt = DltFromProjection(projection);
  double worst_matrix_px = 0.0, worst_dlt_px = 0.0;
  for (size_t i = 0; i < points.size(); ++i) {
    const Vec3 homogeneous = projection * points[i].homogeneous();
    worst_matrix_px = std::max(worst_matrix_px, (homogeneous.hnormalized() - expected[i]).norm());
    worst_dlt_px = std::max(worst_dlt_px, (ProjectDlt(dlt, points[i]) - expected[i]).norm());
  }
  std::printf("undistorted projection: matrix %.3g px, DLT %.3g px from cv::projectPoints\n", worst_matrix_px,
              worst_dlt_px);
  EXPECT_LT(worst_matrix_px, 1e-9);
  EXPECT_LT(worst_dlt_px, 1e-9);
  // Back to the matrix, scaled to P(3, 4) = 1.
  EXPECT_LT((ProjectionFromDlt(dlt) * projection(2, 3) - projection).norm(), 1e-12 * projection.norm());
}

TEST(Dlt, AHandWrittenCamera) {
  DltCoefficients dlt;
  dlt << 1, 2, 3, 4, 5, 6, 7, 8, 0.1, 0.2, 0.3;
  // At (1, 1, 1): u = (1 + 2 + 3 + 4) / (0.1 + 0.2 + 0.3 + 1) = 10 / 1.6, v = 26 / 1.6.
  EXPECT_DOUBLE_EQ(ProjectDlt(dlt, Vec3(1, 1, 1)).x(), 6.25);
  EXPECT_DOUBLE_EQ(ProjectDlt(dlt, Vec3(1, 1, 1)).y(), 16.25);
  // The origin goes to (L4, L8); (0, 0, -2): (4 - 6, 8 - 14) / (1 - 0.6) = (-5, -15).
  EXPECT_EQ(ProjectDlt(dlt, Vec3::Zero()), Vec2(4, 8));
  EXPECT_NEAR(ProjectDlt(dlt, Vec3(0, 0, -2)).x(), -5, 1e-14);
  EXPECT_NEAR(ProjectDlt(dlt, Vec3(0, 0, -2)).y(), -15, 1e-14);
  Eigen::Matrix<double, 3, 4> expected;
  expected << 1, 2, 3, 4, 5, 6, 7, 8, 0.1, 0.2, 0.3, 1;
  EXPECT_EQ(ProjectionFromDlt(dlt), expected);
  EXPECT_EQ(DltFromProjection(2 * expected), dlt);
  // The world origin in the focal plane (P34 = 0) has no DLT.
  expected(2, 3) = 0;
  EXPECT_THROW(DltFromProjection(expected), InputError);
}

// The rig of the triangulation tests: cameras 60 degrees apart around a
// 0.2 m cube at the origin, about 0.5 m from it.
std::vector<PerspectiveCamera> Rig(int cameras) {
  std::vector<PerspectiveCamera> rig;
  for (int i = 0; i < cameras; ++i) rig.push_back(RigCamera(60.0 * i));
  return rig;
}

// Each point's pixels in every camera of the rig, projected by OpenCV.
std::vector<std::vector<Vec2>> CvPixels(const std::vector<PerspectiveCamera>& rig, const std::vector<Vec3>& points) {
  std::vector<std::vector<Vec2>> pixels(points.size());
  for (const PerspectiveCamera& camera : rig) {
    const std::vector<Vec2> projected = CvProject(camera, points);
    for (size_t i = 0; i < points.size(); ++i) pixels[i].push_back(projected[i]);
  }
  return pixels;
}

TEST(Triangulate, NoiseFreePointsFromTwoAndThreeCameras) {
  std::mt19937_64 rng(17);
  const std::vector<Vec3> points = PointsInCube(200, 0.1, rng);
  for (int cameras : {2, 3}) {
    const std::vector<PerspectiveCamera> rig = Rig(cameras);
    const std::vector<std::vector<Vec2>> pixels = CvPixels(rig, points);
    double worst_m = 0.0, worst_px = 0.0;
    for (size_t i = 0; i < points.size(); ++i) {
      const Triangulation t = Triangulate(rig, pixels[i]);
      ASSERT_TRUE(t.ok) << t.reason;
      ASSERT_EQ(t.in_front, std::vector<bool>(cameras, true));
      worst_m = std::max(worst_m, (t.point_m - points[i]).norm());
      for (double e : t.reprojection_error_px) worst_px = std::max(worst_px, e);
    }
    std::printf("%d cameras, noise-free: largest 3D error %.3g m, reprojection %.3g px\n", cameras, worst_m, worst_px);
    EXPECT_LT(worst_m, 1e-9);
    EXPECT_LT(worst_px, 1e-9);
  }
}

// The first-order prediction of the RMS 3D error under independent pixel
// noise of `sigma_px` per coordinate: sqrt(mean over points of
// sigma^2 tr((J^T J)^-1)), J the stacked d pixel / d point, by central
// differences of cv::projectPoints.
double PredictedRms(const std::vector<PerspectiveCamera>& rig, const std::vector<Vec3>& points, double sigma_px) {
  const double h = 1e-6;
  double sum = 0.0;
  for (const Vec3& point : points) {
    std::vector<Vec3> stencil;
    for (int k = 0; k < 3; ++k) {
      stencil.push_back(point + h * Vec3::Unit(k));
      stencil.push_back(point - h * Vec3::Unit(k));
    }
    Eigen::MatrixXd jacobian(2 * rig.size(), 3);
    for (size_t c = 0; c < rig.size(); ++c) {
      const std::vector<Vec2> projected = CvProject(rig[c], stencil);
      for (int k = 0; k < 3; ++k) jacobian.block<2, 1>(2 * c, k) = (projected[2 * k] - projected[2 * k + 1]) / (2 * h);
    }
    sum += sigma_px * sigma_px * (jacobian.transpose() * jacobian).inverse().trace();
  }
  return std::sqrt(sum / points.size());
}

TEST(Triangulate, ErrorUnderPixelNoiseIsTheFirstOrderPrediction) {
  const double sigma_px = 0.5;
  for (int cameras : {2, 3}) {
    std::mt19937_64 rng(100 + cameras);
    const std::vector<Vec3> points = PointsInCube(500, 0.1, rng);
    const std::vector<PerspectiveCamera> rig = Rig(cameras);
    std::vector<std::vector<Vec2>> pixels = CvPixels(rig, points);
    double sum_squared = 0.0, linear_sum_squared = 0.0;
    for (size_t i = 0; i < points.size(); ++i) {
      for (Vec2& pixel : pixels[i]) pixel += sigma_px * Vec2(GaussianDraw(rng), GaussianDraw(rng));
      const Triangulation t = Triangulate(rig, pixels[i]);
      ASSERT_TRUE(t.ok) << t.reason;
      sum_squared += (t.point_m - points[i]).squaredNorm();
      const Triangulation linear = Triangulate(rig, pixels[i], {.max_iterations = 0});
      linear_sum_squared += (linear.point_m - points[i]).squaredNorm();
    }
    const double rms = std::sqrt(sum_squared / points.size());
    const double predicted = PredictedRms(rig, points, sigma_px);
    std::printf(
        "%d cameras, %.1f px noise: RMS 3D error %.4g mm (linear alone %.4g mm), first-order %.4g mm, ratio %.3f\n",
        cameras, sigma_px, 1e3 * rms, 1e3 * std::sqrt(linear_sum_squared / points.size()), 1e3 * predicted,
        rms / predicted);
    // The mean of 500 squared errors scatters by at most sqrt(2 / 500) = 6%,
    // the RMS by half that: 0.85 to 1.15 is about 5 standard deviations.
    EXPECT_GT(rms / predicted, 0.85);
    EXPECT_LT(rms / predicted, 1.15);
  }
}

TEST(Triangulate, APointBehindACameraIsFlagged) {
  // The third camera turned half a turn about its image y axis: it faces
  // away from the cube, and the cube's points are behind it, yet each
  // projects to a pixel (the ray's other half), mirrored top to bottom.
  std::vector<PerspectiveCamera> rig = Rig(3);
  const PerspectiveCamera& toward = rig[2];
  const Eigen::Matrix3d away = Eigen::Vector3d(-1, 1, -1).asDiagonal() * toward.rotation();
  rig[2] = PerspectiveCamera("away", kIntrinsics, kDistortion, away, -away * toward.Center());
  const Vec3 point(0.03, -0.05, 0.02);
  const Triangulation t = Triangulate(rig, CvPixels(rig, {point})[0]);
  ASSERT_TRUE(t.ok) << t.reason;
  EXPECT_LT((t.point_m - point).norm(), 1e-9);
  EXPECT_EQ(t.in_front, (std::vector<bool>{true, true, false}));
}

TEST(Triangulate, FewerThanTwoViewsAndParallelRaysAreRefused) {
  const std::vector<PerspectiveCamera> rig = Rig(2);
  const Triangulation one = Triangulate({rig[0]}, {Vec2(300, 200)});
  EXPECT_FALSE(one.ok);
  EXPECT_EQ(one.reason, "fewer than 2 views (got 1)");
  EXPECT_FALSE(Triangulate({}, {}).ok);
  EXPECT_THROW(Triangulate(rig, {Vec2(300, 200)}), std::invalid_argument);

  // The same ray twice.
  const Triangulation same = Triangulate({rig[0], rig[0]}, {Vec2(300, 200), Vec2(300, 200)});
  EXPECT_FALSE(same.ok);
  EXPECT_THAT(same.reason, testing::StartsWith("rays parallel"));
  // Two cameras side by side, 0.1 m apart and facing the same way, each
  // seeing its principal point: their optical axes, parallel and apart.
  const Eigen::Matrix3d facing = Eigen::Matrix3d::Identity();
  const std::vector<PerspectiveCamera> side_by_side = {
      PerspectiveCamera("left", kIntrinsics, kDistortion, facing, Vec3(0, 0, 0)),
      PerspectiveCamera("right", kIntrinsics, kDistortion, facing, Vec3(-0.1, 0, 0))};
  const Vec2 principal(kIntrinsics.cx, kIntrinsics.cy);
  const Triangulation parallel = Triangulate(side_by_side, {principal, principal});
  EXPECT_FALSE(parallel.ok);
  EXPECT_THAT(parallel.reason, testing::StartsWith("rays parallel"));
  // Two cameras facing each other across 1 m, each seeing the other's
  // centre: one line, its two directions.
  const Eigen::Matrix3d turned = Eigen::Vector3d(-1, 1, -1).asDiagonal();
  const std::vector<PerspectiveCamera> facing_each_other = {
      side_by_side[0], PerspectiveCamera("opposite", kIntrinsics, kDistortion, turned, Vec3(0, 0, 1))};
  const Triangulation opposite = Triangulate(facing_each_other, {principal, principal});
  EXPECT_FALSE(opposite.ok);
  EXPECT_THAT(opposite.reason, testing::StartsWith("rays parallel"));
  // 1 px (1 / 600 rad) to the left of the right camera's principal point
  // meets the left one's axis near 0.1 m * 600 = 60 m away.
  const Triangulation far = Triangulate(side_by_side, {principal, principal - Vec2(1, 0)});
  ASSERT_TRUE(far.ok) << far.reason;
  EXPECT_NEAR(far.point_m.z(), 60, 0.6);
}

}  // namespace
}  // namespace octoarm
