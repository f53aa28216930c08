// The fit on a model whose answer is known: a curvature bump that travels
// up the arm at a speed (the "parameter"), so the search, its minimum and
// the uncertainty can be checked against the construction.

#include "fit/fit.h"

#include <gtest/gtest.h>

#include <cmath>

#include "fit/testing/travelling_bend.h"
#include "tests/testing/input_error.h"

namespace octoarm::fit {
namespace {

using octoarm::testing::InputErrorOf;
using testing::TravellingBend;
using testing::Weights;

// The travelling bend as a model of two parameters: its speed, and an
// amplitude the cost cannot see when only the path is compared.
FitModel BendModel(int* calls = nullptr) {
  return [calls](const std::vector<Eigen::VectorXd>& values, std::string& failure) -> std::optional<ArmTrajectory> {
    if (calls) ++*calls;
    if (values[0](0) > 0.195) {
      failure = "too fast";
      return std::nullopt;
    }
    ArmTrajectory arm = TravellingBend(values[0](0));
    for (ArmFrame& frame : arm.frames) {
      for (double& k : frame.kappa_per_m) k *= values[1](0);
    }
    return arm;
  };
}

std::vector<FitParameter> BendParameters() {
  FitParameter speed{"speed", Eigen::VectorXd::Constant(1, 0.02), Eigen::VectorXd::Constant(1, 0.2),
                     Eigen::VectorXd::Constant(1, 0.15)};
  FitParameter amplitude{"amplitude", Eigen::VectorXd::Constant(1, 0.5), Eigen::VectorXd::Constant(1, 2.0),
                         Eigen::VectorXd::Constant(1, 1.0)};
  return {speed, amplitude};
}

// Fits BendParameters to `video` with BendModel.
FitResult FitBend(const ArmTrajectory& video, const FitCostOptions& weights, FitOptions options, int* calls = nullptr) {
  const FitCost cost(video, TrackBend(video), 0.0, weights);
  return FitParameters(BendModel(calls), BendParameters(), cost, options);
}

TEST(FitParameters, RecoversTheSpeedAndLeavesAnUnseenParameterOpen) {
  // The path only: a bend's amplitude (scaled kappa) does not move its peak.
  const FitResult fit = FitBend(TravellingBend(0.07), Weights(1, 0, 0, 0), {.starts = 3, .jobs = 2, .progress = {}});
  EXPECT_NEAR(fit.best[0](0), 0.07, 1e-3);
  EXPECT_LT(fit.cost, 1e-6);
  EXPECT_TRUE(std::isfinite(fit.sigma[0](0)));
  EXPECT_LE(fit.interval_lower[0](0), 0.07);
  EXPECT_GE(fit.interval_upper[0](0), 0.07);
  // The amplitude: no finite sigma, the whole of its bounds.
  EXPECT_FALSE(std::isfinite(fit.sigma[1](0)));
  EXPECT_EQ(fit.interval_lower[1](0), 0.5);
  EXPECT_EQ(fit.interval_upper[1](0), 2.0);
  ASSERT_EQ(fit.profiles.size(), 2u);
  // The cost along the speed is lowest at the optimum.
  const CostProfile& along_speed = fit.profiles[0];
  for (std::size_t i = 0; i < along_speed.values.size(); ++i) {
    if (along_speed.costs[i]) {
      EXPECT_GE(*along_speed.costs[i], fit.cost - 1e-12);
    }
  }
}

TEST(FitParameters, TheKappaFieldSeesTheAmplitude) {
  ArmTrajectory video = TravellingBend(0.07);
  for (ArmFrame& frame : video.frames) {
    for (double& k : frame.kappa_per_m) k *= 1.3;
  }
  const FitResult fit = FitBend(video, Weights(1, 0, 1, 0), {.starts = 2, .progress = {}});
  EXPECT_NEAR(fit.best[0](0), 0.07, 1e-3);
  EXPECT_NEAR(fit.best[1](0), 1.3, 1e-3);
  EXPECT_TRUE(std::isfinite(fit.sigma[1](0)));
}

TEST(FitParameters, AFixedSeedGivesTheSameFitAndEveryEvaluationIsRecorded) {
  const ArmTrajectory video = TravellingBend(0.07);
  FitOptions options{.starts = 4, .seed = 7, .progress = {}};
  int calls = 0;
  const FitResult first = FitBend(video, Weights(1, 1, 0, 0), options, &calls);
  EXPECT_EQ(static_cast<int>(first.evaluations.size()), calls);
  options.jobs = 1;
  const FitResult again = FitBend(video, Weights(1, 1, 0, 0), options);
  ASSERT_EQ(first.evaluations.size(), again.evaluations.size());
  for (std::size_t i = 0; i < first.evaluations.size(); ++i) {
    EXPECT_EQ(first.evaluations[i].values[0](0), again.evaluations[i].values[0](0));
    EXPECT_EQ(first.evaluations[i].cost, again.evaluations[i].cost);
  }
  EXPECT_EQ(first.best[0](0), again.best[0](0));
  // The first start begins at the initial values, the others differ by seed.
  EXPECT_EQ(first.starts[0].initial[0](0), 0.15);
  options.seed = 8;
  const FitResult other = FitBend(video, Weights(1, 1, 0, 0), options);
  EXPECT_NE(other.starts[1].initial[0](0), first.starts[1].initial[0](0));
}

TEST(FitParameters, BadParametersAndOptionsAreBadInput) {
  const ArmTrajectory video = TravellingBend(0.07);
  const FitCost cost(video, TrackBend(video), 0.0, {});
  std::vector<FitParameter> parameters = BendParameters();
  parameters[0].upper(0) = 0.01;
  EXPECT_EQ(InputErrorOf([&] { FitParameters(BendModel(), parameters, cost); }),
            "fit parameter speed: the lower bound must be below the upper one, got [0.02, 0.01]");
  FitOptions options;
  options.starts = 0;
  EXPECT_EQ(InputErrorOf([&] { FitParameters(BendModel(), BendParameters(), cost, options); }),
            "fit options: starts: must be in [1, 1000], got 0");
  EXPECT_EQ(InputErrorOf([] { FitOptions{.function_tolerance = -1e-7, .progress = {}}.Check(); }),
            "fit options: function_tolerance: must be >= 0, got -1e-07");
  EXPECT_EQ(InputErrorOf([] { FitOptions{.flat_eigenvalue_ratio = 2, .progress = {}}.Check(); }),
            "fit options: flat_eigenvalue_ratio: must be in [0, 1], got 2");
  EXPECT_EQ(InputErrorOf([] { FitOptions{.flat_component = 0, .progress = {}}.Check(); }),
            "fit options: flat_component: must be > 0, got 0");
  const FitModel failing = [](const std::vector<Eigen::VectorXd>&, std::string& why) -> std::optional<ArmTrajectory> {
    why = "diverged";
    return std::nullopt;
  };
  try {
    FitParameters(failing, BendParameters(), cost);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "no simulation of the fit succeeded (first failure: diverged)");
  }
}

}  // namespace
}  // namespace octoarm::fit
