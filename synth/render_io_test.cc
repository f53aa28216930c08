#include "synth/render_io.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "tests/testing/input_error.h"

namespace octoarm::synth {
namespace {

RenderParameters Parse(const std::string& text, double arm_length_m = 0.2, double base_radius_m = 0.01) {
  const nlohmann::json document = nlohmann::json::parse(text);
  const io::JsonSource source{"s.json", {}};
  return ParseRender(JsonObject(io::JsonValue(document, source, "render")), arm_length_m, base_radius_m);
}

// The error text of parsing `text`, or "" when it parses.
std::string ErrorOf(const std::string& text, double base_radius_m = 0.01) {
  return octoarm::testing::InputErrorOf([&] { Parse(text, 0.2, base_radius_m); });
}

TEST(RenderIo, EmptySectionGivesTheDefaults) {
  const RenderParameters p = Parse("{}");
  EXPECT_EQ(p.width_px, 640);
  EXPECT_EQ(p.height_px, 480);
  EXPECT_EQ(p.fps, 30);
  EXPECT_FALSE(p.meters_per_pixel);  // chosen from the motion.
  EXPECT_FALSE(p.base_px);
  EXPECT_FALSE(p.obstacles_above_arm);
  EXPECT_EQ(p.format, "mp4");
  EXPECT_EQ(p.supersample, 4);
  EXPECT_EQ(p.motion_blur_samples, 1);
  EXPECT_FALSE(p.distractor);
  EXPECT_TRUE(p.marks.arclengths_m.empty());
  EXPECT_EQ(p.marks.layout, "simple");
  EXPECT_EQ(p.base_end, "cut");
  EXPECT_EQ(p.body_radii_m, Eigen::Vector2d(0.02, 0.014));
  EXPECT_FALSE(p.body_offset_m);
  EXPECT_EQ(p.BodyOffset(), Eigen::Vector2d(-0.02, 0));  // the base at the end of the major axis.
}

TEST(RenderIo, ParsesTheBaseEnd) {
  for (const char* end : {"cut", "round", "body", "edge"}) {
    EXPECT_EQ(Parse(std::string(R"({"base_end": ")") + end + "\"}").base_end, end);
  }
  // Without an offset, the mantle's centre follows its radii: one semi-axis behind the base.
  const RenderParameters wide = Parse(R"({"base_end": "body", "body_radii_m": [0.03, 0.02]})");
  EXPECT_EQ(wide.body_radii_m, Eigen::Vector2d(0.03, 0.02));
  EXPECT_FALSE(wide.body_offset_m);
  EXPECT_EQ(wide.BodyOffset(), Eigen::Vector2d(-0.03, 0));
  const RenderParameters offset = Parse(R"({"base_end": "body", "body_offset_m": [-0.01, 0.004]})");
  EXPECT_EQ(offset.body_offset_m, Eigen::Vector2d(-0.01, 0.004));
  EXPECT_EQ(offset.BodyOffset(), Eigen::Vector2d(-0.01, 0.004));
}

TEST(RenderIo, ParsesEveryField) {
  const RenderParameters p = Parse(R"({
    "width": 320, "height": 240, "fps": 25, "meters_per_pixel": 0.001,
    "base_px": [10, 200], "base_direction_px": [0, -2], "seed": 7, "format": "png",
    "supersample": 3, "textured_background": false, "stones": 2, "skin_texture": false,
    "suckers": 12, "sensor_noise": 1.5, "flicker_amplitude": 0.05, "flicker_frequency": 0.5,
    "motion_blur_samples": 4, "motion_blur_exposure": 0.8, "distractor": true,
    "distractor_radius_px": 7, "distractor_clearance_px": 12, "write_background": false, "obstacles_above_arm": true,
    "marks": {"arclengths": [0.01, 0.05, 0.2], "noise_px": 2, "drop_probability": 0.2,
              "layout": "deeplabcut"}})");
  EXPECT_EQ(p.width_px, 320);
  EXPECT_EQ(p.height_px, 240);
  EXPECT_EQ(p.fps, 25);
  EXPECT_EQ(p.meters_per_pixel, 0.001);
  EXPECT_EQ(p.base_px, Eigen::Vector2d(10, 200));
  EXPECT_TRUE(p.obstacles_above_arm);
  EXPECT_EQ(p.base_direction_px, Eigen::Vector2d(0, -2));
  EXPECT_EQ(p.seed, 7u);
  EXPECT_EQ(p.format, "png");
  EXPECT_EQ(p.supersample, 3);
  EXPECT_FALSE(p.textured_background);
  EXPECT_EQ(p.stones, 2);
  EXPECT_FALSE(p.skin_texture);
  EXPECT_EQ(p.suckers, 12);
  EXPECT_EQ(p.sensor_noise_sigma, 1.5);
  EXPECT_EQ(p.flicker_amplitude, 0.05);
  EXPECT_EQ(p.flicker_frequency_hz, 0.5);
  EXPECT_EQ(p.motion_blur_samples, 4);
  EXPECT_EQ(p.motion_blur_exposure, 0.8);
  EXPECT_TRUE(p.distractor);
  EXPECT_EQ(p.distractor_radius_px, 7);
  EXPECT_EQ(p.distractor_clearance_px, 12);
  EXPECT_FALSE(p.write_background);
  EXPECT_EQ(p.marks.arclengths_m, (std::vector<double>{0.01, 0.05, 0.2}));
  EXPECT_EQ(p.marks.noise_px, 2);
  EXPECT_EQ(p.marks.drop_probability, 0.2);
  EXPECT_EQ(p.marks.layout, "deeplabcut");
}

TEST(RenderIo, RoundTripsThroughJson) {
  RenderParameters p;
  p.width_px = 100;
  p.fps = 12.5;
  p.seed = 99;
  p.format = "png";
  p.motion_blur_exposure = 0.25;
  p.distractor_radius_px = 4;
  p.marks.arclengths_m = {0.03, 0.07};
  p.marks.layout = "deeplabcut";
  const RenderParameters q = Parse(RenderToJson(p).dump());
  EXPECT_EQ(RenderToJson(q), RenderToJson(p));
}

TEST(RenderIo, RoundTripsTheBaseEnd) {
  RenderParameters p;
  p.base_end = "body";
  p.body_radii_m = {0.025, 0.015};
  p.body_offset_m = Eigen::Vector2d(-0.02, 0.003);
  const nlohmann::json echo = RenderToJson(p);
  EXPECT_EQ(echo["base_end"], "body");
  EXPECT_EQ(echo["body_radii_m"], nlohmann::json::parse("[0.025, 0.015]"));
  EXPECT_EQ(echo["body_offset_m"], nlohmann::json::parse("[-0.02, 0.003]"));
  const RenderParameters q = Parse(echo.dump());
  EXPECT_EQ(q.base_end, "body");
  EXPECT_EQ(q.body_radii_m, p.body_radii_m);
  EXPECT_EQ(q.body_offset_m, p.body_offset_m);
  EXPECT_EQ(RenderToJson(q), echo);
  // An unset offset stays unset, so it keeps following the radii when read back.
  p.body_offset_m.reset();
  EXPECT_FALSE(RenderToJson(p).contains("body_offset_m"));
  EXPECT_FALSE(Parse(RenderToJson(p).dump()).body_offset_m);
  p.base_end = "edge";
  EXPECT_EQ(Parse(RenderToJson(p).dump()).base_end, "edge");
}

TEST(RenderIo, TheEchoKeepsAnUnsetCameraUnset) {
  const nlohmann::json chosen = RenderToJson(Parse("{}"));
  EXPECT_FALSE(chosen.contains("meters_per_pixel"));
  EXPECT_FALSE(chosen.contains("base_px"));
  EXPECT_FALSE(chosen.contains("obstacles_above_arm"));  // false, the default.
  for (const char* key : {"base_end", "body_radii_m", "body_offset_m"}) {
    EXPECT_FALSE(chosen.contains(key)) << key;  // their defaults: left out.
  }
  EXPECT_EQ(RenderToJson(Parse(chosen.dump())), chosen);
  const std::string given = R"({"meters_per_pixel": 0.0005, "base_px": [80, 300], "obstacles_above_arm": true})";
  const nlohmann::json echo = RenderToJson(Parse(given));
  EXPECT_EQ(echo["meters_per_pixel"], 0.0005);
  EXPECT_EQ(echo["base_px"], nlohmann::json::parse("[80.0, 300.0]"));
  EXPECT_EQ(echo["obstacles_above_arm"], true);
  EXPECT_EQ(RenderToJson(Parse(echo.dump())), echo);
}

TEST(RenderIo, ErrorsNameTheField) {
  EXPECT_EQ(ErrorOf(R"({"obstacles_above_arm": 1})"),
            "s.json: render.obstacles_above_arm: expected true or false, got a number");
  EXPECT_NE(ErrorOf(R"({"meters_per_pixel": 0})").find("render.meters_per_pixel: must be > 0"), std::string::npos);
  EXPECT_EQ(ErrorOf(R"({"fps": -1})"), "s.json: render.fps: must be > 0, got -1");
  EXPECT_EQ(ErrorOf(R"({"width": 0})"), "s.json: render.width: must be > 0, got 0");
  EXPECT_NE(ErrorOf(R"({"format": "avi"})").find("render.format: expected \"mp4\" or \"png\""), std::string::npos);
  EXPECT_NE(ErrorOf(R"({"supersample": 32})").find("render.supersample: must lie in [1, 16]"), std::string::npos);
  EXPECT_NE(ErrorOf(R"({"motion_blur_exposure": 1.5})").find("render.motion_blur_exposure: must lie in [0, 1]"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"distractor_radius_px": 0})").find("render.distractor_radius_px: must be > 0"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"base_direction_px": [0, 0]})").find("render.base_direction_px: must not be the zero vector"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"colour": 3})").find("render.colour: unknown key"), std::string::npos);
  EXPECT_NE(ErrorOf(R"({"marks": {"drop_probability": 1}})").find("render.marks.drop_probability: must lie in [0, 1)"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"marks": {"arclengths": [0.1, 0.05]}})")
                .find("render.marks.arclengths[1]: arc lengths must increase"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"marks": {"arclengths": [0.3]}})")
                .find("render.marks.arclengths[0]: must lie in [0, rod.length = 0.2]"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"marks": {"layout": "sleap"}})").find("render.marks.layout"), std::string::npos);
}

TEST(RenderIo, BaseEndErrorsNameTheField) {
  EXPECT_EQ(ErrorOf(R"({"base_end": "flat"})"),
            "s.json: render.base_end: expected \"cut\", \"round\", \"body\" or \"edge\", got \"flat\"");
  EXPECT_EQ(ErrorOf(R"({"base_end": 1})"),
            "s.json: render.base_end: expected \"cut\", \"round\", \"body\" or \"edge\", got a number");
  // The mantle must be wider than the arm (rod.base_radius 0.01 here) and have a length.
  EXPECT_EQ(ErrorOf(R"({"base_end": "body", "body_radii_m": [0.02, 0.008]})"),
            "s.json: render.body_radii_m: must be [a > 0, b > rod.base_radius = 0.01] (the mantle wider than the arm), "
            "got [0.02, 0.008]");
  EXPECT_NE(ErrorOf(R"({"base_end": "body", "body_radii_m": [0, 0.02]})").find("render.body_radii_m: must be [a > 0"),
            std::string::npos);
  // Checked whenever given, and the default when "body" uses it.
  EXPECT_NE(ErrorOf(R"({"body_radii_m": [-0.01, 0.02]})").find("render.body_radii_m"), std::string::npos);
  EXPECT_EQ(ErrorOf(R"({"base_end": "body"})", 0.015),
            "s.json: render.body_radii_m: must be [a > 0, b > rod.base_radius = 0.015] (the mantle wider than the "
            "arm), got [0.02, 0.014] (the default)");
  EXPECT_EQ(ErrorOf(R"({"base_end": "round"})", 0.015), "");  // the radii are not used.
  EXPECT_NE(ErrorOf(R"({"body_offset_m": [1]})").find("render.body_offset_m: expected an array of two numbers"),
            std::string::npos);
}

TEST(RenderIo, TheScenarioSectionChecksTheMantleAgainstItsRod) {
  io::ScenarioDocument scenario;
  scenario.source = {"s.json", {}};
  scenario.document = nlohmann::json::parse(R"({"rod": {"base_radius": 0.016}, "render": {"base_end": "body"}})");
  EXPECT_NE(octoarm::testing::InputErrorOf([&] {
              ParseRenderSection(scenario, 0.2);
            }).find("render.body_radii_m: must be [a > 0, b > rod.base_radius = 0.016]"),
            std::string::npos);
  scenario.document["render"]["body_radii_m"] = {0.03, 0.02};
  EXPECT_EQ(ParseRenderSection(scenario, 0.2)->body_radii_m, Eigen::Vector2d(0.03, 0.02));
  scenario.document.erase("rod");  // the default rod: r(0) = 0.01 m.
  scenario.document["render"].erase("body_radii_m");
  EXPECT_EQ(ParseRenderSection(scenario, 0.2)->base_end, "body");
}

TEST(RenderIo, DefaultMarkersEndHalfASpacingBeforeTheTip) {
  MarkingParameters marks;
  const std::vector<double> s = marks.ArcLengths(0.2);
  ASSERT_EQ(s.size(), 9u);
  EXPECT_DOUBLE_EQ(s.front(), 0.02);
  EXPECT_DOUBLE_EQ(s.back(), 0.18);
  marks.arclengths_m = {0.05};
  EXPECT_EQ(marks.ArcLengths(0.2), std::vector<double>{0.05});
}

}  // namespace
}  // namespace octoarm::synth
