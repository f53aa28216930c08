// The bootstrap's replicates spread as the reconstruction's estimate does
// over independent noise: the band it draws is the estimate's uncertainty.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "reconstruction/reconstruction.h"
#include "reconstruction/testing/synthetic_track.h"

namespace octoarm::reconstruction {
namespace {

using testing::MakeTravellingBendTrack;
using testing::TravellingBendOptions;

// A short travelling bend at 30 frames/s with 1 px of centerline noise,
// no marks: independent noise, which the fit's residuals show.
TravellingBendOptions Movement(std::uint32_t seed) {
  TravellingBendOptions o;
  o.fps = 30;
  o.rest_before_s = 0.2, o.travel_s = 1.2, o.rest_after_s = 0.2;
  o.marker_arclengths_m.clear();
  o.centerline_noise_px = 1.0;
  o.seed = seed;
  return o;
}

double StandardDeviation(const std::vector<double>& values) {
  double mean = 0, squares = 0;
  for (double v : values) mean += v;
  mean /= static_cast<double>(values.size());
  for (double v : values) squares += (v - mean) * (v - mean);
  return std::sqrt(squares / static_cast<double>(values.size() - 1));
}

ReconstructionOptions Fixed(const ReconstructionSummary& summary) {
  ReconstructionOptions options;
  options.chi_c_n_per_m = summary.chi_c_n_per_m;
  options.chi_r_n_per_m = summary.chi_r_n_per_m;
  options.chi_u_n_m4 = summary.chi_u_n_m4;
  options.temporal_smoothing_s = summary.temporal_smoothing_s;
  return options;
}

// The peak bend speed's spread over 24 replicates of one track of
// `movement` (seed 1) against the spread of the estimate over 24
// independent tracks of the same arm (seeds 100-123).
double SpreadRatio(TravellingBendOptions movement) {
  constexpr int kSamples = 24;
  const RodParameters rod;
  movement.seed = 1;
  const testing::SyntheticTrack observed = MakeTravellingBendTrack(movement);
  const ReconstructionResult estimate = Reconstruct(observed.track, rod, {}, std::nullopt);
  EXPECT_TRUE(estimate.summary.centerline_noise_m);
  const ReconstructionOptions fixed = Fixed(estimate.summary);
  std::vector<double> independent, bootstrap;
  for (int k = 0; k < kSamples; ++k) {
    movement.seed = 100 + static_cast<std::uint32_t>(k);
    const testing::SyntheticTrack again = MakeTravellingBendTrack(movement);
    independent.push_back(Reconstruct(again.track, rod, {}, std::nullopt, fixed).bend.peak_speed_m_per_s);
  }
  const ArmTrajectory fit = estimate.arm.Trajectory();
  for (const BendTrack& bend :
       BootstrapBendTracks(observed.track, fit, rod, {}, fixed, BootstrapNoiseOf(estimate.summary), kSamples, 7)) {
    bootstrap.push_back(bend.peak_speed_m_per_s);
  }
  const double ratio = StandardDeviation(bootstrap) / StandardDeviation(independent);
  std::printf("peak bend speed spread: bootstrap %.3g m/s, independent noise %.3g m/s (ratio %.2f)\n",
              StandardDeviation(bootstrap), StandardDeviation(independent), ratio);
  EXPECT_GT(StandardDeviation(independent), 0.0);
  return ratio;
}

// On independent noise the replicates spread as the estimate does, within
// the sampling error of two 24-sample standard deviations (a ratio in
// [0.6, 1.6] holds with probability above 0.99 for equal spreads).
TEST(BootstrapBendTracks, SpreadsAsTheEstimateDoesOverIndependentNoise) {
  const double ratio = SpreadRatio(Movement(1));
  EXPECT_GE(ratio, 0.6);
  EXPECT_LE(ratio, 1.6);
}

// A centerline that wobbles along the arm's normal on the scale of the
// bend itself (3 cm), 1 px RMS, afresh in every frame, over little white
// noise: an error the fit takes for the arm, which its residuals do not
// show (from them alone the ratio is 0.05); the fit's frame-to-frame
// jitter brings it in (1.28 measured; wide rather than narrow: the fit's
// errors two frames apart correlate by about +0.2, which a central
// difference partly cancels and the jitter's independent draws do not keep).
TEST(BootstrapBendTracks, DoesNotMissAnErrorThatLooksLikeTheArm) {
  TravellingBendOptions movement = Movement(1);
  movement.centerline_noise_px = 0.1;
  movement.centerline_wobble_px = 1.0;
  movement.centerline_wobble_length_m = 0.03;
  const double ratio = SpreadRatio(movement);
  EXPECT_GE(ratio, 0.6);
  EXPECT_LE(ratio, 2.5);
}

// Replicate r is drawn from seed + r alone: the same seed gives the same
// replicates, and replicate 1 of seed 7 is replicate 0 of seed 8.
TEST(BootstrapBendTracks, IsDeterministicPerReplicate) {
  const RodParameters rod;
  const testing::SyntheticTrack observed = MakeTravellingBendTrack(Movement(1));
  const ReconstructionResult estimate = Reconstruct(observed.track, rod, {}, std::nullopt);
  const ReconstructionOptions fixed = Fixed(estimate.summary);
  const ArmTrajectory fit = estimate.arm.Trajectory();
  const std::vector<BendTrack> a =
      BootstrapBendTracks(observed.track, fit, rod, {}, fixed, BootstrapNoiseOf(estimate.summary), 2, 7);
  const std::vector<BendTrack> b =
      BootstrapBendTracks(observed.track, fit, rod, {}, fixed, BootstrapNoiseOf(estimate.summary), 1, 8);
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[1].base_relative_material_speed_filtered_m_per_s, b[0].base_relative_material_speed_filtered_m_per_s);
  EXPECT_NE(a[0].base_relative_material_speed_filtered_m_per_s, a[1].base_relative_material_speed_filtered_m_per_s);
}

}  // namespace
}  // namespace octoarm::reconstruction
