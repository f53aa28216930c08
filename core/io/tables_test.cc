// The long-format tables written beside JSON outputs, from hand-made bodies.
#include "core/io/tables.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "tests/testing/temp_dir.h"

namespace octoarm::io {
namespace {

std::string Read(const std::filesystem::path& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(Tables, ArmAndBendTablesHaveOneRowPerNodeAndPerBendSample) {
  testing::TempDir dir;
  ArmTrajectory arm;
  arm.s_m = {0.0, 0.1};
  ArmFrame first;
  first.t_s = 0.0;
  first.x_m = {0.0, 0.1};
  first.y_m = {0.0, 0.0};
  first.theta_rad = {0.0, 0.0};
  first.kappa_per_m = {1.5, 0.0};
  first.u = {-2.0, 0.0};
  ArmFrame second;
  second.t_s = 0.5;
  second.x_m = {0.0, 0.09};
  second.y_m = {0.0, 0.02};
  second.theta_rad = {0.1, 0.3};
  second.kappa_per_m = {2.0, 0.0};
  second.u = {-1.0, 0.0};
  arm.frames = {first, second};
  const nlohmann::json body = {{"bend",
                                {{"t", {0.0, 0.5}},
                                 {"s", {0.05, 0.06}},
                                 {"x", {0.05, 0.055}},
                                 {"y", {0.0, 0.01}},
                                 {"s_peak", {0.05, 0.06}},
                                 {"kappa", {1.5, 2.0}},
                                 {"segment", {0, 1}},
                                 {"main_segment", 1},
                                 {"speed", {0.25, nullptr}}}}};
  const ArmFrames frames = ArmFrames::Of(arm);
  const auto written = WriteTables(dir.path() / "simulation.json", body, 0, &frames);
  ASSERT_EQ(written.size(), 3u);
  EXPECT_EQ(Read(dir.path() / "simulation_bend.csv"),
            "t,s,x,y,s_peak,kappa,segment,main,speed\n"
            "0,0.05,0.05,0,0.05,1.5,0,0,0.25\n"
            "0.5,0.06,0.055,0.01,0.06,2,1,1,\n");
  EXPECT_EQ(Read(dir.path() / "simulation_kappa.csv"), "t,s,kappa\n0,0,1.5\n0,0.1,0\n0.5,0,2\n0.5,0.1,0\n");
  EXPECT_EQ(Read(dir.path() / "simulation_centerline.csv"),
            "t,s,x,y,theta,u\n0,0,0,0,0,-2\n0,0.1,0.1,0,0,0\n0.5,0,0,0,0.1,-1\n0.5,0.1,0.09,0.02,0.3,0\n");
}

TEST(Tables, AReconstructionsTablesStartWithItsFrameIndex) {
  testing::TempDir dir;
  ArmTrajectory arm;
  arm.s_m = {0.0, 0.125};
  ArmFrame frame;
  frame.t_s = 0.25;
  frame.x_m = {0.0, 0.125};
  frame.y_m = {0.0, 0.0};
  frame.theta_rad = {0.0, 0.0};
  frame.kappa_per_m = {0.5, 0.0};
  arm.frames = {frame};
  const std::vector<int> index = {7};
  const ArmFrames frames = ArmFrames::Of(arm);
  WriteTables(dir.path() / "reconstruction.json", nlohmann::json::object(), 0, &frames, &index);
  EXPECT_EQ(Read(dir.path() / "reconstruction_kappa.csv"), "frame,t,s,kappa\n7,0.25,0,0.5\n7,0.25,0.125,0\n");
  EXPECT_EQ(Read(dir.path() / "reconstruction_centerline.csv"),
            "frame,t,s,x,y,theta\n7,0.25,0,0,0,0\n7,0.25,0.125,0.125,0,0\n");
}

TEST(Tables, TrackingTablesHoldCenterlinePointsAndMarks) {
  testing::TempDir dir;
  CenterlineTrack track;
  track.fps = 30.0;
  TrackedFrame seen;
  seen.index = 4;
  seen.t_s = 0.125;
  seen.ok = true;
  seen.centerline_px = {{10.0, 20.0}, {12.5, 21.0}};
  seen.centerline_m = {{0.0, 0.0}, {0.00125, 0.0005}};
  seen.marks = {{0, {11.0, 20.5}, {0.0005, 0.00025}, 0.9}};
  TrackedFrame lost;
  lost.index = 5;
  lost.t_s = 0.15;
  lost.reason = "no arm";
  track.frames = {seen, lost};
  const FrameSequence<TrackedFrame> frames = FrameSequence<TrackedFrame>::Of(track.frames);
  WriteTables(dir.path() / "tracking.json", {{"fps", track.fps}}, 0, nullptr, nullptr, &frames);
  EXPECT_EQ(Read(dir.path() / "tracking_centerline.csv"),
            "frame,t,ok,point,x_px,y_px,x,y\n4,0.125,1,0,10,20,0,0\n4,0.125,1,1,12.5,21,0.00125,5e-04\n");
  EXPECT_EQ(Read(dir.path() / "tracking_marks.csv"),
            "frame,t,marker,x_px,y_px,x,y,likelihood\n4,0.125,0,11,20.5,5e-04,0.00025,0.9\n");
}

TEST(Tables, OutputsWithoutFramesHaveNone) {
  testing::TempDir dir;
  EXPECT_TRUE(WriteTables(dir.path() / "comparison.json", {{"metrics", {{"correlation", 0.9}}}}).empty());
}

}  // namespace
}  // namespace octoarm::io
