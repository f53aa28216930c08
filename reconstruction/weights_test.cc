#include "reconstruction/weights.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "core/statistics.h"
#include "reconstruction/testing/synthetic_track.h"

namespace octoarm::reconstruction {
namespace {

using testing::MarkAt;

// A circular arc of radius 0.1 m from the origin along x, 300 points over
// 0.2 m, each coordinate with white noise of `noise_m`; pixel copies at
// 0.5 mm per pixel. Radius 0: a straight line (second differences exactly 0).
CenterlineTrack NoisyArcs(double noise_m, int frames, bool with_pixels = true, double radius_m = 0.1) {
  std::mt19937 rng(11);
  std::normal_distribution<double> gauss(0.0, 1.0);
  CenterlineTrack track;
  for (int f = 0; f < frames; ++f) {
    TrackedFrame frame;
    frame.ok = true;
    for (int j = 0; j < 300; ++j) {
      const double s = 0.2 * j / 299;
      const Eigen::Vector2d on_arc =
          radius_m > 0 ? Eigen::Vector2d(radius_m * std::sin(s / radius_m), radius_m * (1 - std::cos(s / radius_m)))
                       : Eigen::Vector2d(s, 0.0);
      const Eigen::Vector2d p = on_arc + noise_m * Eigen::Vector2d(gauss(rng), gauss(rng));
      frame.centerline_m.push_back(p);
      if (with_pixels) frame.centerline_px.push_back(p / 0.0005);
    }
    track.frames.push_back(frame);
  }
  return track;
}

TEST(EstimateCenterlineNoise, RecoversAKnownWhiteNoise) {
  const CenterlineTrack track = NoisyArcs(0.0005, 8);
  const double sigma = EstimateCenterlineNoise(track, {0, 2, 4, 6}, 0.2, MetersPerPixel(track), 0.2);
  EXPECT_NEAR(sigma, 0.0005, 0.05 * 0.0005);
}

TEST(EstimateCenterlineNoise, NoiseFreeDataGetTheFloor) {
  // 0.2 px at 0.5 mm per pixel.
  const CenterlineTrack with_pixels = NoisyArcs(0.0, 2, true, 0.0);
  EXPECT_NEAR(MetersPerPixel(with_pixels), 0.0005, 1e-15);
  EXPECT_NEAR(EstimateCenterlineNoise(with_pixels, {0, 1}, 0.2, MetersPerPixel(with_pixels), 0.2), 0.0001, 1e-12);
  // Without pixel copies the floor is unknown: 1e-4 of the arm.
  const CenterlineTrack without_pixels = NoisyArcs(0.0, 2, false, 0.0);
  EXPECT_EQ(MetersPerPixel(without_pixels), 0.0);
  EXPECT_DOUBLE_EQ(EstimateCenterlineNoise(without_pixels, {0, 1}, 0.2, 0.0, 0.2), 2e-5);
}

RodParameters Rod() {
  RodParameters rod;
  rod.length_m = 0.2;
  return rod;
}

TEST(DiscrepancyRatio, IsOneWhenTheResidualsAreExactlyTheNoise) {
  // A straight arm along x; points off it by +-sigma / kMadToSigma, so the
  // robust RMS of the residuals is sigma. A point that averages 4 tracked
  // points has noise sigma / 2: the same ratio at half the offset.
  const RodGrid grid = RodGrid::Make(Rod(), 20);
  const FrameState straight{0.0, std::vector<double>(20, 0.0)};
  const double sigma = 0.001;
  FrameData single, averaged;
  for (int j = 0; j < 40; ++j) {
    const double side = j % 2 ? 1.0 : -1.0;
    single.points_m.emplace_back(0.005 * (j + 0.5), side * sigma / kMadToSigma);
    single.point_counts.push_back(1);
    averaged.points_m.emplace_back(0.005 * (j + 0.5), side * 0.5 * sigma / kMadToSigma);
    averaged.point_counts.push_back(4);
  }
  EXPECT_NEAR(DiscrepancyRatio(grid, {single}, {straight}, sigma), 1.0, 1e-9);
  EXPECT_NEAR(DiscrepancyRatio(grid, {averaged}, {straight}, sigma), 1.0, 1e-9);
  EXPECT_NEAR(DiscrepancyRatio(grid, {single}, {straight}, 2 * sigma), 0.5, 1e-9);
}

TEST(MinimizeInLog10, FindsTheMinimumOfAParabolaExactly) {
  // From either side of the minimum, however far: the walk brackets it and
  // the parabola through the bracket is the score itself.
  int evaluations = 0;
  const auto score = [&](double x) {
    ++evaluations;
    return 3.0 + std::pow(x - 2.3, 2);
  };
  EXPECT_NEAR(MinimizeInLog10(score, 0.0, 0.5, -2, 12), 2.3, 1e-12);
  // 0, 0.5, ..., 3.0: seven scores, the last one above the one before.
  EXPECT_EQ(evaluations, 7);
  EXPECT_NEAR(MinimizeInLog10(score, 9.0, 0.5, -2, 12), 2.3, 1e-12);
  EXPECT_NEAR(MinimizeInLog10(score, 2.4, 0.5, -2, 12), 2.3, 1e-12);
}

TEST(MinimizeInLog10, StaysWithinTheBracketOfAnyMinimum) {
  // Not a parabola: the vertex lies within the three points around the
  // lowest score, so within a step of the minimum.
  const auto score = [](double x) { return std::pow(std::abs(x - 1.7), 1.5); };
  EXPECT_NEAR(MinimizeInLog10(score, 5.0, 0.5, -2, 12), 1.7, 0.5);
}

TEST(MinimizeInLog10, AScoreFallingToABoundGivesTheBound) {
  EXPECT_EQ(MinimizeInLog10([](double x) { return -x; }, 5.0, 0.5, -2, 12), 12.0);
  EXPECT_EQ(MinimizeInLog10([](double x) { return x; }, 5.0, 0.5, -2, 12), -2.0);
}

// The RMS distance of the arm's nodes to the circle of radius 0.1 m
// through the origin tangent to x, the arcs of NoisyArcs.
double RmsErrorToTheArc(const RodGrid& grid, const std::vector<FrameState>& states) {
  double sum = 0.0;
  int nodes = 0;
  for (const FrameState& state : states) {
    std::vector<double> x, y;
    NodePositions(grid, state, x, y);
    for (std::size_t i = 0; i < x.size(); ++i, ++nodes) sum += std::pow(std::hypot(x[i], y[i] - 0.1) - 0.1, 2);
  }
  return std::sqrt(sum / nodes);
}

TEST(ChooseCenterlineWeight, FitsNearerTheTrueArmThanAWeightTenTimesOff) {
  // Arcs of curvature 10 1/m with 0.5 mm of white noise: a tenth of the
  // chosen weight keeps the arm straighter than the arc, ten times the
  // weight bends it after the noise. Both fit the true arc worse.
  const CenterlineTrack track = NoisyArcs(0.0005, 4);
  const RodGrid grid = RodGrid::Make(Rod(), 100);
  const double sigma_c = 0.0005;
  FrameWeights weights;
  weights.chi_u_n_m4 = grid.mean_bending_stiffness_n_m2 * 0.02 * 0.02;
  weights.free_tip = true;
  weights.centerline_loss_m = 3 * sigma_c;
  const CenterlineFit fit{grid, weights, false, SolverOptions{}, sigma_c};
  std::vector<FrameData> data;
  std::vector<FrameState> states;
  for (const TrackedFrame& frame : track.frames) {
    data.push_back(CenterlineData(frame, 50));
    FrameState start = StateFromPolyline(grid, frame.centerline_m);
    start.base_angle_rad = 0.0;
    states.push_back(start);
  }
  const std::vector<FrameState> initial = states;
  const CenterlineWeight weight = ChooseCenterlineWeight(fit, data, states, 0.5, 0.01);
  // Dense points with white noise: GCV's weight leaves more than half the
  // points' degrees of freedom to the residuals.
  EXPECT_FALSE(weight.floor_bound);
  const double chi_c = weight.chi_c_n_per_m;
  std::vector<FrameState> chosen = initial, lower = initial, higher = initial;
  fit.Fit(data, chosen, chi_c);
  fit.Fit(data, lower, chi_c / 10);
  fit.Fit(data, higher, chi_c * 10);
  const double error = RmsErrorToTheArc(grid, chosen);
  EXPECT_LT(error, RmsErrorToTheArc(grid, lower));
  EXPECT_LT(error, RmsErrorToTheArc(grid, higher));
  // Well below the noise: 50 averages of 6 points each per frame.
  EXPECT_LT(error, 0.5 * sigma_c);
}

// A bent arm: element angles rising from 0.3 rad by 0.05 per element.
FrameState BentArm(int elements) {
  FrameState state{0.3, std::vector<double>(elements)};
  for (int k = 0; k < elements; ++k) state.theta_rad[k] = 0.3 + 0.05 * k;
  return state;
}

TEST(EstimateMarkerArclengths, TakesTheMedianNearestArclengthPerMarker) {
  const RodGrid grid = RodGrid::Make(Rod(), 20);
  const FrameState arm = BentArm(20);
  CenterlineTrack track;
  // Markers 0 and 1 at s = 0.043 and 0.151 in five frames; one of marker 1's
  // marks lies elsewhere on the arm (s = 0.09) and is outvoted. Marker 2 is
  // never seen.
  for (int f = 0; f < 5; ++f) {
    TrackedFrame frame;
    frame.marks.push_back(MarkAt(0, PositionAt(grid, arm, 0.043)));
    frame.marks.push_back(MarkAt(1, PositionAt(grid, arm, f == 2 ? 0.09 : 0.151)));
    track.frames.push_back(frame);
  }
  const std::vector<int> frames = {0, 1, 2, 3, 4};
  const MarkerArclengths estimate = EstimateMarkerArclengths(grid, track, frames, std::vector<FrameState>(5, arm), 3);
  ASSERT_EQ(estimate.arclengths_m.size(), 3u);
  ASSERT_TRUE(estimate.arclengths_m[0] && estimate.arclengths_m[1]);
  EXPECT_NEAR(*estimate.arclengths_m[0], 0.043, 1e-9);
  EXPECT_NEAR(*estimate.arclengths_m[1], 0.151, 1e-9);
  EXPECT_FALSE(estimate.arclengths_m[2].has_value());
  EXPECT_EQ(estimate.samples, (std::vector<int>{5, 5, 0}));
}

TEST(MarkNoise, RecoversAKnownMarkNoiseAboveTheCenterlineNoise) {
  const RodGrid grid = RodGrid::Make(Rod(), 20);
  const FrameState arm = BentArm(20);
  const std::vector<std::optional<double>> arclengths = {0.02, 0.07, 0.12, 0.17};
  std::mt19937 rng(13);
  std::normal_distribution<double> gauss(0.0, 0.001);
  CenterlineTrack track;
  std::vector<int> frames;
  for (int f = 0; f < 200; ++f) {
    TrackedFrame frame;
    for (int id = 0; id < 4; ++id) {
      frame.marks.push_back(
          MarkAt(id, PositionAt(grid, arm, *arclengths[id]) + Eigen::Vector2d(gauss(rng), gauss(rng))));
    }
    track.frames.push_back(frame);
    frames.push_back(f);
  }
  const std::vector<FrameState> states(frames.size(), arm);
  EXPECT_NEAR(MarkNoise(grid, track, frames, states, arclengths, 0.0002), 0.001, 0.05 * 0.001);
  // Not below sigma_c, and sigma_c without marks.
  EXPECT_EQ(MarkNoise(grid, track, frames, states, arclengths, 0.005), 0.005);
  EXPECT_EQ(MarkNoise(grid, track, frames, states, {}, 0.0002), 0.0002);
}

TEST(ChiSquareQuantile, MatchesTabulatedQuantilesWithinOnePercent) {
  // Abramowitz and Stegun, Table 26.8.
  EXPECT_NEAR(ChiSquareQuantile(0.99, 1.0), 6.635, 0.01 * 6.635);
  EXPECT_NEAR(ChiSquareQuantile(0.99, 3.0), 11.345, 0.01 * 11.345);
  EXPECT_NEAR(ChiSquareQuantile(0.99, 10.0), 23.209, 0.01 * 23.209);
  EXPECT_NEAR(ChiSquareQuantile(0.01, 60.0), 37.485, 0.01 * 37.485);
  EXPECT_NEAR(ChiSquareQuantile(0.5, 100.0), 99.334, 0.01 * 99.334);
}

TEST(TestBaseTurn, ComparesTheHeldFitsExcessWithTheChiSquareQuantile) {
  CrossValidation free;
  free.points = 100;
  free.hat_trace = 40;
  free.squares_m2 = 60e-8;  // sigma^2 = 1e-8 per residual degree of freedom.
  CrossValidation held = free;
  held.hat_trace = 37;
  held.squares_m2 = free.squares_m2 + 10e-8;  // an excess of 10 sigma^2 for 3 degrees of freedom.
  BaseTurnTest test = TestBaseTurn(free, held, 0.01);
  EXPECT_NEAR(test.statistic, 10.0, 1e-9);
  EXPECT_DOUBLE_EQ(test.dof, 3.0);
  EXPECT_NEAR(test.threshold, 11.345, 0.1);
  EXPECT_FALSE(test.turns);
  held.squares_m2 = free.squares_m2 + 12e-8;
  EXPECT_TRUE(TestBaseTurn(free, held, 0.01).turns);
  // At least one degree of freedom apart.
  held.hat_trace = free.hat_trace;
  EXPECT_DOUBLE_EQ(TestBaseTurn(free, held, 0.01).dof, 1.0);
}

}  // namespace
}  // namespace octoarm::reconstruction
