// The compared profile against the truth on sessions filmed for the
// purpose (synth, one bend propagation, the samples' render settings): at
// 25, 30 and 60 frames/s it is its truth's. About 20 s.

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

// scripts/make-samples' clean and turning-base settings: VGA at 0.5 mm/px,
// light sensor noise, a background image, marks with 0.5 px of noise and
// 5 % missing.
void Film(const fs::path& session, unsigned seed, int fps) {
  const std::string render =
      "{\"width\":640,\"height\":480,\"meters_per_pixel\":0.0005,\"base_px\":[200,390],\"base_direction_px\":[1,0],"
      "\"seed\":" +
      std::to_string(seed) + ",\"fps\":" + std::to_string(fps) +
      ",\"sensor_noise\":1.0,\"write_background\":true,\"marks\":{\"noise_px\":0.5,\"drop_probability\":0.05}}";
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

}  // namespace
}  // namespace octoarm
