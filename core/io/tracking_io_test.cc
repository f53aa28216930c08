#include "core/io/tracking_io.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/io/output_writer.h"
#include "tests/testing/temp_dir.h"

namespace octoarm::io {
namespace {

CenterlineTrack SmallTrack() {
  CenterlineTrack track;
  track.fps = 30;
  TrackedFrame ok;
  ok.index = 4;
  ok.t_s = 4 / 30.0;
  ok.ok = true;
  ok.centerline_px = {{200, 390}, {210, 389.5}};
  ok.centerline_m = {{0, 0}, {0.005, 0.00025}};
  ok.marks = {{2, {205, 389}, {0.0025, 0.0005}, 0.9}};
  ok.tip_cut_px = 9.5;
  TrackedFrame lost;
  lost.index = 5;
  lost.t_s = 5 / 30.0;
  lost.reason = "arm not found";
  track.frames = {ok, lost};
  return track;
}

TEST(TrackingIo, RoundTripThroughTheWrittenFile) {
  octoarm::testing::TempDir dir;
  const auto file = dir.path() / "tracking.json";
  WriteJsonOutput(file, "tracking", TrackToJson(SmallTrack()), {});
  const CenterlineTrack back = LoadTrack(file.string());
  ASSERT_EQ(back.frames.size(), 2u);
  EXPECT_DOUBLE_EQ(back.fps, 30);
  const TrackedFrame& f = back.frames[0];
  EXPECT_EQ(f.index, 4);
  EXPECT_TRUE(f.ok);
  EXPECT_EQ(f.centerline_px[1], Eigen::Vector2d(210, 389.5));
  EXPECT_EQ(f.centerline_m[1], Eigen::Vector2d(0.005, 0.00025));
  ASSERT_EQ(f.marks.size(), 1u);
  EXPECT_EQ(f.marks[0].marker, 2);
  EXPECT_EQ(f.marks[0].position_m, Eigen::Vector2d(0.0025, 0.0005));
  EXPECT_DOUBLE_EQ(f.marks[0].likelihood, 0.9);
  EXPECT_DOUBLE_EQ(f.tip_cut_px, 9.5);
  EXPECT_FALSE(back.frames[1].ok);
  EXPECT_EQ(back.frames[1].tip_cut_px, 0.0);
  EXPECT_EQ(back.frames[1].reason, "arm not found");
}

TEST(TrackingIo, MalformedFilesNameThePath) {
  octoarm::testing::TempDir dir;
  auto error_of = [&](nlohmann::json body) -> std::string {
    const auto file = dir.path() / "t.json";
    WriteJsonOutput(file, "tracking", std::move(body), {});
    try {
      LoadTrack(file.string());
    } catch (const InputError& e) {
      return std::string(e.what()).substr(file.string().size());
    }
    return "";
  };
  nlohmann::json body = TrackToJson(SmallTrack());
  body["frames"][0]["centerline"].erase(0);
  EXPECT_EQ(error_of(body), ": frames[0]: centerline_px and centerline must have the same number of points");
  body = TrackToJson(SmallTrack());
  body["frames"][1].erase("ok");
  EXPECT_EQ(error_of(body), ": frames[1].ok: required field is missing");
}

}  // namespace
}  // namespace octoarm::io
