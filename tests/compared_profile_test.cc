// The compared profile against the truth on sessions filmed for the
// purpose (synth, one bend propagation, the samples' render settings): at
// 25, 30 and 60 frames/s it is its truth's; over 20 seeds at 30 frames/s,
// with the clean and with the noisy samples' settings, the 0.9 band holds
// the truth at 80-97 % of the movement's time points (docs/benchmarks.md,
// "The band"). About two minutes.

#include "tests/testing/compared_profile.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "tests/testing/run_command.h"
#include "tests/testing/temp_dir.h"
#include "tests/testing/truth.h"

namespace octoarm {
namespace {

namespace fs = std::filesystem;

const std::string kOctoarm = OCTOARM_BINARY;

// scripts/make-samples' clean and turning-base settings: light sensor
// noise, a background image, marks with 0.5 px of noise and 5 % missing.
const std::string kCleanRender =
    "\"sensor_noise\":1.0,\"write_background\":true,\"marks\":{\"noise_px\":0.5,\"drop_probability\":0.05}";
// Its noisy settings: sensor noise 4, flicker, no background image, marks
// 2 px off and 20 % missing.
const std::string kNoisyRender =
    "\"sensor_noise\":4.0,\"flicker_amplitude\":0.08,\"flicker_frequency\":0.7,\"write_background\":false,"
    "\"marks\":{\"noise_px\":2,\"drop_probability\":0.2}";

// One bend propagation filmed in VGA at 0.5 mm/px with the samples' `render` settings.
void Film(const fs::path& session, unsigned seed, int fps, const std::string& render_settings = kCleanRender) {
  const std::string render =
      "{\"width\":640,\"height\":480,\"meters_per_pixel\":0.0005,\"base_px\":[200,390],\"base_direction_px\":[1,0],"
      "\"seed\":" +
      std::to_string(seed) + ",\"fps\":" + std::to_string(fps) + "," + render_settings + "}";
  const testing::CommandResult synth =
      testing::RunShell(kOctoarm +
                        " synth --quiet data/scenarios/bend_propagation.json --set 'name=\"calibration\"' "
                        "--set time.duration=2 --set 'render=" +
                        render + "' --out " + session.string());
  ASSERT_EQ(synth.exit_code, 0) << synth.output;
}

void RunAll(const fs::path& sessions, const fs::path& out) {
  const testing::CommandResult run =
      testing::RunShell(kOctoarm + " run --quiet " + sessions.string() + " --out " + out.string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
}

testing::AgainstTruth Measured(const fs::path& sessions, const fs::path& out, const std::string& name) {
  return testing::CompareWithTruth(testing::ReadJson(out / name / "comparison.json"),
                                   testing::LoadTruth((sessions / name).string()));
}

TEST(ComparedProfile, IsTheTruthsAtTwentyFiveThirtyAndSixtyFramesPerSecond) {
  testing::TempDir dir;
  for (const int fps : {25, 30, 60}) Film(dir.path() / "sessions" / ("fps" + std::to_string(fps)), 21, fps);
  RunAll(dir.path() / "sessions", dir.path() / "runs");
  for (const int fps : {25, 30, 60}) {
    const std::string name = "fps" + std::to_string(fps);
    const testing::AgainstTruth t = Measured(dir.path() / "sessions", dir.path() / "runs", name);
    std::printf("[%s] against truth: r %.4f, peak %.4f (%d pairs)\n", name.c_str(), t.r, t.peak_ratio, t.pairs);
    EXPECT_GE(t.pairs, 20) << name;
    EXPECT_GE(t.r, 0.995) << name;
    EXPECT_LE(std::abs(t.peak_ratio - 1), 0.03) << name;
  }
}

// Seed 112's pilot frames have GCV's minimum at an interpolating weight
// (135.8 of 136 points' degrees of freedom, its noise estimate 0.06
// sigma_c): too few residual degrees of freedom to test its noise against
// sigma_c at its own count, it is tested at the floor's, held to the floor,
// and the bend track is one segment that is its truth's.
TEST(ComparedProfile, AnInterpolatingWeightIsHeldToTheFloor) {
  testing::TempDir dir;
  Film(dir.path() / "sessions" / "seed12", 112, 30);
  RunAll(dir.path() / "sessions", dir.path() / "runs");
  const nlohmann::json reconstruction = testing::ReadJson(dir.path() / "runs" / "seed12" / "reconstruction.json");
  const nlohmann::json& dof = reconstruction.at("summary").at("chi_c_dof");
  EXPECT_TRUE(dof.at("floor_applies").get<bool>()) << dof.dump();
  EXPECT_TRUE(dof.at("floor_bound").get<bool>()) << dof.dump();
  EXPECT_LE(dof.at("degrees_of_freedom").get<double>(), 0.51 * dof.at("points").get<double>()) << dof.dump();
  const testing::AgainstTruth t = Measured(dir.path() / "sessions", dir.path() / "runs", "seed12");
  std::printf("[seed12] against truth: r %.4f, peak %.4f (%d pairs)\n", t.r, t.peak_ratio, t.pairs);
  EXPECT_GE(t.pairs, 45);
  EXPECT_GE(t.r, 0.995);
  EXPECT_LE(std::abs(t.peak_ratio - 1), 0.03);
}

// The band's coverage of the truth, pooled over the movement's time points
// of 20 seeds filmed with `render_settings`: within the 80-97 % that a
// calibrated 0.9 band holds (docs/benchmarks.md, "The band"), not the
// near-certainty of a band too wide to tell a model from another.
void ExpectCalibratedBand(const std::string& render_settings) {
  testing::TempDir dir;
  constexpr int kSeeds = 20;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    Film(dir.path() / "sessions" / ("seed" + std::to_string(seed)), 100 + seed, 30, render_settings);
  }
  RunAll(dir.path() / "sessions", dir.path() / "runs");
  int points = 0, inside = 0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const std::string name = "seed" + std::to_string(seed);
    const testing::AgainstTruth t = Measured(dir.path() / "sessions", dir.path() / "runs", name);
    std::printf("[%s] the band holds the truth at %d of %d\n", name.c_str(), t.band_inside, t.band_points);
    points += t.band_points;
    inside += t.band_inside;
  }
  const double coverage = static_cast<double>(inside) / points;
  std::printf("the 0.9 band holds the truth at %d of %d time points (%.3f)\n", inside, points, coverage);
  EXPECT_GE(points, 20 * kSeeds);
  EXPECT_GE(coverage, 0.80);
  EXPECT_LE(coverage, 0.97);
}

TEST(Band, HoldsTheTruthAtItsLevelWithTheCleanSamplesNoise) { ExpectCalibratedBand(kCleanRender); }
TEST(Band, HoldsTheTruthAtItsLevelWithTheNoisySamplesNoise) { ExpectCalibratedBand(kNoisyRender); }

}  // namespace
}  // namespace octoarm
