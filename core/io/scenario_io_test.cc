#include "core/io/scenario_io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <limits>

#include "core/error.h"
#include "tests/testing/input_error.h"
#include "tests/testing/temp_dir.h"

namespace octoarm::io {
namespace {

// SPEC.md's example scenario, verbatim.
constexpr char kSpecExample[] = R"({
  "schema": "octoarm.scenario/1",
  "name": "bend_formation",
  "rod":   {"length": 0.2, "base_radius": 0.01, "tip_radius": 0.001, "density": 1042,
            "youngs_modulus": 1e4, "damping": 0.01, "elements": 100},
  "fluid": {"density": 1022, "c_tan": 0.155, "c_per": 5.065},
  "control": {"mu_tilde": 30, "indicator_width": 0.004},
  "target": {"position": [0.1, 0.05], "velocity": [0.0, 0.0]},
  "initial": {"curvature": [[0.0, 0.0], [0.2, 0.0]]},
  "obstacles": [{"center": [0.06, 0.03], "radius": 0.01}],
  "time": {"duration": 3.0, "output_interval": 0.01}
})";

Scenario Parse(const std::string& text) { return ParseScenario(nlohmann::json::parse(text), JsonSource{"s.json", {}}); }

// The error text of parsing `text`, or "" when it parses.
// The output limit is 8 GiB on a machine of 16 GiB or more; below that it
// is half the memory, and the cases that quote "8 GiB" do not apply.
bool HasSixteenGib() {
  return static_cast<double>(sysconf(_SC_PHYS_PAGES)) * sysconf(_SC_PAGE_SIZE) >= 16.0 * (1 << 30);
}

std::string ErrorOf(const std::string& text) {
  return octoarm::testing::InputErrorOf([&] { Parse(text); });
}

// SPEC example with one top-level field replaced (or removed when value is empty).
std::string WithField(const std::string& key, const std::string& value) {
  nlohmann::json document = nlohmann::json::parse(kSpecExample);
  if (value.empty()) {
    document.erase(key);
  } else {
    document[key] = nlohmann::json::parse(value);
  }
  return document.dump();
}

TEST(ScenarioIo, ParsesEverySpecField) {
  const Scenario s = Parse(kSpecExample);
  EXPECT_EQ(s.name, "bend_formation");
  EXPECT_DOUBLE_EQ(s.rod.length_m, 0.2);
  EXPECT_DOUBLE_EQ(s.rod.base_radius_m, 0.01);
  EXPECT_DOUBLE_EQ(s.rod.tip_radius_m, 0.001);
  EXPECT_DOUBLE_EQ(s.rod.density_kg_per_m3, 1042);
  EXPECT_DOUBLE_EQ(s.rod.youngs_modulus_pa, 1e4);
  EXPECT_DOUBLE_EQ(s.rod.damping, 0.01);
  EXPECT_EQ(s.rod.elements, 100);
  ASSERT_TRUE(s.fluid);
  EXPECT_DOUBLE_EQ(s.fluid->density_kg_per_m3, 1022);
  EXPECT_DOUBLE_EQ(s.fluid->c_tan, 0.155);
  EXPECT_DOUBLE_EQ(s.fluid->c_per, 5.065);
  ASSERT_TRUE(s.control);
  EXPECT_DOUBLE_EQ(s.control->mu_tilde_per_m, 30);
  EXPECT_DOUBLE_EQ(s.control->indicator_width_m, 0.004);
  ASSERT_TRUE(s.target);
  EXPECT_FALSE(s.target->AtInfinity());
  EXPECT_EQ(s.target->position_m, Eigen::Vector2d(0.1, 0.05));
  EXPECT_EQ(s.target->velocity_m_per_s, Eigen::Vector2d(0, 0));
  ASSERT_EQ(s.initial.curvature.size(), 2u);
  EXPECT_EQ(s.initial.curvature[1], Eigen::Vector2d(0.2, 0.0));
  EXPECT_DOUBLE_EQ(s.initial.base_angle_rad, 0.0);
  ASSERT_EQ(s.obstacles.size(), 1u);
  EXPECT_EQ(s.obstacles[0].center_m, Eigen::Vector2d(0.06, 0.03));
  EXPECT_DOUBLE_EQ(s.obstacles[0].radius_m, 0.01);
  EXPECT_DOUBLE_EQ(s.time.duration_s, 3.0);
  EXPECT_DOUBLE_EQ(s.time.output_interval_s, 0.01);
  EXPECT_FALSE(s.time.dt_s);
}

TEST(ScenarioIo, OmittedFieldsTakeTableOneDefaults) {
  const Scenario s = Parse(R"({"schema": "octoarm.scenario/1", "target": {"position": [0.1, 0.1]}})");
  EXPECT_EQ(s.name, "s");  // the file's stem
  EXPECT_DOUBLE_EQ(s.rod.length_m, 0.2);
  EXPECT_DOUBLE_EQ(s.rod.base_radius_m, 0.01);
  EXPECT_DOUBLE_EQ(s.rod.tip_radius_m, 0.001);
  EXPECT_DOUBLE_EQ(s.rod.density_kg_per_m3, 1042);
  EXPECT_DOUBLE_EQ(s.rod.damping, 0.01);
  EXPECT_DOUBLE_EQ(s.rod.youngs_modulus_pa, 1e4);
  ASSERT_TRUE(s.fluid);
  EXPECT_DOUBLE_EQ(s.fluid->density_kg_per_m3, 1022);
  EXPECT_DOUBLE_EQ(s.fluid->c_tan, 0.155);
  EXPECT_DOUBLE_EQ(s.fluid->c_per, 5.065);
  EXPECT_TRUE(s.initial.curvature.empty());
  EXPECT_TRUE(s.obstacles.empty());
}

TEST(ScenarioIo, NullControlAndFluidMeanPassiveArmInVacuum) {
  const Scenario s = Parse(R"({"schema": "octoarm.scenario/1", "control": null, "fluid": null})");
  EXPECT_FALSE(s.control);
  EXPECT_FALSE(s.fluid);
  EXPECT_FALSE(s.target);
}

TEST(ScenarioIo, TargetAtInfinityAndExtensions) {
  const Scenario s = Parse(R"({"schema": "octoarm.scenario/1", "comment": "Sec. IV-C",
      "rod": {"damping_model": "paper"}, "target": {"at_infinity": {"slope": 0.5}},
      "initial": {"base_angle": 1.5}, "time": {"dt": 1e-4, "tolerance": 1e-7}})");
  ASSERT_TRUE(s.target->AtInfinity());
  EXPECT_DOUBLE_EQ(*s.target->at_infinity_slope, 0.5);
  EXPECT_EQ(s.rod.damping_model, DampingModel::kPaper);
  EXPECT_EQ(s.comment, "Sec. IV-C");
  EXPECT_DOUBLE_EQ(s.initial.base_angle_rad, 1.5);
  EXPECT_DOUBLE_EQ(*s.time.dt_s, 1e-4);
  EXPECT_DOUBLE_EQ(s.time.tolerance, 1e-7);
}

TEST(ScenarioIo, ResolvedJsonReadsBackToTheSameScenario) {
  const Scenario first = Parse(kSpecExample);
  const nlohmann::json resolved = ScenarioToJson(first);
  const Scenario second = ParseScenario(resolved, JsonSource{"resolved.json", {}});
  EXPECT_EQ(ScenarioToJson(second), resolved);
  EXPECT_EQ(resolved["rod"]["damping_model"], "inertia_scaled");
}

struct MalformedCase {
  const char* label;
  std::string document;
  std::string message;
};

class MalformedScenario : public ::testing::TestWithParam<MalformedCase> {};

TEST_P(MalformedScenario, FailsNamingFileAndPath) {
  if (std::string(GetParam().label).starts_with("output_beyond_memory") && !HasSixteenGib()) {
    GTEST_SKIP() << "the output limit is half of this machine's memory, not 8 GiB";
  }
  EXPECT_EQ(ErrorOf(GetParam().document), GetParam().message);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, MalformedScenario,
    ::testing::Values(
        MalformedCase{"missing_schema", WithField("schema", ""), "s.json: schema: required field is missing"},
        MalformedCase{"wrong_schema", WithField("schema", R"("octoarm.session/1")"),
                      R"(s.json: schema: expected "octoarm.scenario/1", got "octoarm.session/1")"},
        MalformedCase{"unknown_top_key", WithField("obstacle", "[]"),
                      "s.json: obstacle: unknown key (known here: schema, name, comment, rod, fluid, control, "
                      "target, initial, base_motion, obstacles, time, render)"},
        MalformedCase{"unknown_rod_key", WithField("rod", R"({"lenght": 0.2})"),
                      "s.json: rod.lenght: unknown key (known here: length, base_radius, tip_radius, density, "
                      "youngs_modulus, damping, damping_model, elements)"},
        MalformedCase{"negative_length", WithField("rod", R"({"length": -0.2})"),
                      "s.json: rod.length: must be > 0, got -0.2"},
        MalformedCase{"length_as_string", WithField("rod", R"({"length": "20 cm"})"),
                      "s.json: rod.length: expected a number, got a string"},
        MalformedCase{"fractional_elements", WithField("rod", R"({"elements": 10.5})"),
                      "s.json: rod.elements: expected an integer, got 10.5"},
        MalformedCase{"too_few_elements", WithField("rod", R"({"elements": 1})"),
                      "s.json: rod.elements: must be between 2 and 10000, got 1"},
        MalformedCase{
            "unknown_damping_model", WithField("rod", R"({"damping_model": "viscous"})"),
            R"(s.json: rod.damping_model: unknown damping model "viscous" (expected "paper" or "inertia_scaled"))"},
        MalformedCase{"negative_damping", WithField("rod", R"({"damping": -1})"),
                      "s.json: rod.damping: must be >= 0, got -1"},
        MalformedCase{"fat_rod", WithField("rod", R"({"base_radius": 0.15})"),
                      "s.json: rod.base_radius: base_radius 0.15 m is not small against the length 0.2 m: a rod "
                      "model needs a slender arm"},
        MalformedCase{"fluid_not_object", WithField("fluid", "3"), "s.json: fluid: expected an object, got a number"},
        MalformedCase{"negative_drag", WithField("fluid", R"({"c_per": -5})"),
                      "s.json: fluid.c_per: must be >= 0, got -5"},
        MalformedCase{"zero_indicator_width", WithField("control", R"({"indicator_width": 0})"),
                      "s.json: control.indicator_width: must be > 0, got 0"},
        MalformedCase{"control_without_target", WithField("target", ""),
                      "s.json: target: required field is missing (the control law needs a target)"},
        MalformedCase{"target_three_numbers", WithField("target", R"({"position": [0.1, 0.05, 0]})"),
                      "s.json: target.position: expected an array of two numbers [x, y], got an array of 3"},
        MalformedCase{"target_both_kinds",
                      WithField("target", R"({"position": [0.1, 0], "at_infinity": {"slope": 1}})"),
                      "s.json: target: give either position or at_infinity, not both"},
        MalformedCase{"target_neither", WithField("target", "{}"), "s.json: target: needs position or at_infinity"},
        MalformedCase{"infinity_without_slope", WithField("target", R"({"at_infinity": {}})"),
                      "s.json: target.at_infinity.slope: required field is missing"},
        MalformedCase{"curvature_not_pairs", WithField("initial", R"({"curvature": [[0.0, 1.0], [0.1]]})"),
                      "s.json: initial.curvature[1]: expected a pair [s, kappa]"},
        MalformedCase{"curvature_beyond_length", WithField("initial", R"({"curvature": [[0.0, 1.0], [0.3, 0]]})"),
                      "s.json: initial.curvature[1][0]: arc length must lie in [0, 0.2], got 0.3"},
        MalformedCase{"curvature_decreasing_s", WithField("initial", R"({"curvature": [[0.1, 1.0], [0.05, 0]]})"),
                      "s.json: initial.curvature[1][0]: arc lengths must increase, got 0.05 after 0.1"},
        MalformedCase{"obstacle_without_radius", WithField("obstacles", R"([{"center": [0.1, 0.1]}])"),
                      "s.json: obstacles[0].radius: required field is missing"},
        MalformedCase{"obstacle_negative_radius",
                      WithField("obstacles", R"([{"center": [0.1, 0.1], "radius": -0.01}])"),
                      "s.json: obstacles[0].radius: must be > 0, got -0.01"},
        MalformedCase{"obstacle_on_base", WithField("obstacles", R"([{"center": [0.005, 0], "radius": 0.01}])"),
                      "s.json: obstacles[0]: the obstacle covers the arm's base at the origin"},
        MalformedCase{"target_inside_obstacle", WithField("obstacles", R"([{"center": [0.1, 0.05], "radius": 0.02}])"),
                      "s.json: target.position: the target lies inside obstacles[0]"},
        MalformedCase{"zero_duration", WithField("time", R"({"duration": 0})"),
                      "s.json: time.duration: must be > 0, got 0"},
        MalformedCase{"output_interval_too_long", WithField("time", R"({"duration": 1, "output_interval": 2})"),
                      "s.json: time.output_interval: must not exceed time.duration 1, got 2"},
        MalformedCase{"negative_dt", WithField("time", R"({"dt": -1e-3})"), "s.json: time.dt: must be > 0, got -0.001"},
        // 1e9 s at 0.01 s: 1e11 frames of 101 nodes, about 3e6 GiB (a bad_alloc if it were tried).
        MalformedCase{"output_beyond_memory", WithField("time", R"({"duration": 1e9})"),
                      "s.json: time.duration: 100000000001 output frames of 101 nodes need about 3010035 GiB, more "
                      "than the 8 GiB allowed: raise time.output_interval or shorten time.duration"},
        MalformedCase{"output_beyond_memory_at_the_interval",
                      WithField("time", R"({"duration": 3600, "output_interval": 1e-6})"),
                      "s.json: time.output_interval: 3600000001 output frames of 101 nodes need about 108361 GiB, "
                      "more than the 8 GiB allowed: raise time.output_interval or shorten time.duration"},
        MalformedCase{"base_motion_not_object", WithField("base_motion", "[]"),
                      "s.json: base_motion: expected an object, got an array"},
        MalformedCase{"base_motion_unknown_key", WithField("base_motion", R"({"angles": [[0, 0]]})"),
                      "s.json: base_motion.angles: unknown key (known here: angle, position)"},
        MalformedCase{"base_angle_not_array", WithField("base_motion", R"({"angle": 0.1})"),
                      "s.json: base_motion.angle: expected an array, got a number"},
        MalformedCase{"base_angle_empty", WithField("base_motion", R"({"angle": []})"),
                      "s.json: base_motion.angle: expected at least one entry [t, angle], got an empty array"},
        MalformedCase{"base_angle_entry_not_array", WithField("base_motion", R"({"angle": [[0, 0], 1]})"),
                      "s.json: base_motion.angle[1]: expected an array, got a number"},
        MalformedCase{"base_angle_arity", WithField("base_motion", R"({"angle": [[0, 0], [1, 0.1, 0]]})"),
                      "s.json: base_motion.angle[1]: expected [t, angle], got an array of 3"},
        MalformedCase{"base_position_arity", WithField("base_motion", R"({"position": [[0, 0, 0], [1, 0.1]]})"),
                      "s.json: base_motion.position[1]: expected [t, x, y], got an array of 2"},
        MalformedCase{"base_angle_negative_time", WithField("base_motion", R"({"angle": [[-0.5, 0], [1, 0.1]]})"),
                      "s.json: base_motion.angle[0]: time must be >= 0, got -0.5"},
        MalformedCase{"base_position_negative_time",
                      WithField("base_motion", R"({"position": [[-1, 0, 0], [1, 0.1, 0]]})"),
                      "s.json: base_motion.position[0]: time must be >= 0, got -1"},
        MalformedCase{"base_angle_time_repeated",
                      WithField("base_motion", R"({"angle": [[0, 0], [0.5, 0.1], [0.5, 0.2]]})"),
                      "s.json: base_motion.angle[2]: time must be > 0.5, the time of entry 1, got 0.5"},
        MalformedCase{"base_position_time_decreasing",
                      WithField("base_motion", R"({"position": [[0, 0, 0], [1, 0.1, 0], [0.8, 0, 0]]})"),
                      "s.json: base_motion.position[2]: time must be > 1, the time of entry 1, got 0.8"},
        MalformedCase{"base_position_not_a_number",
                      WithField("base_motion", R"({"position": [[0, 0, 0], [1, "x", 0]]})"),
                      "s.json: base_motion.position[1][1]: expected a number, got a string"},
        MalformedCase{"base_angle_off_initial", WithField("base_motion", R"({"angle": [[0, 0.1], [1, 0.3]]})"),
                      "s.json: base_motion.angle: must start at initial.base_angle (0), got 0.1 at t = 0"},
        MalformedCase{"base_angle_held_off_initial", WithField("base_motion", R"({"angle": [[0.5, 0.2], [1, 0.3]]})"),
                      "s.json: base_motion.angle: must start at initial.base_angle (0), got 0.2 at t = 0"},
        MalformedCase{"base_position_off_origin",
                      WithField("base_motion", R"({"position": [[0, 0.01, 0], [1, 0.02, 0]]})"),
                      "s.json: base_motion.position: must start at [0, 0], the lab origin being the base at t = 0, "
                      "got [0.01, 0] at t = 0"},
        MalformedCase{"root_not_object", "[1, 2]", "s.json: expected an object, got an array"}),
    [](const ::testing::TestParamInfo<MalformedCase>& info) { return std::string(info.param.label); });

TEST(ScenarioIo, BaseMotionIsOptionalAndReadAsGiven) {
  EXPECT_FALSE(Parse(kSpecExample).base_motion);
  EXPECT_FALSE(Parse(WithField("base_motion", "null")).base_motion);
  const Scenario empty = Parse(WithField("base_motion", "{}"));
  ASSERT_TRUE(empty.base_motion);
  EXPECT_TRUE(empty.base_motion->angle.empty());
  EXPECT_TRUE(empty.base_motion->position.empty());

  nlohmann::json document = nlohmann::json::parse(kSpecExample);
  document["initial"]["base_angle"] = 0.3;
  document["base_motion"] = nlohmann::json::parse(R"({"angle": [[0, 0.3], [1, 0.5], [2.5, 0.5]],
                                                       "position": [[0.5, 0, 0], [1.5, 0.02, -0.01]]})");
  const Scenario s = ParseScenario(document, JsonSource{"s.json", {}});
  ASSERT_TRUE(s.base_motion);
  ASSERT_EQ(s.base_motion->angle.size(), 3u);
  EXPECT_EQ(s.base_motion->angle[1], Eigen::Vector2d(1, 0.5));
  ASSERT_EQ(s.base_motion->position.size(), 2u);
  EXPECT_EQ(s.base_motion->position[1], Eigen::Vector3d(1.5, 0.02, -0.01));
  // Written back in the file layout, and read back to the same scenario.
  const nlohmann::json resolved = ScenarioToJson(s);
  EXPECT_EQ(resolved["base_motion"], document["base_motion"]);
  EXPECT_EQ(ScenarioToJson(ParseScenario(resolved, JsonSource{"resolved.json", {}})), resolved);
  // Without base_motion the resolved scenario has no such field.
  EXPECT_FALSE(ScenarioToJson(Parse(kSpecExample)).contains("base_motion"));
}

// JSON text has no NaN or infinity (nlohmann refuses 1e999); an in-memory
// document can hold them.
TEST(ScenarioIo, BaseMotionNumbersMustBeFinite) {
  nlohmann::json document = nlohmann::json::parse(kSpecExample);
  document["base_motion"]["angle"] = {{0.0, 0.0}, {1.0, std::numeric_limits<double>::infinity()}};
  EXPECT_EQ(octoarm::testing::InputErrorOf([&] {
              ParseScenario(document, JsonSource{"s.json", {}});
            }),
            "s.json: base_motion.angle[1][1]: expected a finite number");
  document["base_motion"].erase("angle");
  document["base_motion"]["position"] = {{0.0, 0.0, 0.0}, {std::nan(""), 0.1, 0.0}};
  EXPECT_EQ(octoarm::testing::InputErrorOf([&] {
              ParseScenario(document, JsonSource{"s.json", {}});
            }),
            "s.json: base_motion.position[1][0]: expected a finite number");
}

TEST(BaseMotion, TablesArePiecewiseLinearAndHeldBeyondEnds) {
  BaseMotion motion;
  motion.angle = {{0.0, 0.0}, {1.0, 0.4}, {3.0, 0.0}};
  motion.position = {{0.5, 0.0, 0.0}, {1.5, 0.1, -0.2}};
  EXPECT_DOUBLE_EQ(motion.AngleAt(-1.0), 0.0);
  EXPECT_DOUBLE_EQ(motion.AngleAt(0.25), 0.1);
  EXPECT_EQ(motion.AngleAt(1.0), 0.4);  // an entry's value exactly at its time.
  EXPECT_DOUBLE_EQ(motion.AngleAt(2.0), 0.2);
  EXPECT_DOUBLE_EQ(motion.AngleAt(9.0), 0.0);
  EXPECT_EQ(motion.PositionAt(0.0), Eigen::Vector2d(0, 0));
  EXPECT_TRUE(motion.PositionAt(1.0).isApprox(Eigen::Vector2d(0.05, -0.1)));
  EXPECT_EQ(motion.PositionAt(1.5), Eigen::Vector2d(0.1, -0.2));
  EXPECT_EQ(motion.PositionAt(7.0), Eigen::Vector2d(0.1, -0.2));
  // Slopes: the segment beginning at t, or with kBefore the one ending there; 0 outside the table.
  EXPECT_DOUBLE_EQ(motion.AngularVelocityAt(0.0), 0.4);
  EXPECT_DOUBLE_EQ(motion.AngularVelocityAt(1.0), -0.2);
  EXPECT_DOUBLE_EQ(motion.AngularVelocityAt(1.0, BaseMotion::Side::kBefore), 0.4);
  EXPECT_DOUBLE_EQ(motion.AngularVelocityAt(0.0, BaseMotion::Side::kBefore), 0.0);
  EXPECT_DOUBLE_EQ(motion.AngularVelocityAt(3.0), 0.0);
  EXPECT_DOUBLE_EQ(motion.AngularVelocityAt(3.0, BaseMotion::Side::kBefore), -0.2);
  EXPECT_EQ(motion.VelocityAt(0.2), Eigen::Vector2d(0, 0));
  EXPECT_TRUE(motion.VelocityAt(0.5).isApprox(Eigen::Vector2d(0.1, -0.2)));
  EXPECT_EQ(motion.VelocityAt(1.5), Eigen::Vector2d(0, 0));
  EXPECT_EQ(motion.Breakpoints(), (std::vector<double>{0.0, 0.5, 1.0, 1.5, 3.0}));
  // Empty tables prescribe nothing.
  const BaseMotion none;
  EXPECT_EQ(none.AngleAt(1.0), 0.0);
  EXPECT_EQ(none.PositionAt(1.0), Eigen::Vector2d(0, 0));
  EXPECT_EQ(none.VelocityAt(1.0), Eigen::Vector2d(0, 0));
  EXPECT_TRUE(none.Breakpoints().empty());
}

TEST(ScenarioIo, FileErrorsNameTheFile) {
  octoarm::testing::TempDir dir;
  const std::string missing = (dir.path() / "absent.json").string();
  EXPECT_THROW(
      {
        try {
          LoadScenario(missing);
        } catch (const InputError& e) {
          EXPECT_EQ(std::string(e.what()), missing + ": file not found");
          throw;
        }
      },
      InputError);
  const std::string empty = dir.Write("empty.json", "  \n");
  try {
    LoadScenario(empty);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), empty + ": file is empty");
  }
  const std::string broken = dir.Write("broken.json", "{\"schema\": \"octoarm.scenario/1\",\n \"rod\": {]\n}");
  try {
    LoadScenario(broken);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              broken +
                  ": not valid JSON: parse error at line 2, column 10: syntax error while parsing object key - "
                  "unexpected ']'; expected string literal");
  }
}

TEST(ScenarioIo, OverridesReplaceFieldsAndAreValidated) {
  octoarm::testing::TempDir dir;
  const std::string file = dir.Write("case.json", kSpecExample);
  const Scenario s = LoadScenario(file, {ParseOverride("control.mu_tilde=40"),
                                         ParseOverride("target.position=[0.1,0.08]"), ParseOverride("obstacles=[]"),
                                         ParseOverride("rod.damping_model=paper"), ParseOverride("name=\"renamed\"")});
  EXPECT_DOUBLE_EQ(s.control->mu_tilde_per_m, 40);
  EXPECT_EQ(s.target->position_m, Eigen::Vector2d(0.1, 0.08));
  EXPECT_TRUE(s.obstacles.empty());
  EXPECT_EQ(s.rod.damping_model, DampingModel::kPaper);
  EXPECT_EQ(s.name, "renamed");

  const Scenario indexed =
      LoadScenario(file, {ParseOverride("obstacles[0].radius=0.02"), ParseOverride("initial.curvature.1.1=5")});
  EXPECT_DOUBLE_EQ(indexed.obstacles[0].radius_m, 0.02);
  EXPECT_DOUBLE_EQ(indexed.initial.curvature[1].y(), 5);

  const Scenario passive = LoadScenario(file, {ParseOverride("control=null")});
  EXPECT_FALSE(passive.control);

  const Scenario driven = LoadScenario(file, {ParseOverride("base_motion.angle=[[0,0],[1,0.4]]")});
  ASSERT_TRUE(driven.base_motion);
  ASSERT_EQ(driven.base_motion->angle.size(), 2u);
  EXPECT_EQ(driven.base_motion->angle[1], Eigen::Vector2d(1, 0.4));
  EXPECT_TRUE(driven.base_motion->position.empty());
  const Scenario moved =
      LoadScenario(file, {ParseOverride("base_motion.position=[[0,0,0],[2,0.1,0.1]]"),
                          ParseOverride("base_motion.angle=[[0,0.2]]"), ParseOverride("initial.base_angle=0.2")});
  EXPECT_EQ(moved.base_motion->position[1], Eigen::Vector3d(2, 0.1, 0.1));
  EXPECT_EQ(moved.base_motion->angle[0], Eigen::Vector2d(0, 0.2));
}

TEST(ScenarioIo, OverrideErrorsNameTheOption) {
  octoarm::testing::TempDir dir;
  const std::string file = dir.Write("case.json", kSpecExample);
  auto error_of = [&](const std::string& option) -> std::string {
    try {
      LoadScenario(file, {ParseOverride(option)});
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(error_of("rod.length=-1"), "--set rod.length: must be > 0, got -1");
  EXPECT_EQ(error_of("rod.lenght=0.3"),
            "--set rod.lenght: unknown key (known here: length, base_radius, tip_radius, density, youngs_modulus, "
            "damping, damping_model, elements)");
  EXPECT_EQ(error_of("target=5"), "--set target: expected an object, got a number");
  EXPECT_EQ(error_of("obstacles[3].radius=1"), "--set obstacles[3].radius: obstacles has no element 3");
  EXPECT_EQ(error_of("rod.length"), "--set rod.length: expected key.path=value");
  EXPECT_EQ(error_of("name.first=1"), "--set name.first: name is not an object");
  EXPECT_EQ(error_of("base_motion.angle=[[0,0],[0,1]]"),
            "--set base_motion.angle[1]: time must be > 0, the time of entry 0, got 0");
  EXPECT_EQ(error_of("base_motion.angle=[[0,0.1]]"),
            "--set base_motion.angle: must start at initial.base_angle (0), got 0.1 at t = 0");
}

TEST(InitialState, CurvatureIsPiecewiseLinearAndHeldBeyondEnds) {
  InitialState initial;
  initial.curvature = {{0.05, 10.0}, {0.1, 30.0}, {0.15, 0.0}};
  EXPECT_DOUBLE_EQ(initial.CurvatureAt(0.0), 10.0);
  EXPECT_DOUBLE_EQ(initial.CurvatureAt(0.075), 20.0);
  EXPECT_DOUBLE_EQ(initial.CurvatureAt(0.125), 15.0);
  EXPECT_DOUBLE_EQ(initial.CurvatureAt(0.2), 0.0);
}

TEST(RodParameters, TaperAndSectionFollowSectionV) {
  const RodParameters rod;
  EXPECT_DOUBLE_EQ(rod.RadiusAt(0.1), 0.0055);
  // I = A^2 / (4 pi) = pi r^4 / 4, EI at the base 7.85e-5 N m^2 (literature.md Sec. 6).
  EXPECT_NEAR(rod.BendingStiffnessAt(0.0), 1e4 * 3.14159265358979 * 1e-8 / 4, 1e-15);
  EXPECT_NEAR(rod.BendingStiffnessAt(0.0), 7.854e-5, 1e-8);
}

}  // namespace
}  // namespace octoarm::io
