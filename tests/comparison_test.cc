// Each sample of data/sessions is a video filmed from the very simulation
// it is compared with: `octoarm run` must find the two alike (a perfect
// instrument reports correlation 1 and a peak ratio of 1), and the video's
// compared profile must be its truth's. The figures are also held to
// tests/golden/compare_<sample>.json.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "tests/testing/compared_profile.h"
#include "tests/testing/golden.h"
#include "tests/testing/run_command.h"
#include "tests/testing/truth.h"

namespace octoarm {
namespace {

namespace fs = std::filesystem;

class Comparison : public ::testing::Test {
 protected:
  // The sample's comparison held to the acceptance bounds and its golden:
  // correlation >= min_r, |peak_speed_ratio - 1| <= ratio_error, NRMSE <=
  // 0.05 and the peak within a frame of the simulation's (`shape_bounds`),
  // and against truth.json r >= min_truth_r and the peak within
  // truth_peak_error.
  static void Expect(const std::string& sample, double min_r, double ratio_error, bool shape_bounds, double min_truth_r,
                     double truth_peak_error) {
    const fs::path out =
        fs::temp_directory_path() / ("octoarm_comparison_" + sample + "_" + std::to_string(::getpid()));
    fs::remove_all(out);
    const testing::CommandResult run = testing::RunShell(
        std::string(OCTOARM_BINARY) + " compare --quiet data/sessions/" + sample + " --out " + out.string());
    ASSERT_EQ(run.exit_code, 0) << run.output;
    const nlohmann::json comparison = testing::ReadJson(out / "comparison.json");
    fs::remove_all(out);
    const nlohmann::json truth = testing::LoadTruth("data/sessions/" + sample);
    const nlohmann::json& m = comparison.at("metrics");
    const double r = m.at("correlation"), nrmse = m.at("nrmse"), ratio = m.at("peak_speed_ratio");
    const double shift_s = m.at("peak_time_shift_s");
    const double frame_s = 1 / truth.at("fps").get<double>();
    const testing::AgainstTruth t = testing::CompareWithTruth(comparison, truth);
    std::printf(
        "[%s] compare: r %.4f, NRMSE %.4f, peak ratio %.4f, peak shift %+.4f s | against truth: r %.4f, peak "
        "%.4f (%d pairs) | band holds the truth at %d/%d\n",
        sample.c_str(), r, nrmse, ratio, shift_s, t.r, t.peak_ratio, t.pairs, t.band_inside, t.band_points);
    EXPECT_GE(r, min_r);
    EXPECT_LE(std::abs(ratio - 1), ratio_error);
    if (shape_bounds) {
      EXPECT_LE(nrmse, 0.05);
      EXPECT_LE(std::abs(shift_s), frame_s + 1e-9);
    }
    EXPECT_GE(t.pairs, 10);
    EXPECT_GE(t.r, min_truth_r);
    EXPECT_LE(std::abs(t.peak_ratio - 1), truth_peak_error);
    auto tolerance = [](double value, double floor) { return std::max(0.1 * std::abs(value), floor); };
    testing::CheckGolden(
        "compare_" + sample,
        {{"correlation", r, false, std::max(0.1 * (1 - r), 0.001)},
         {"nrmse", nrmse, true, tolerance(nrmse, 0.003)},
         {"peak_ratio_error", std::abs(ratio - 1), true, tolerance(std::abs(ratio - 1), 0.005)},
         {"peak_time_shift_s", std::abs(shift_s), true, frame_s},
         {"truth_r", t.r, false, std::max(0.1 * (1 - t.r), 0.001)},
         {"truth_peak_error", std::abs(t.peak_ratio - 1), true, tolerance(std::abs(t.peak_ratio - 1), 0.005)}});
  }
};

TEST_F(Comparison, Clean) { Expect("clean", 0.99, 0.03, true, 0.995, 0.03); }
TEST_F(Comparison, Noisy) { Expect("noisy", 0.99, 0.03, true, 0.995, 0.03); }
TEST_F(Comparison, TurningBase) { Expect("turning_base", 0.99, 0.03, true, 0.995, 0.03); }
TEST_F(Comparison, MovingBase) { Expect("moving_base", 0.99, 0.03, true, 0.995, 0.03); }
TEST_F(Comparison, Reaching) { Expect("reaching", 0.99, 0.03, true, 0.995, 0.03); }
// 10 frames/s, 21 frames at 1 mm/px: a short sparse clip, its background
// estimated from the few frames it has (docs/tracking.md, step 5).
TEST_F(Comparison, DeepLabCutSequence) { Expect("dlc_sequence", 0.98, 0.05, true, 0.99, 0.05); }

}  // namespace
}  // namespace octoarm
