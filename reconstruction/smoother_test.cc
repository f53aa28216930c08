#include "reconstruction/smoother.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

#include "reconstruction/frame_terms.h"
#include "reconstruction/testing/synthetic_track.h"

namespace octoarm::reconstruction {
namespace {

using testing::MarkAt;

// Four elements of 0.1 m: two along x, then two along y (an L with its
// corner at (0.2, 0)).
struct LShapedArm {
  RodGrid grid;
  FrameState state;
  LShapedArm() {
    RodParameters rod;
    rod.length_m = 0.4;
    grid = RodGrid::Make(rod, 4);
    const double up = std::numbers::pi / 2;
    state = {0.0, {0.0, 0.0, up, up}};
  }
};

TEST(NearestArclength, ProjectsOntoTheNearestElement) {
  const LShapedArm arm;
  double distance = 0.0;
  EXPECT_NEAR(NearestArclength(arm.grid, arm.state, {0.15, -0.05}, &distance), 0.15, 1e-12);
  EXPECT_NEAR(distance, 0.05, 1e-12);
  EXPECT_NEAR(NearestArclength(arm.grid, arm.state, {0.3, 0.15}, &distance), 0.35, 1e-12);
  EXPECT_NEAR(distance, 0.1, 1e-12);
  // Outside the corner: the corner itself.
  EXPECT_NEAR(NearestArclength(arm.grid, arm.state, {0.25, -0.05}, &distance), 0.2, 1e-12);
  EXPECT_NEAR(distance, std::hypot(0.05, 0.05), 1e-12);
  // Beyond the tip and behind the base: the ends.
  EXPECT_NEAR(NearestArclength(arm.grid, arm.state, {0.2, 0.5}, &distance), 0.4, 1e-12);
  EXPECT_NEAR(distance, 0.3, 1e-12);
  EXPECT_NEAR(NearestArclength(arm.grid, arm.state, {-0.1, 0.0}), 0.0, 1e-12);
}

TEST(CenterlineData, AveragesRunsOfConsecutivePoints) {
  TrackedFrame frame;
  for (int j = 0; j < 7; ++j) frame.centerline_m.emplace_back(j, 2.0 * j);
  const FrameData data = CenterlineData(frame, 3);
  EXPECT_EQ(data.point_counts, (std::vector<int>{3, 3, 1}));
  ASSERT_EQ(data.points_m.size(), 3u);
  EXPECT_EQ(data.points_m[0], Eigen::Vector2d(1, 2));
  EXPECT_EQ(data.points_m[1], Eigen::Vector2d(4, 8));
  EXPECT_EQ(data.points_m[2], Eigen::Vector2d(6, 12));
  EXPECT_TRUE(data.marks.empty());
}

TEST(MarkObservations, KeepsTheMarksOfMarkersWithAnArclength) {
  TrackedFrame frame;
  frame.marks = {MarkAt(-1, {0, 0}), MarkAt(0, {1, 0}), MarkAt(1, {2, 0}), MarkAt(5, {3, 0})};
  const std::vector<MarkObservation> marks = MarkObservations(frame, {0.05, std::nullopt});
  ASSERT_EQ(marks.size(), 1u);
  EXPECT_EQ(marks[0].marker, 0);
  EXPECT_EQ(marks[0].arclength_m, 0.05);
  EXPECT_EQ(marks[0].position_m, Eigen::Vector2d(1, 0));
}

TEST(StateFromPolyline, PutsBendsWhereTheyAreOnANoisyCenterline) {
  // An arc of curvature 10 1/m, 0.2 m long, tracked as 150 points with
  // 0.5 mm of white noise per coordinate (1 px at 0.5 mm/px). The noise
  // makes the raw polyline about 14 % longer than the arc; angles read at
  // its arc lengths would lag the arc's by up to 0.25 rad at the tip. The
  // mean angle error over the last quarter of the arm shows that bias (the
  // noise of single angles, about 0.1 rad, averages out over 25).
  RodParameters rod;
  rod.length_m = 0.2;
  const RodGrid grid = RodGrid::Make(rod, 100);
  const double kappa = 10.0;
  std::mt19937 rng(5);
  std::normal_distribution<double> gauss(0.0, 0.0005);
  std::vector<Eigen::Vector2d> polyline;
  for (int j = 0; j < 150; ++j) {
    const double s = 0.2 * j / 149;
    polyline.emplace_back(std::sin(kappa * s) / kappa + gauss(rng), (1 - std::cos(kappa * s)) / kappa + gauss(rng));
  }
  const FrameState start = StateFromPolyline(grid, polyline);
  double bias = 0.0;
  for (int k = 75; k < 100; ++k) bias += (start.theta_rad[k] - kappa * (k + 0.5) * grid.element_length_m) / 25;
  EXPECT_LT(std::abs(bias), 0.03);
}

// A clamped arm with a moment at its base: curvature 30 (1 - s / L) 1/m,
// base tangent along x, tracked exactly at a point every 2 mm (the
// samples' tracked centerline at 0.5 mm/px) and fitted at the samples'
// weights.
struct ClampedArc {
  RodGrid grid;
  FrameData data;
  FrameState start;
  FrameWeights weights;
  static constexpr double kBaseKappa = 30.0;
  ClampedArc() {
    grid = RodGrid::Make(RodParameters{}, 100);
    const double length = grid.length_m;
    // theta(s) = kappa_0 (s - s^2 / 2L), its positions by the midpoint rule
    // at kSteps steps between tracked points (well under a micrometre off).
    TrackedFrame frame;
    Eigen::Vector2d point = Eigen::Vector2d::Zero();
    constexpr int kPoints = 101, kSteps = 200;
    const double ds = length / ((kPoints - 1) * kSteps);
    frame.centerline_m.push_back(point);
    for (int step = 0; step < (kPoints - 1) * kSteps; ++step) {
      const double s = (step + 0.5) * ds;
      const double theta = kBaseKappa * (s - s * s / (2 * length));
      point += ds * Eigen::Vector2d(std::cos(theta), std::sin(theta));
      if ((step + 1) % kSteps == 0) frame.centerline_m.push_back(point);
    }
    data = CenterlineData(frame, 136);
    start = StateFromPolyline(grid, frame.centerline_m);
    weights.chi_c_n_per_m = 3e3;
    weights.chi_u_n_m4 = grid.mean_bending_stiffness_n_m2 * std::pow(0.1 * length, 2);
    weights.free_tip = true;
    weights.centerline_points_per_m = (kPoints - 1) / length;
  }
  // Fitted curvature minus the truth at the nodes within `reach_m` of the base.
  std::vector<double> BaseErrors(const FrameState& state, double reach_m) const {
    const double h = grid.element_length_m;
    std::vector<double> errors;
    for (int k = 0; k * h <= reach_m; ++k) {
      const double kappa = k == 0 ? (state.theta_rad[0] - state.base_angle_rad) / (0.5 * h)
                                  : (state.theta_rad[k] - state.theta_rad[k - 1]) / h;
      errors.push_back(kappa - kBaseKappa * (1 - k * h / grid.length_m));
    }
    return errors;
  }
  FrameSolve Fit(const FrameWeights& w) const {
    SolverOptions tight;
    tight.function_tolerance = 1e-12;
    tight.gradient_tolerance = 1e-14;
    tight.parameter_tolerance = 1e-12;
    const FrameSolve solve = SolveFrame(grid, data, w, start, true, tight);
    EXPECT_TRUE(solve.converged) << solve.termination;
    return solve;
  }
};

double Rms(const std::vector<double>& values) {
  double sum = 0;
  for (double v : values) sum += v * v;
  return std::sqrt(sum / static_cast<double>(values.size()));
}

// With the base angle free, 1/2 int EI kappa^2 ds makes the fit's base
// moment-free (its natural boundary condition) whatever the data: the
// clamp's 30 1/m comes out 19 % low, the error fading over the kernel's
// reach (nodes 0-4). Without the elastic term within FreeBaseLayerLength
// (9 mm here) the smoothness term carries the curvature to the base: 0.6 %
// off at the base, the first centimetre within 2 % RMS.
TEST(FreeBaseLayer, KeepsAClampedArmsBaseCurvature) {
  const ClampedArc arc;
  // Table I's base: EI(0) = E pi r^4 / 4 = 1e4 pi 1e-8 / 4 = 7.854e-5 N m^2;
  // k = 3e3 N/m * 500 /m = 1.5e6 N/m^2; l = (EI / k)^(1/4) = 2.690 mm, and
  // the first zero 3 pi / (2 sqrt 2) l = 8.963 mm.
  EXPECT_NEAR(FreeBaseLayerLength(arc.grid, arc.weights), 8.963e-3, 1e-6);
  FrameWeights moment_free = arc.weights;
  moment_free.centerline_points_per_m = 0.0;  // no layer: the elastic term everywhere.
  EXPECT_EQ(FreeBaseLayerLength(arc.grid, moment_free), 0.0);

  const std::vector<double> with_layer = arc.BaseErrors(arc.Fit(arc.weights).state, 0.01);
  const std::vector<double> without = arc.BaseErrors(arc.Fit(moment_free).state, 0.01);
  std::printf("base curvature error (1/m), nodes 0-5: with the layer");
  for (std::size_t k = 0; k < 6; ++k) std::printf(" %+.2f", with_layer[k]);
  std::printf("; the elastic term everywhere");
  for (std::size_t k = 0; k < 6; ++k) std::printf(" %+.2f", without[k]);
  std::printf("\n");
  EXPECT_LE(std::abs(with_layer[0]), 0.03 * ClampedArc::kBaseKappa);
  EXPECT_LE(Rms(with_layer), 0.05 * ClampedArc::kBaseKappa);
  EXPECT_LT(without[0], -0.15 * ClampedArc::kBaseKappa);
  EXPECT_LT(std::abs(with_layer[0]), 0.2 * std::abs(without[0]));
}

// The layer never reaches past the smoothness term's length sqrt(chi_u /
// EI), and is none without it (nothing would hold the curvature there).
TEST(FreeBaseLayer, StopsAtTheSmoothnessLength) {
  const ClampedArc arc;
  FrameWeights sparse = arc.weights;
  sparse.chi_c_n_per_m = 1e-6;  // data that resolve nothing: the kernel is metres long.
  EXPECT_NEAR(FreeBaseLayerLength(arc.grid, sparse), 0.1 * arc.grid.length_m, 1e-12);
  sparse.chi_u_n_m4 = 0.0;
  EXPECT_EQ(FreeBaseLayerLength(arc.grid, sparse), 0.0);
}

}  // namespace
}  // namespace octoarm::reconstruction
