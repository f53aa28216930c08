#include "core/io/trajectory_io.h"

#include <gtest/gtest.h>

#include <fstream>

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
