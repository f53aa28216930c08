// A diverging run returns summary.diverged with a time and a cause; it never
// throws. Bad scenarios and options throw InputError.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"
#include "simulation/simulation.h"
#include "simulation/testing_cases.h"

namespace octoarm::simulation {
namespace {

TEST(Divergence, NonFiniteStateIsReportedNotThrown) {
  Scenario s = testing::BendFormation();
  s.time.duration_s = 0.2;
  s.initial.curvature = {{0.0, 0.0}, {0.1, std::numeric_limits<double>::quiet_NaN()}, {0.2, 0.0}};
  SimulationResult r;
  ASSERT_NO_THROW(r = Simulate(s));
  EXPECT_TRUE(r.summary.diverged);
  EXPECT_FALSE(r.summary.divergence_reason.empty());
  EXPECT_LT(r.summary.diverged_at_s, 0.2);
}

TEST(Divergence, HugeFixedStepIsReported) {
  Scenario s = testing::BendPropagation();
  s.time.dt_s = 0.5;
  s.time.output_interval_s = 0.5;
  SimulationResult r;
  ASSERT_NO_THROW(r = Simulate(s));
  EXPECT_TRUE(r.summary.diverged) << r.summary.BriefReport();
  EXPECT_NE(r.summary.divergence_reason.find("fixed time step"), std::string::npos) << r.summary.divergence_reason;
}

TEST(Divergence, ContactBlowUpIsReported) {
  Scenario s = testing::ObstacleCase();
  SimulationOptions options;
  options.contact_stiffness_n_per_m = 1e-4;  // far too soft: the arm sinks through the disc.
  SimulationResult r;
  ASSERT_NO_THROW(r = Simulate(s, options));
  EXPECT_TRUE(r.summary.diverged);
  EXPECT_NE(r.summary.divergence_reason.find("contact blow-up"), std::string::npos) << r.summary.divergence_reason;
  EXPECT_GT(r.summary.diverged_at_s, 0.0);
}

// A gain 1e12 1/m makes the loop so stiff that the step size collapses to
// ~1e-9 s: the run ends as diverged within some thousands of steps (a
// fraction of a second), not after the hundred million of the step limit.
TEST(Divergence, AFarTooHighGainEndsAsAStepSizeCollapseEarly) {
  Scenario s = testing::BendFormation();
  s.control->mu_tilde_per_m = 1e12;
  SimulationResult r;
  ASSERT_NO_THROW(r = Simulate(s));
  EXPECT_TRUE(r.summary.diverged);
  EXPECT_EQ(r.summary.divergence_reason.rfind("step size collapse", 0), 0u) << r.summary.divergence_reason;
  EXPECT_LE(r.summary.steps, 20000);
  EXPECT_LT(r.summary.diverged_at_s, 1e-3);
}

TEST(Divergence, BadInputThrows) {
  Scenario s = testing::BendFormation();
  s.rod.elements = 1;
  EXPECT_THROW(Simulate(s), InputError);
  SimulationOptions options;
  options.min_step_s = -1.0;
  EXPECT_THROW(Simulate(testing::BendFormation(), options), InputError);
}

// Every options rule names the field, its value and the rule.
TEST(SimulationOptions, CheckNamesTheFieldTheValueAndTheRule) {
  auto message = [](const SimulationOptions& options) {
    try {
      options.Check();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(SimulationOptions{}), "no error");
  SimulationOptions negative;
  negative.min_step_s = -1.0;
  EXPECT_EQ(message(negative), "simulation options: min_step_s: must be > 0, got -1");
  SimulationOptions crossed;
  crossed.initial_step_s = 1.0;
  crossed.min_step_s = 2.0;
  EXPECT_EQ(message(crossed), "simulation options: min_step_s: must be <= initial_step_s = 1, got 2");
  SimulationOptions no_newton;
  no_newton.max_newton_iterations = 0;
  EXPECT_EQ(message(no_newton), "simulation options: max_newton_iterations: must be >= 1, got 0");
  SimulationOptions no_max;
  no_max.max_step_s = 0.0;
  EXPECT_EQ(message(no_max), "simulation options: max_step_s: must be > 0, got 0");
  SimulationOptions soft;
  soft.contact_stiffness_n_per_m = 0.0;
  EXPECT_EQ(message(soft), "simulation options: contact_stiffness_n_per_m: must be > 0, got 0");
}

}  // namespace
}  // namespace octoarm::simulation
