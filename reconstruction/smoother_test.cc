#include "reconstruction/smoother.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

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

}  // namespace
}  // namespace octoarm::reconstruction
