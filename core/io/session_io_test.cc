#include "core/io/session_io.h"

#include <gtest/gtest.h>

#include <fstream>
#include <utility>

#include "core/error.h"
#include "tests/testing/temp_dir.h"

namespace octoarm::io {
namespace {

using octoarm::testing::TempDir;

// SPEC.md's example session.json, verbatim.
constexpr char kSpecSession[] = R"({
  "schema": "octoarm.session/1",
  "video": "video.mp4",
  "fps": 30,
  "meters_per_pixel": 0.0005,
  "base_px": [40, 200],
  "base_direction_px": [1, 0],
  "arm_length": 0.2,
  "frames": {"first": 0, "last": -1},
  "markers": "markers.csv",
  "marker_arclengths": [0.0, 0.02, 0.04],
  "background": "background.png",
  "simulation": "scenario.json"
})";

// A session folder with every file SPEC.md's example names.
class SessionFolder : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const char* name : {"video.mp4", "background.png", "scenario.json"}) dir_.Write(name, "x");
    dir_.Write("markers.csv", "frame,marker,x_px,y_px\n0,0,40,200\n");
  }
  std::string Folder() const { return dir_.path().string(); }
  std::string File() const { return (dir_.path() / "session.json").string(); }
  void WriteSession(const nlohmann::json& document) { dir_.Write("session.json", document.dump()); }
  // The error of loading the SPEC example with `key` replaced (removed when value is empty).
  std::string ErrorWith(const std::string& key, const std::string& value) {
    nlohmann::json document = nlohmann::json::parse(kSpecSession);
    if (value.empty()) {
      document.erase(key);
    } else {
      document[key] = nlohmann::json::parse(value);
    }
    WriteSession(document);
    try {
      LoadSession(Folder());
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  TempDir dir_;
};

TEST_F(SessionFolder, ParsesEverySpecField) {
  WriteSession(nlohmann::json::parse(kSpecSession));
  const Session s = LoadSession(Folder());
  EXPECT_EQ(s.video, (dir_.path() / "video.mp4").string());
  EXPECT_DOUBLE_EQ(*s.fps, 30);
  EXPECT_DOUBLE_EQ(s.meters_per_pixel, 0.0005);
  EXPECT_EQ(s.base_px, Eigen::Vector2d(40, 200));
  EXPECT_EQ(*s.base_direction_px, Eigen::Vector2d(1, 0));
  EXPECT_DOUBLE_EQ(s.arm_length_m, 0.2);
  EXPECT_EQ(s.frames.first, 0);
  EXPECT_EQ(s.frames.last, -1);
  EXPECT_EQ(*s.markers, (dir_.path() / "markers.csv").string());
  EXPECT_EQ(s.marker_arclengths_m, (std::vector<double>{0.0, 0.02, 0.04}));
  EXPECT_EQ(*s.background, (dir_.path() / "background.png").string());
  EXPECT_EQ(*s.simulation, (dir_.path() / "scenario.json").string());
}

TEST_F(SessionFolder, OptionalFieldsDefault) {
  WriteSession({{"schema", "octoarm.session/1"},
                {"video", "video.mp4"},
                {"meters_per_pixel", 0.001},
                {"base_px", {1, 2}},
                {"arm_length", 0.15},
                {"base_direction_px", {0, -3}}});
  const Session s = LoadSession(Folder());
  EXPECT_FALSE(s.fps);
  EXPECT_EQ(s.frames.first, 0);
  EXPECT_EQ(s.frames.last, -1);
  EXPECT_EQ(*s.base_direction_px, Eigen::Vector2d(0, -1));  // normalised
  // markers.csv in the folder is used when the field is omitted (SPEC folder layout).
  EXPECT_EQ(*s.markers, (dir_.path() / "markers.csv").string());
  EXPECT_FALSE(s.background);
  EXPECT_FALSE(s.simulation);
}

TEST_F(SessionFolder, MalformedFieldsNameFileAndPath) {
  const std::string f = File();
  EXPECT_EQ(ErrorWith("schema", R"("octoarm.scenario/1")"),
            f + R"(: schema: expected "octoarm.session/1", got "octoarm.scenario/1")");
  EXPECT_EQ(ErrorWith("video", ""), f + ": video: required field is missing");
  EXPECT_EQ(ErrorWith("video", R"("missing.mp4")"),
            f + ": video: file not found: " + (dir_.path() / "missing.mp4").string());
  EXPECT_EQ(ErrorWith("fps", "0"), f + ": fps: must be > 0, got 0");
  EXPECT_EQ(ErrorWith("meters_per_pixel", R"("0.5 mm")"), f + ": meters_per_pixel: expected a number, got a string");
  EXPECT_EQ(ErrorWith("base_px", "[40]"), f + ": base_px: expected an array of two numbers [x, y], got an array of 1");
  EXPECT_EQ(ErrorWith("base_direction_px", "[0, 0]"), f + ": base_direction_px: must not be the zero vector");
  EXPECT_EQ(ErrorWith("arm_length", "-0.2"), f + ": arm_length: must be > 0, got -0.2");
  EXPECT_EQ(ErrorWith("frames", R"({"first": 10, "last": 5})"),
            f + ": frames.last: must be -1 (the last frame) or >= frames.first 10, got 5");
  EXPECT_EQ(ErrorWith("frames", R"({"first": -2})"), f + ": frames.first: must be >= 0, got -2");
  EXPECT_EQ(ErrorWith("frames", R"({"start": 0})"), f + ": frames.start: unknown key (known here: first, last)");
  EXPECT_EQ(ErrorWith("marker_arclengths", "[0.0, 0.3]"),
            f + ": marker_arclengths[1]: must lie in [0, arm_length = 0.2], got 0.3");
  EXPECT_EQ(ErrorWith("marker_arclengths", "[0.05, 0.02]"),
            f + ": marker_arclengths[1]: arc lengths must increase from base to tip, got 0.02 after 0.05");
  EXPECT_EQ(ErrorWith("background", R"("bg.png")"),
            f + ": background: file not found: " + (dir_.path() / "bg.png").string());
  EXPECT_EQ(ErrorWith("fsp", "30"),
            f + ": fsp: unknown key (known here: schema, video, fps, meters_per_pixel, base_px, base_direction_px, "
                "base, arm_length, frames, markers, marker_arclengths, background, simulation)");
}

TEST_F(SessionFolder, BaseDefaultsToAuto) {
  WriteSession(nlohmann::json::parse(kSpecSession));
  const Session s = LoadSession(Folder());
  EXPECT_EQ(s.base, BaseMode::kAuto);
  EXPECT_EQ(SessionToJson(s)["base"], "auto");
}

TEST_F(SessionFolder, BaseModesParseAndWriteBack) {
  for (const auto& [name, mode] : {std::pair{"auto", BaseMode::kAuto}, std::pair{"fixed", BaseMode::kFixed},
                                   std::pair{"moves", BaseMode::kMoves}}) {
    nlohmann::json document = nlohmann::json::parse(kSpecSession);
    document["base"] = name;
    // The SPEC example marks the base (arc length 0), which "fixed" contradicts.
    document["marker_arclengths"] = {0.02, 0.04};
    WriteSession(document);
    const Session s = LoadSession(Folder());
    EXPECT_EQ(s.base, mode) << name;
    EXPECT_EQ(SessionToJson(s)["base"], name);
  }
}

TEST(Session, WrittenFileHoldsBaseOnlyWhenNotAuto) {
  TempDir dir;
  Session session;
  session.video = "video.mp4";
  session.meters_per_pixel = 0.001;
  session.arm_length_m = 0.1;
  auto written = [&] {
    WriteSessionFile(dir.path(), session);
    return nlohmann::json::parse(std::ifstream(dir.path() / "session.json"));
  };
  EXPECT_FALSE(written().contains("base"));
  session.base = BaseMode::kMoves;
  EXPECT_EQ(written()["base"], "moves");
}

TEST_F(SessionFolder, BadBaseNamesTheChoices) {
  const std::string f = File();
  EXPECT_EQ(ErrorWith("base", R"("moving")"), f + R"(: base: expected "auto", "fixed" or "moves", got "moving")");
  EXPECT_EQ(ErrorWith("base", "true"), f + R"(: base: expected "auto", "fixed" or "moves", got a boolean)");
  EXPECT_EQ(ErrorWith("base", "0"), f + R"(: base: expected "auto", "fixed" or "moves", got a number)");
}

TEST_F(SessionFolder, FixedBaseContradictsABaseMark) {
  // kSpecSession's marker_arclengths start at 0: marker 0 marks the base.
  EXPECT_EQ(ErrorWith("base", R"("fixed")"),
            File() + R"(: base: "fixed" contradicts the base mark (marker 0 has arc length 0 in marker_arclengths); )"
                     "remove one of them");
  // "moves" agrees with a base mark.
  EXPECT_EQ(ErrorWith("base", R"("moves")"), "");
}

TEST(Session, MissingFolderOrFile) {
  TempDir dir;
  const std::string absent = (dir.path() / "nope").string();
  try {
    LoadSession(absent);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), absent + ": not a session folder (no such directory)");
  }
  try {
    LoadSession(dir.path().string());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              (dir.path() / "session.json").string() + ": file not found (every session folder needs a session.json)");
  }
}

TEST(Markers, SimpleLayoutSortedWithMissingMarks) {
  TempDir dir;
  const std::string file =
      dir.Write("m.csv", "frame,marker,x_px,y_px\r\n1,0,10.5,20\r\n0,1,30,40\r\n0,0,11,21\r\n2,1,,\r\n");
  const MarkerTable table = LoadMarkers(file);
  ASSERT_EQ(table.marks.size(), 3u);
  EXPECT_EQ(table.marker_count, 2);
  EXPECT_EQ(table.marks[0].frame, 0);
  EXPECT_EQ(table.marks[0].marker, 0);
  EXPECT_EQ(table.marks[1].marker, 1);
  EXPECT_EQ(table.marks[2].position_px, Eigen::Vector2d(10.5, 20));
  EXPECT_DOUBLE_EQ(table.marks[2].likelihood, 1.0);
}

TEST(Markers, DeepLabCutLayout) {
  TempDir dir;
  const std::string file =
      dir.Write("dlc.csv",
                "scorer,DLC_resnet50,DLC_resnet50,DLC_resnet50,DLC_resnet50,DLC_resnet50,DLC_resnet50\n"
                "bodyparts,sucker0,sucker0,sucker0,sucker1,sucker1,sucker1\n"
                "coords,x,y,likelihood,x,y,likelihood\n"
                "0,10,20,0.99,30,40,0.5\n"
                "labeled-data/arm/img0007.png,11,21,0.98,,,\n");
  const MarkerTable table = LoadMarkers(file);
  EXPECT_EQ(table.names, (std::vector<std::string>{"sucker0", "sucker1"}));
  ASSERT_EQ(table.marks.size(), 3u);
  EXPECT_EQ(table.marks[1].marker, 1);
  EXPECT_DOUBLE_EQ(table.marks[1].likelihood, 0.5);
  EXPECT_EQ(table.marks[2].frame, 7);
  EXPECT_EQ(table.marks[2].position_px, Eigen::Vector2d(11, 21));
}

TEST(Markers, MalformedFilesNameFileAndLine) {
  TempDir dir;
  auto error_of = [&](const std::string& contents) -> std::string {
    const std::string file = dir.Write("bad.csv", contents);
    try {
      LoadMarkers(file);
    } catch (const InputError& e) {
      return std::string(e.what()).substr(file.size());
    }
    return "";
  };
  EXPECT_EQ(error_of(""), ": file is empty");
  EXPECT_EQ(error_of("frame,id,x,y\n"), ":1: expected the header frame,marker,x_px,y_px (or a DeepLabCut CSV)");
  EXPECT_EQ(error_of("frame,marker,x_px,y_px\n0,0,1\n"), ":2: expected 4 fields (frame,marker,x_px,y_px), got 3");
  EXPECT_EQ(error_of("frame,marker,x_px,y_px\n0,0,1,2\n-1,0,1,2\n"),
            ":3: frame: expected an integer in [0, 100000000], got '-1'");
  EXPECT_EQ(error_of("frame,marker,x_px,y_px\n0,a,1,2\n"), ":2: marker: expected an integer id in [0, 999], got 'a'");
  EXPECT_EQ(error_of("frame,marker,x_px,y_px\n0,0,1px,2\n"), ":2: x_px: expected a number, got '1px'");
  EXPECT_EQ(error_of("frame,marker,x_px,y_px\n0,0,1,2\n0,0,3,4\n"), ": marker 0 is marked twice in frame 0");
  EXPECT_EQ(error_of("scorer,a,a\nbodyparts,s0,s0\ncoords,x,y\n0,1\n"), ":4: expected 3 fields, got 2");
  EXPECT_EQ(error_of("scorer,a,a\nbodyparts,s0,s0\ncoords,x,z\n"),
            ":3: unknown coordinate 'z' (expected x, y, likelihood)");
}

}  // namespace
}  // namespace octoarm::io
