// `octoarm fit` recovers the parameters a session was rendered with: the
// whole video side (track, reconstruct) and the fit, through the command
// line, on a committed sample and on sessions synthesized here.
//
// - reaching (committed): mu_tilde 15, a low gain, target (0.12, 0.06) m in reach;
// - a gain near the stability limit of docs/simulation.md (mu_tilde 40,
//   target (0.10, 0.08) m in reach), synthesized with the reaching camera;
// - a target far out of reach (0.5, 0.25) m, whose distance the movement
//   barely shows: its interval must span at least half of its bounds.
// - the committed turning_base and moving_base samples (mu_tilde 40, the
//   base turned by 0.45 rad or shifted by 3.2 cm): mu_tilde alone, the rest
//   from their scenario with mu_tilde set to 30, so the measured base motion
//   must carry the base's movement into the simulation.
// Each fit is mu_tilde in [5, 80] (and the target position), 8 searches, seed 1.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "tests/testing/golden.h"
#include "tests/testing/run_command.h"
#include "tests/testing/temp_dir.h"

namespace octoarm {
namespace {

const std::string kOctoarm = OCTOARM_BINARY;
const std::string kCamera =
    R"("width":640,"height":480,"meters_per_pixel":0.0005,"base_px":[200,390],"base_direction_px":[1,0],)"
    R"("sensor_noise":1.5,"write_background":true,"marks":{"noise_px":0.5,"drop_probability":0.05})";

// Renders data/scenarios/bend_propagation.json over 2 s with the given gain
// and target into `folder`.
void Synthesize(const std::string& folder, double mu_tilde, const std::string& target, int seed) {
  const std::string command = kOctoarm + " synth data/scenarios/bend_propagation.json --quiet --out " + folder +
                              " --set time.duration=2 --set control.mu_tilde=" + std::to_string(mu_tilde) +
                              " --set 'target.position=" + target + "' --set 'render={" + kCamera +
                              ",\"seed\":" + std::to_string(seed) + "}'";
  const testing::CommandResult result = testing::RunShell(command);
  ASSERT_EQ(result.exit_code, 0) << result.output;
}

nlohmann::json Fit(const std::string& session, const std::string& out, const std::string& target_bounds) {
  const testing::CommandResult result =
      testing::RunShell(kOctoarm + " fit " + session +
                        " --params control.mu_tilde,target.position --bound control.mu_tilde=5,80 --bound "
                        "'target.position=" +
                        target_bounds + "' --quiet --out " + out);
  EXPECT_EQ(result.exit_code, 0) << result.output;
  std::ifstream file(out + "/fit.json");
  EXPECT_TRUE(file.good()) << out << "/fit.json";
  return file.good() ? nlohmann::json::parse(file) : nlohmann::json::object();
}

// The fitted values' errors against those that rendered the session, held
// to tests/golden/fit_<golden>.json.
void ExpectNoWorseThanGolden(const std::string& golden, double mu_error, std::optional<double> target_error_m) {
  std::vector<testing::GoldenFigure> figures = {
      {"mu_tilde_relative_error", mu_error, true, std::max(0.2 * mu_error, 0.005)}};
  if (target_error_m)
    figures.push_back({"target_error_m", *target_error_m, true, std::max(0.2 * *target_error_m, 5e-4)});
  testing::CheckGolden("fit_" + golden, figures);
}

void ExpectRecovered(const std::string& golden, const nlohmann::json& fit, double mu_tilde, double target_x,
                     double target_y) {
  const double mu = fit.at("best").at("control.mu_tilde").get<double>();
  const std::vector<double> target = fit.at("best").at("target.position").get<std::vector<double>>();
  const nlohmann::json& interval = fit.at("uncertainty").at("interval_2sigma");
  std::printf("mu_tilde %.3f (true %.1f), target (%.4f, %.4f) m (true (%.2f, %.2f)); 2-sigma %s\n", mu, mu_tilde,
              target[0], target[1], target_x, target_y, interval.dump().c_str());
  EXPECT_NEAR(mu, mu_tilde, 0.1 * mu_tilde);
  EXPECT_LT(std::hypot(target[0] - target_x, target[1] - target_y), 0.01);
  ExpectNoWorseThanGolden(golden, std::abs(mu / mu_tilde - 1), std::hypot(target[0] - target_x, target[1] - target_y));
  const auto mu_interval = interval.at("control.mu_tilde").get<std::vector<double>>();
  EXPECT_LE(mu_interval[0], mu_tilde);
  EXPECT_GE(mu_interval[1], mu_tilde);
  const nlohmann::json& position = interval.at("target.position");
  const double truth[2] = {target_x, target_y};
  for (std::size_t c = 0; c < 2; ++c) {
    EXPECT_LE(position[0][c].get<double>(), truth[c]) << "component " << c;
    EXPECT_GE(position[1][c].get<double>(), truth[c]) << "component " << c;
  }
}

// Fits mu_tilde alone to a committed sample rendered with mu_tilde 40.
void ExpectGainOfMovingBaseSample(const std::string& name) {
  const testing::TempDir dir;
  const std::string out = (dir.path() / "fit").string();
  const std::string session = "data/sessions/" + name;
  const testing::CommandResult result =
      testing::RunShell(kOctoarm + " fit " + session + " --params control.mu_tilde --bound control.mu_tilde=5,80 " +
                        "--scenario " + session + "/scenario.json --set control.mu_tilde=30 --quiet --out " + out);
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const nlohmann::json fit = nlohmann::json::parse(std::ifstream(out + "/fit.json"));
  const double mu = fit.at("best").at("control.mu_tilde").get<double>();
  const auto interval = fit.at("uncertainty").at("interval_2sigma").at("control.mu_tilde").get<std::vector<double>>();
  std::printf("%s: mu_tilde %.3f (true 40), 2-sigma [%.2f, %.2f]\n", name.c_str(), mu, interval[0], interval[1]);
  EXPECT_NEAR(mu, 40, 4);
  EXPECT_LE(interval[0], 40);
  EXPECT_GE(interval[1], 40);
  ExpectNoWorseThanGolden(name, std::abs(mu / 40 - 1), std::nullopt);
}

TEST(FitRecovery, ATurningBaseIsPrescribed) { ExpectGainOfMovingBaseSample("turning_base"); }

TEST(FitRecovery, AMovingBaseIsPrescribed) { ExpectGainOfMovingBaseSample("moving_base"); }

TEST(FitRecovery, ALowGainAndATargetInReach) {
  const testing::TempDir dir;
  ExpectRecovered("reaching", Fit("data/sessions/reaching", (dir.path() / "fit").string(), "[[0,0],[0.3,0.3]]"), 15,
                  0.12, 0.06);
}

TEST(FitRecovery, AGainNearTheStabilityLimit) {
  const testing::TempDir dir;
  const std::string session = (dir.path() / "session").string();
  Synthesize(session, 40, "[0.1,0.08]", 17);
  ExpectRecovered("synthesized_mu40", Fit(session, (dir.path() / "fit").string(), "[[0,0],[0.3,0.3]]"), 40, 0.10, 0.08);
}

TEST(FitRecovery, ATargetOutOfReachLeavesItsDistanceOpen) {
  const testing::TempDir dir;
  const std::string session = (dir.path() / "session").string();
  Synthesize(session, 30, "[0.5,0.25]", 17);
  // Bounds along the line of sight from the base, where only the distance varies.
  const nlohmann::json fit = Fit(session, (dir.path() / "fit").string(), "[[0.3,0.15],[1.1,0.55]]");
  const nlohmann::json& position = fit.at("uncertainty").at("interval_2sigma").at("target.position");
  std::printf("target (%s) m, 2-sigma %s\n", fit.at("best").at("target.position").dump().c_str(),
              position.dump().c_str());
  const double lower[2] = {0.3, 0.15}, upper[2] = {1.1, 0.55};
  for (std::size_t c = 0; c < 2; ++c) {
    const double span = position[1][c].get<double>() - position[0][c].get<double>();
    EXPECT_GE(span, 0.5 * (upper[c] - lower[c])) << "component " << c;
  }
}

}  // namespace
}  // namespace octoarm
