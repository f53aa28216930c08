// The cost's terms on arms whose misfit is known: the video's own arm, and
// the same bend 2 cm more distal.

#include "fit/cost.h"

#include <gtest/gtest.h>

#include <cmath>

#include "fit/testing/travelling_bend.h"
#include "tests/testing/input_error.h"

namespace octoarm::fit {
namespace {

using octoarm::testing::InputErrorOf;
using testing::kLength;
using testing::TravellingBend;
using testing::Weights;

TEST(FitCost, IsZeroForTheVideosOwnArmAndCountsEachTermByItsWeight) {
  const ArmTrajectory video = TravellingBend(0.06);
  const BendTrack bend = TrackBend(video);
  const FitCost cost(video, bend, 0.0, Weights(1, 1, 1, 1));
  const Eigen::VectorXd same = cost.Residuals(video);
  EXPECT_LT(same.norm(), 1e-12);
  // A bend 2 cm more distal all along: the path term is (0.02 / L)^2.
  const ArmTrajectory ahead = [] {
    ArmTrajectory arm = TravellingBend(0.06, 1.5 + 0.02 / 0.06);
    arm.frames.erase(arm.frames.begin(), arm.frames.begin() + 10);  // 1/3 s = 0.02 m at 0.06 m/s
    for (ArmFrame& frame : arm.frames) frame.t_s -= 1.0 / 3;
    return arm;
  }();
  const Eigen::VectorXd r = cost.Residuals(ahead);
  const double path = r.segment(cost.Offset(FitCost::kPath), cost.Offset(FitCost::kPath + 1)).squaredNorm();
  EXPECT_NEAR(path, std::pow(0.02 / kLength, 2), 2e-4);
  EXPECT_GT(r.segment(cost.Offset(FitCost::kKappa), cost.Offset(FitCost::kKappa + 1) - cost.Offset(FitCost::kKappa))
                .squaredNorm(),
            0.1);
  // Weight 4 on the path alone: four times the path cost.
  const FitCost heavier(video, bend, 0.0, Weights(4, 0, 0, 0));
  EXPECT_NEAR(heavier.Residuals(ahead).squaredNorm(), 4 * path, 1e-12);
  EXPECT_EQ(heavier.ResidualCount(), cost.Offset(FitCost::kPath + 1));
}

TEST(FitCost, AVideoWithoutMovementOrWeightsIsBadInput) {
  const ArmTrajectory still = TravellingBend(0.0);
  EXPECT_EQ(InputErrorOf([&] { FitCost(still, BendTrack{}, 0.0, {}); }),
            "the video has no bend movement to fit (no bend segment of 3 or more frames)");
  const ArmTrajectory video = TravellingBend(0.06);
  EXPECT_EQ(InputErrorOf([&] { FitCost(video, TrackBend(video), 0.0, Weights(0, 0, 0, 0)); }),
            "fit cost: weights: must be a positive sum, got 0");
}

}  // namespace
}  // namespace octoarm::fit
