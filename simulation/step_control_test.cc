// The decisions of the time loop (step_control.h), each alone: output
// times, landing on them, the step-size controller, and the verdicts that
// end a run as diverged.
#include "simulation/step_control.h"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace octoarm::simulation {
namespace {

TEST(LastOutputFrame, IncludesTheDurationWhenItIsAMultipleOfTheInterval) {
  EXPECT_EQ(LastOutputFrame(3.0, 0.01), 300);  // 3 / 0.01 = 299.99999999999994
  EXPECT_EQ(LastOutputFrame(1.0, 0.3), 3);     // 0.9 s is the last frame
  EXPECT_EQ(LastOutputFrame(0.0, 0.01), 0);    // only t = 0
  EXPECT_EQ(LastOutputFrame(0.5, 0.5), 1);
}

TEST(NextStop, EndsStepsAtTheBaseBreakpointsBeforeTheOutputTime) {
  const std::vector<double> breakpoints = {0.0, 0.25, 0.3, 0.6037, 1.0};
  const double eps = 1e-14;
  EXPECT_EQ(NextStop(0.2, 0.21, {}, eps), 0.21);                          // no base motion: the output time
  EXPECT_EQ(NextStop(0.0, 0.01, breakpoints, eps), 0.01);                 // the breakpoint at t is behind
  EXPECT_EQ(NextStop(0.24, 0.26, breakpoints, eps), 0.25);                // a breakpoint inside the interval
  EXPECT_EQ(NextStop(0.25, 0.26, breakpoints, eps), 0.26);                // ... reached: on to the output time
  EXPECT_EQ(NextStop(0.25 - 1e-16, 0.26, breakpoints, eps), 0.26);        // reached to round-off
  EXPECT_EQ(NextStop(0.29, 0.3, breakpoints, eps), 0.3);                  // a breakpoint at the output time
  EXPECT_EQ(NextStop(0.29, 0.3 - 1e-16, breakpoints, eps), 0.3 - 1e-16);  // ... to round-off
  EXPECT_EQ(NextStop(0.3, 0.61, breakpoints, eps), 0.6037);               // the next one only
  EXPECT_EQ(NextStop(1.0, 1.5, breakpoints, eps), 1.5);                   // past the last
}

TEST(NextTrialStep, LandsOnTheOutputTimeWithoutASliverStep) {
  struct Case {
    double remaining_s, dt_s;
    bool adaptive;
    double trial_s;
    bool clipped;
  };
  const Case cases[] = {
      {1.0, 0.1, true, 0.1, false},    // far from the output time: the current step
      {0.08, 0.1, true, 0.08, true},   // the rest fits in one step: all of it
      {0.1, 0.1, false, 0.1, true},    // exactly one fixed step
      {0.14, 0.1, true, 0.07, true},   // a rest below 1.5 dt: two halves ...
      {0.14, 0.1, false, 0.1, false},  // ... with automatic steps only
      {0.16, 0.1, true, 0.1, false},
  };
  for (const Case& c : cases) {
    const TrialStep t = NextTrialStep(c.remaining_s, c.dt_s, c.adaptive);
    EXPECT_DOUBLE_EQ(t.dt_s, c.trial_s) << "rest " << c.remaining_s << " adaptive " << c.adaptive;
    EXPECT_EQ(t.clipped, c.clipped) << "rest " << c.remaining_s << " adaptive " << c.adaptive;
  }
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

// A run 1 s long with a budget of 1e6 steps: steps of 1e-7 s would need 1e7.
TEST(PaceWatch, EndsARunWhoseStepsStayFarTooSmallForItsBudget) {
  PaceWatch watch;
  long steps = 0;
  double t = 0.0;
  std::optional<std::string> verdict;
  while (!verdict && steps < 100000) {
    ++steps;
    t += 1e-7;
    verdict = watch.AfterStep(steps, t, 1.0, 1'000'000);
  }
  ASSERT_TRUE(verdict);
  // The verdict comes after kSlowWindows windows in a row, not before.
  EXPECT_EQ(steps, PaceWatch::kWindowSteps * PaceWatch::kSlowWindows);
  EXPECT_EQ(verdict->rfind("step size collapse (mean step 1e-07 s over the last 4000 steps", 0), 0u) << *verdict;
}

TEST(PaceWatch, APassingStretchOfSmallStepsDoesNotEndTheRun) {
  PaceWatch watch;
  long steps = 0;
  double t = 0.0;
  // Seven slow windows (a contact), then steps of 1e-4 s: 1e4 steps for 1 s, well in budget.
  for (int window = 0; window < 20; ++window) {
    const double dt = window < PaceWatch::kSlowWindows - 1 ? 1e-7 : 1e-4;
    for (long k = 0; k < PaceWatch::kWindowSteps; ++k) {
      ++steps;
      t += dt;
      EXPECT_FALSE(watch.AfterStep(steps, t, 1.0, 1'000'000)) << "step " << steps;
    }
  }
}

}  // namespace
}  // namespace octoarm::simulation
