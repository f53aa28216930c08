// The fit on arms whose answer is known: a curvature bump that travels up
// the arm at a speed (the "parameter"), measured by the same bend tracking
// as the video, so the cost's terms, its minimum and the uncertainty can be
// checked against the construction.

#include "compare/fit.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tests/testing/input_error.h"

namespace octoarm::compare {
namespace {

constexpr double kLength = 0.2;
constexpr int kNodes = 41;
constexpr double kFps = 30;

// kappa(s, t) = 60 exp(-(s - c(t))^2 / (2 0.015^2)), c = 0.05 + speed t,
// centerline integrated from the base at `base` with base angle
// `base_angle(t)`.
ArmTrajectory TravellingBend(double speed_m_per_s, double duration_s = 1.5, double base_turn_rad_per_s = 0,
                             double rest_s = 0) {
  ArmTrajectory arm;
  for (int i = 0; i < kNodes; ++i) arm.s_m.push_back(kLength * i / (kNodes - 1));
  const double ds = kLength / (kNodes - 1);
  for (int k = 0; k <= static_cast<int>(duration_s * kFps); ++k) {
    ArmFrame frame;
    frame.t_s = k / kFps;
    const double center = 0.05 + speed_m_per_s * std::max(0.0, frame.t_s - rest_s);
    double theta = base_turn_rad_per_s * frame.t_s, x = 0, y = 0;
    for (int i = 0; i < kNodes; ++i) {
      const double s = arm.s_m[static_cast<std::size_t>(i)];
      const double kappa = 60 * std::exp(-std::pow(s - center, 2) / (2 * 0.015 * 0.015));
      if (i > 0) {
        const double previous = frame.kappa_per_m.back();
        const double next_theta = theta + 0.5 * (previous + kappa) * ds;
        x += std::cos(0.5 * (theta + next_theta)) * ds;
        y += std::sin(0.5 * (theta + next_theta)) * ds;
        theta = next_theta;
      }
      frame.kappa_per_m.push_back(kappa);
      frame.theta_rad.push_back(theta);
      frame.x_m.push_back(x);
      frame.y_m.push_back(y);
    }
    arm.frames.push_back(frame);
  }
  return arm;
}

FitCostOptions Weights(double path, double profile, double kappa, double centerline) {
  FitCostOptions options;
  options.weights = {path, profile, kappa, centerline};
  return options;
}

TEST(ScenarioFromVideo, StartsFromTheFramesArmAndPrescribesItsBase) {
  const ArmTrajectory video = TravellingBend(0.06, 1.5, /*base_turn_rad_per_s=*/0.2);
  const Scenario scenario = ScenarioFromVideo(video, 0.31, Scenario{});
  // The first frame at or after 0.31 s is frame 10 (1/3 s).
  const ArmFrame& start = video.frames[10];
  ASSERT_EQ(scenario.initial.curvature.size(), video.s_m.size());
  for (std::size_t j = 0; j < video.s_m.size(); ++j) {
    EXPECT_EQ(scenario.initial.curvature[j].x(), video.s_m[j]);
    EXPECT_EQ(scenario.initial.curvature[j].y(), start.kappa_per_m[j]);
  }
  EXPECT_EQ(scenario.initial.base_angle_rad, start.theta_rad.front());
  ASSERT_TRUE(scenario.base_motion);
  const BaseMotion& motion = *scenario.base_motion;
  ASSERT_EQ(motion.angle.size(), video.frames.size() - 10);
  EXPECT_EQ(motion.angle.front().x(), 0.0);
  EXPECT_EQ(motion.angle.front().y(), start.theta_rad.front());
  // A steady turn of 0.2 rad/s passes the zero-phase low-pass within 3 %
  // (the filter's transient at the record's ends).
  EXPECT_NEAR(motion.AngleAt(1.0), start.theta_rad.front() + 0.2, 0.03 * 0.2);
  EXPECT_EQ(motion.PositionAt(0.5), Eigen::Vector2d::Zero());
  EXPECT_NEAR(scenario.time.duration_s, 1.5 - 1.0 / 3, 1e-12);
  EXPECT_NEAR(scenario.time.output_interval_s, 1 / kFps, 1e-12);
  EXPECT_EQ(StartFrameTime(video, 0.31), start.t_s);
}

TEST(ScenarioFromVideo, NeedsAFrameAfterTheStart) {
  const ArmTrajectory video = TravellingBend(0.06);
  EXPECT_EQ(testing::InputErrorOf([&] { ScenarioFromVideo(video, 2.0, Scenario{}); }),
            "no reconstructed frame at or after the start time 2 s");
  EXPECT_EQ(testing::InputErrorOf([&] { ScenarioFromVideo(video, 1.5, Scenario{}); }),
            "the video has no frame after the start time 1.5 s to fit");
}

TEST(MovementStartTime, IsTheLastFrameBeforeTheOnset) {
  // At rest for 0.6 s, then the bend travels: the filtered speed's onset
  // lies before 0.6 s (the zero-phase filter spreads the start).
  const ArmTrajectory video = TravellingBend(0.06, 2.0, 0, 0.6);
  const BendTrack bend = TrackBend(video);
  const double onset = ExtractProfile(bend)->onset_s;
  const double start = MovementStartTime(video, bend);
  EXPECT_GT(onset, 0.2);
  EXPECT_LE(start, onset);
  EXPECT_GT(start + 1 / kFps, onset);
  EXPECT_NEAR(start * kFps, std::round(start * kFps), 1e-9);
  EXPECT_EQ(testing::InputErrorOf([&] { MovementStartTime(video, BendTrack{}); }),
            "the video has no bend movement to fit (no bend segment of 3 or more frames)");
}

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
  EXPECT_EQ(testing::InputErrorOf([&] { FitCost(still, BendTrack{}, 0.0, {}); }),
            "the video has no bend movement to fit (no bend segment of 3 or more frames)");
  const ArmTrajectory video = TravellingBend(0.06);
  EXPECT_EQ(testing::InputErrorOf([&] { FitCost(video, TrackBend(video), 0.0, Weights(0, 0, 0, 0)); }),
            "fit cost: weights: must be a positive sum, got 0");
}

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
  EXPECT_EQ(testing::InputErrorOf([&] { FitParameters(BendModel(), parameters, cost); }),
            "fit parameter speed: the lower bound must be below the upper one, got [0.02, 0.01]");
  FitOptions options;
  options.starts = 0;
  EXPECT_EQ(testing::InputErrorOf([&] { FitParameters(BendModel(), BendParameters(), cost, options); }),
            "fit options: starts: must be in [1, 1000], got 0");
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
}  // namespace octoarm::compare
