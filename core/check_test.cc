#include "core/check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tests/testing/input_error.h"

namespace octoarm {
namespace {

using testing::InputErrorOf;

TEST(OptionsCheck, NamesTheOptionsTheFieldTheValueAndTheRule) {
  const OptionsCheck check("tracking options");
  EXPECT_EQ(InputErrorOf([&] { check.Member("centerline").AtLeast("points", 1, 2); }),
            "tracking options: centerline.points: must be >= 2, got 1");
  EXPECT_EQ(InputErrorOf([&] { check.Positive("threads", -0.5); }), "tracking options: threads: must be > 0, got -0.5");
  EXPECT_EQ(InputErrorOf([&] { check.Within("f", 1.25, 0, 1); }), "tracking options: f: must be in [0, 1], got 1.25");
  EXPECT_EQ(InputErrorOf([&] { check.Between("f", 1, 0, 1); }), "tracking options: f: must be in (0, 1), got 1");
  EXPECT_EQ(InputErrorOf([&] { check.NonNegative("x", -1e308); }), "tracking options: x: must be >= 0, got -1e+308");
  EXPECT_EQ(InputErrorOf([&] { check.AtMost("min_step_s", 0.2, 0.1); }),
            "tracking options: min_step_s: must be <= 0.1, got 0.2");
  EXPECT_EQ(InputErrorOf([&] { check.Member("a").Member("b").Require(false, "c", "2", "<= d (1)"); }),
            "tracking options: a.b.c: must be <= d (1), got 2");
}

TEST(OptionsCheck, ANanFailsEveryRuleAndPassingRulesChain) {
  const OptionsCheck check("options");
  const double nan = std::nan("");
  EXPECT_EQ(InputErrorOf([&] { check.NonNegative("x", nan); }), "options: x: must be >= 0, got nan");
  EXPECT_EQ(InputErrorOf([&] { check.Positive("x", nan); }), "options: x: must be > 0, got nan");
  EXPECT_EQ(InputErrorOf([&] { check.AtLeast("x", nan, 1); }), "options: x: must be >= 1, got nan");
  EXPECT_EQ(InputErrorOf([&] { check.AtMost("x", nan, 1); }), "options: x: must be <= 1, got nan");
  EXPECT_EQ(InputErrorOf([&] { check.Within("x", nan, 0, 1); }), "options: x: must be in [0, 1], got nan");
  EXPECT_EQ(InputErrorOf([&] { check.Between("x", nan, 0, 1); }), "options: x: must be in (0, 1), got nan");
  EXPECT_EQ(InputErrorOf([&] { check.Positive("a", 1).AtLeast("b", 2, 2).Within("c", 0, 0, 1); }), "");
}

TEST(FormatNumber, ShortestRoundTrip) {
  EXPECT_EQ(FormatNumber(0.1), "0.1");
  EXPECT_EQ(FormatNumber(30), "30");
  EXPECT_EQ(FormatNumber(1e308), "1e+308");
  EXPECT_EQ(FormatNumber(-std::numeric_limits<double>::infinity()), "-inf");
}

}  // namespace
}  // namespace octoarm
