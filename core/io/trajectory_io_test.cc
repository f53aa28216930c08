#include "core/io/trajectory_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>

#include "core/error.h"
#include "core/io/output_writer.h"
#include "tests/testing/temp_dir.h"

namespace octoarm::io {
namespace {

BendTrack TwoFrameBend() {
  BendTrack bend;
  bend.t_s = {0.0, 0.1};
  bend.s_m = bend.s_peak_m = {0.05, 0.06};
  bend.x_m = {0.05, 0.06};
  bend.y_m = {0.0, 0.0};
  bend.kappa_per_m = {40, 41};
  bend.segment = {0, 0};
  bend.speed_m_per_s = bend.speed_filtered_m_per_s = {0.2, 0.2};
  bend.arclength_speed_m_per_s = {0.1, 0.1};
  bend.material_speed_m_per_s = bend.material_speed_filtered_m_per_s = {0.3, 0.3};
  bend.base_relative_speed_m_per_s = bend.base_relative_speed_filtered_m_per_s = {0.15, 0.15};
  bend.base_relative_material_speed_m_per_s = bend.base_relative_material_speed_filtered_m_per_s = {0.25, 0.25};
  bend.main_segment = 0;
  bend.peak_speed_m_per_s = 0.2;
  return bend;
}

ArmTrajectory ControlledArmWithTarget() {
  ArmTrajectory arm;
  arm.s_m = {0.0, 0.05, 0.1};
  for (int k = 0; k < 3; ++k) {
    ArmFrame frame;
    frame.t_s = 0.01 * k;
    frame.x_m = {0.0, 0.05, 0.1 - 1e-3 * k};
    frame.y_m = {0.0, 1.0 / 3.0 * 1e-3 * k, 2e-3 * k};
    frame.theta_rad = {0.0, 0.1 * k, 0.2 * k};
    frame.kappa_per_m = {2.0 * k, 1.0 / 7.0, 0.0};
    frame.u = {-1e-4 * k, 2.5e-5, 0.0};
    frame.has_target = true;
    frame.s_bar_m = 0.05 + 1e-3 * k;
    frame.target_m = Eigen::Vector2d(0.1, 0.08);
    arm.frames.push_back(frame);
  }
  return arm;
}

TEST(TrajectoryIo, FramesAreWrittenWithTheirKeysInOrderAndReadBackExactly) {
  octoarm::testing::TempDir dir;
  const auto file = dir.path() / "simulation.json";
  const ArmTrajectory arm = ControlledArmWithTarget();
  const std::vector<FrameMember> extra = {
      {"index", [](std::size_t k, int, std::string& out) { out += std::to_string(10 + k); }}};
  WriteJsonOutput(
      file, "simulation", {{"s", arm.s_m}}, {}, 0,
      {{"frames", [&](TextSink& out) { WriteFramesJson(FrameSequence<ArmFrame>::Of(arm.frames), 0, extra, out); }}});
  std::ifstream in(file);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Every member in key order, as a JSON tree (std::map) writes it.
  const std::vector<std::string> keys = {
      "index", "kappa", "muscle_bottom", "muscle_top", "s_bar", "t", "target", "theta", "u", "x", "y"};
  std::size_t at = text.find("\"frames\":[{");
  ASSERT_NE(at, std::string::npos);
  for (const std::string& key : keys) {
    const std::size_t next = text.find("\"" + key + "\":", at);
    ASSERT_NE(next, std::string::npos) << key;
    EXPECT_LT(next, text.find('}', at)) << key << " is not in the first frame";
    at = next;
  }
  const nlohmann::json document = nlohmann::json::parse(text);
  EXPECT_LT(text.find("\"frames\""), text.find("\"inputs\""));
  EXPECT_LT(text.find("\"octoarm_version\""), text.find("\"s\":"));
  EXPECT_EQ(document["frames"][2]["index"], 12);
  EXPECT_EQ(document["frames"][1]["muscle_bottom"], nlohmann::json({-1e-4, 0.0, 0.0}));
  EXPECT_EQ(document["frames"][1]["muscle_top"], nlohmann::json({0.0, 2.5e-5, 0.0}));
  const ArmTrajectory back = LoadTrajectory(file.string());
  ASSERT_EQ(back.frames.size(), arm.frames.size());
  for (std::size_t k = 0; k < arm.frames.size(); ++k) {
    EXPECT_EQ(back.frames[k].t_s, arm.frames[k].t_s);
    EXPECT_EQ(back.frames[k].y_m, arm.frames[k].y_m);
    EXPECT_EQ(back.frames[k].kappa_per_m, arm.frames[k].kappa_per_m);
    EXPECT_EQ(back.frames[k].u, arm.frames[k].u);
    EXPECT_EQ(back.frames[k].s_bar_m, arm.frames[k].s_bar_m);
  }
}

TEST(TrajectoryIo, FramesWhoseArraysDoNotMatchSAreNamed) {
  octoarm::testing::TempDir dir;
  const std::string frame = R"("t":0,"x":[0,1],"y":[0,0],"theta":[0,0],"kappa":[0,0])";
  const std::string other = R"("t":1,"x":[0,1,2],"y":[0,0,0],"theta":[0,0,0],"kappa":[0,0,0])";
  const std::string mixed = dir.Write("mixed.json", "{\"frames\":[{" + frame + "},{" + other + "}],\"s\":[0,1]}");
  try {
    LoadTrajectory(mixed);
    FAIL() << "no error";
  } catch (const InputError& error) {
    EXPECT_NE(
        std::string(error.what()).find("frames[1]: arrays must have one value per arc length of s (2 in frames[0])"),
        std::string::npos)
        << error.what();
  }
  const std::string short_s = dir.Write("short_s.json", "{\"frames\":[{" + frame + "}],\"s\":[0,0.5,1]}");
  try {
    LoadTrajectory(short_s);
    FAIL() << "no error";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("frames: arrays must have one value per arc length of s (3), got 2"),
              std::string::npos)
        << error.what();
  }
}

TEST(TrajectoryIo, FramesWithFewerDigitsHoldThatManyAndANonFiniteNumberIsNamed) {
  octoarm::testing::TempDir dir;
  ArmTrajectory arm = ControlledArmWithTarget();
  TextSink text;
  WriteFramesJson(FrameSequence<ArmFrame>::Of(arm.frames), 4, {}, text);
  const nlohmann::json frames = nlohmann::json::parse(text.text);
  EXPECT_EQ(frames[0]["kappa"][1].get<double>(), 0.1429);
  EXPECT_NE(text.text.find("\"t\":0.0,"), std::string::npos);  // a float stays a float
  arm.frames[2].theta_rad[1] = std::nan("");
  TextSink failed;
  try {
    WriteFramesJson(FrameSequence<ArmFrame>::Of(arm.frames), 4, {}, failed);
    FAIL() << "no error";
  } catch (const std::runtime_error& error) {
    EXPECT_STREQ(error.what(), "refusing to write a non-finite number at frames[2].theta[1]");
  }
}

TEST(TrajectoryIo, BaseRelativeSpeedsRoundTrip) {
  octoarm::testing::TempDir dir;
  const auto file = dir.path() / "reconstruction.json";
  WriteJsonOutput(file, "reconstruction", {{"bend", BendToJson(TwoFrameBend())}}, {});
  const BendTrack back = LoadBend(file.string());
  EXPECT_EQ(back.base_relative_speed_filtered_m_per_s, std::vector<double>({0.15, 0.15}));
  EXPECT_EQ(back.base_relative_material_speed_filtered_m_per_s, std::vector<double>({0.25, 0.25}));
}

TEST(TrajectoryIo, ABendWithoutBaseRelativeSpeedsHasAFixedBase) {
  octoarm::testing::TempDir dir;
  const auto file = dir.path() / "simulation.json";
  nlohmann::json bend = BendToJson(TwoFrameBend());
  for (const char* key : {"speed_base_relative", "speed_base_relative_filtered", "material_speed_base_relative",
                          "material_speed_base_relative_filtered"}) {
    bend.erase(key);
  }
  std::ofstream(file) << nlohmann::json{{"bend", bend}}.dump();
  const BendTrack back = LoadBend(file.string());
  EXPECT_EQ(back.base_relative_speed_filtered_m_per_s, back.speed_filtered_m_per_s);
  EXPECT_EQ(back.base_relative_material_speed_filtered_m_per_s, back.material_speed_filtered_m_per_s);
}

}  // namespace
}  // namespace octoarm::io
