// `octoarm fit` recovers the gain control.mu_tilde of the committed
// `reaching` sample (a short synthetic video, 2 s at 30 frames/s, rendered
// with mu_tilde 15 and target (0.12, 0.06) m) through the whole video side
// (track, reconstruct) and the command's name-to-field mapping, from a start
// of 30: one search, the other fields from the sample's scenario. A fit that
// leaves the field where it started, or does not pass its value to the
// simulation, is off by a factor of 2. About 5 s.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tests/testing/run_command.h"
#include "tests/testing/temp_dir.h"

namespace octoarm {
namespace {

const std::string kOctoarm = OCTOARM_BINARY;

TEST(FitGain, RecoversTheGainOfTheReachingSampleFromAStartTwiceAsHigh) {
  const testing::TempDir dir;
  const std::string out = (dir.path() / "fit").string();
  const std::string session = "data/sessions/reaching";
  const testing::CommandResult result = testing::RunShell(
      kOctoarm + " fit " + session + " --params control.mu_tilde --bound control.mu_tilde=5,80 --scenario " + session +
      "/scenario.json --set control.mu_tilde=30 --starts 1 --jobs 2 --quiet --out " + out);
  ASSERT_EQ(result.exit_code, 0) << result.output;
  std::ifstream file(out + "/fit.json");
  ASSERT_TRUE(file.good()) << out << "/fit.json";
  const nlohmann::json fit = nlohmann::json::parse(file);
  const double start = fit.at("starts").at(0).at("initial").at("control.mu_tilde").get<double>();
  const double mu = fit.at("best").at("control.mu_tilde").get<double>();
  const auto interval = fit.at("uncertainty").at("interval_2sigma").at("control.mu_tilde").get<std::vector<double>>();
  std::printf("control.mu_tilde %.3f (true 15, start %.1f), 2-sigma [%.2f, %.2f]\n", mu, start, interval[0],
              interval[1]);
  EXPECT_EQ(start, 30) << "the search starts where --set puts the field";
  EXPECT_NEAR(mu, 15, 1.5) << "fitted control.mu_tilde " << mu << " (start " << start << ", rendered with 15)";
  EXPECT_LE(interval[0], 15);
  EXPECT_GE(interval[1], 15);
  // The fitted scenario carries the fitted gain.
  const nlohmann::json scenario = nlohmann::json::parse(std::ifstream(out + "/scenario.json"));
  EXPECT_DOUBLE_EQ(scenario.at("control").at("mu_tilde").get<double>(), mu);
}

}  // namespace
}  // namespace octoarm
