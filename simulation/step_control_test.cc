// The decisions of the time loop (step_control.h), each alone: output
// times, landing on them, the step-size controller, and the verdicts that
// end a run as diverged.
#include "simulation/step_control.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

namespace octoarm::simulation {
namespace {

TEST(LastOutputFrame, IncludesTheDurationWhenItIsAMultipleOfTheInterval) {
  EXPECT_EQ(LastOutputFrame(3.0, 0.01), 300);  // 3 / 0.01 = 299.99999999999994
  EXPECT_EQ(LastOutputFrame(1.0, 0.3), 3);     // 0.9 s is the last frame
  EXPECT_EQ(LastOutputFrame(0.0, 0.01), 0);    // only t = 0
  EXPECT_EQ(LastOutputFrame(0.5, 0.5), 1);
}

TEST(NextTrialStep, LandsOnTheOutputTimeWithoutASliverStep) {
  // Far from the output time: the current step, not clipped.
  TrialStep t = NextTrialStep(1.0, 0.1, true);
  EXPECT_EQ(t.dt_s, 0.1);
  EXPECT_FALSE(t.clipped);
  // The rest fits in one step: take it all.
  t = NextTrialStep(0.08, 0.1, true);
  EXPECT_EQ(t.dt_s, 0.08);
  EXPECT_TRUE(t.clipped);
  t = NextTrialStep(0.1, 0.1, false);
  EXPECT_EQ(t.dt_s, 0.1);
  EXPECT_TRUE(t.clipped);
  // A rest below 1.5 dt is split in two halves (automatic steps only).
  t = NextTrialStep(0.14, 0.1, true);
  EXPECT_DOUBLE_EQ(t.dt_s, 0.07);
  EXPECT_TRUE(t.clipped);
  t = NextTrialStep(0.14, 0.1, false);
  EXPECT_EQ(t.dt_s, 0.1);
  EXPECT_FALSE(t.clipped);
  t = NextTrialStep(0.16, 0.1, true);
  EXPECT_EQ(t.dt_s, 0.1);
  EXPECT_FALSE(t.clipped);
}

TEST(StepSizeAfterAcceptance, GrowsWithTheCubeRootOfTheErrorWithinBounds) {
  // err = 0.9^3 / 8: factor 0.9 * (8 / 0.729)^(1/3) = 2.
  EXPECT_NEAR(StepSizeAfterAcceptance(0.729 / 8.0, 0.01, 0.01, false, 1.0), 0.02, 1e-15);
  // At tolerance the step shrinks slightly (0.9); a tiny error grows it at most 4 times.
  EXPECT_NEAR(StepSizeAfterAcceptance(1.0, 0.01, 0.01, false, 1.0), 0.009, 1e-15);
  EXPECT_NEAR(StepSizeAfterAcceptance(0.0, 0.01, 0.01, false, 1.0), 0.04, 1e-15);
  // Never above the largest step.
  EXPECT_EQ(StepSizeAfterAcceptance(0.0, 0.01, 0.01, false, 0.015), 0.015);
  // A clipped (shortened) step does not shrink the step size ...
  EXPECT_EQ(StepSizeAfterAcceptance(1.0, 0.001, 0.01, true, 1.0), 0.01);
  // ... but may grow it.
  EXPECT_NEAR(StepSizeAfterAcceptance(0.0, 0.005, 0.01, true, 1.0), 0.02, 1e-15);
}

TEST(StepSizeAfterRejection, ShrinksByTheControllerOrByAQuarterAfterANewtonFailure) {
  // err = 0.9^3 * 8: factor 0.5.
  EXPECT_NEAR(StepSizeAfterRejection(true, 0.729 * 8.0, 0.01), 0.005, 1e-15);
  // Just above tolerance: at most 0.9; far above: at least 0.1.
  EXPECT_NEAR(StepSizeAfterRejection(true, 1.0 + 1e-12, 0.01), 0.009, 1e-12);
  EXPECT_NEAR(StepSizeAfterRejection(true, 1e6, 0.01), 0.001, 1e-15);
  EXPECT_EQ(StepSizeAfterRejection(false, INFINITY, 0.01), 0.0025);
}

TEST(RejectionDivergence, FixedStepFailureAndStepUnderflowEndTheRun) {
  EXPECT_FALSE(RejectionDivergence(true, true, 1e-3, 5e-4, 1e-10).has_value());
  const auto fixed = RejectionDivergence(false, false, 0.5, 0.5, 1e-10);
  ASSERT_TRUE(fixed.has_value());
  EXPECT_EQ(*fixed, "Newton iteration failed at the fixed time step 0.5 s; leave time.dt unset for automatic steps");
  const auto underflow = RejectionDivergence(true, false, 4e-10, 1e-10 / 2, 1e-10);
  ASSERT_TRUE(underflow.has_value());
  EXPECT_EQ(*underflow, "step size underflow (dt < 1e-10 s, Newton iteration failing)");
  EXPECT_EQ(RejectionDivergence(true, true, 1e-10, 5e-11, 1e-10).value_or(""), "step size underflow (dt < 1e-10 s)");
  // At the smallest step exactly the run goes on.
  EXPECT_FALSE(RejectionDivergence(true, true, 4e-10, 1e-10, 1e-10).has_value());
}

TEST(ContactBlowUp, PenetrationDeeperThanTheLimitEndsTheRun) {
  EXPECT_FALSE(ContactBlowUp(0.0, 1.0).has_value());
  EXPECT_FALSE(ContactBlowUp(1.0, 1.0).has_value());
  const auto reason = ContactBlowUp(1.25, 1.0);
  ASSERT_TRUE(reason.has_value());
  EXPECT_EQ(*reason, "contact blow-up: penetration 1.25 of the local radius");
}

}  // namespace
}  // namespace octoarm::simulation
