#pragma once
// Regression figures: a sample's key figures against the truth, held to the
// values committed in tests/golden/<name>.json, so that a change that makes
// the pipeline worse fails even while it stays inside a test's absolute
// bounds. Each figure has a direction (lower or higher is better) and a
// tolerance in its own units; only a change for the worse beyond the
// tolerance fails. `scripts/refresh-golden` reruns the tests with
// OCTOARM_REFRESH_GOLDEN=1, which rewrites the values (keeping each file's
// tolerances) and prints old and new side by side.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace octoarm::testing {

struct GoldenFigure {
  std::string name;
  double value = 0;
  bool lower_is_better = true;
  // Used when the golden file has no tolerance for the figure yet.
  double default_tolerance = 0;
};

inline std::string FormatG(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

inline std::filesystem::path GoldenPath(const std::string& name) {
  return std::filesystem::path("tests/golden") / (name + ".json");
}

inline void CheckGolden(const std::string& name, const std::vector<GoldenFigure>& figures) {
  const std::filesystem::path path = GoldenPath(name);
  nlohmann::json golden = nlohmann::json::object();
  if (std::ifstream in(path); in) golden = nlohmann::json::parse(in);
  nlohmann::json& stored = golden["figures"];
  if (std::getenv("OCTOARM_REFRESH_GOLDEN") != nullptr) {
    std::printf("golden %-22s %-28s %14s %14s %12s\n", name.c_str(), "figure", "old", "new", "tolerance");
    nlohmann::json refreshed = nlohmann::json::object();
    for (const GoldenFigure& f : figures) {
      const nlohmann::json& old = stored.is_object() && stored.contains(f.name) ? stored[f.name] : nlohmann::json();
      const double tolerance = old.is_object() ? old.value("tolerance", f.default_tolerance) : f.default_tolerance;
      const std::string before = old.is_object() ? FormatG(old.value("value", 0.0)) : "-";
      std::printf("golden %-22s %-28s %14s %14.6g %12.3g\n", name.c_str(), f.name.c_str(), before.c_str(), f.value,
                  tolerance);
      refreshed[f.name] = {
          {"value", f.value}, {"tolerance", tolerance}, {"better", f.lower_is_better ? "lower" : "higher"}};
    }
    golden["figures"] = refreshed;
    golden["session"] = name;
    golden["refresh"] = "scripts/refresh-golden";
    std::filesystem::create_directories(path.parent_path());
    std::ofstream(path) << golden.dump(2) << "\n";
    return;
  }
  ASSERT_TRUE(stored.is_object()) << path << " is missing: run scripts/refresh-golden and commit it";
  for (const GoldenFigure& f : figures) {
    if (!stored.contains(f.name)) {
      ADD_FAILURE() << path << ": no figure " << f.name << " (run scripts/refresh-golden)";
      continue;
    }
    const double value = stored[f.name].at("value").get<double>();
    const double tolerance = stored[f.name].at("tolerance").get<double>();
    const double worse_by = f.lower_is_better ? f.value - value : value - f.value;
    EXPECT_LE(worse_by, tolerance) << name << ": " << f.name << " is " << f.value << ", worse than the golden " << value
                                   << " by more than " << tolerance << " (" << path.string() << ")";
    if (std::isnan(f.value)) ADD_FAILURE() << name << ": " << f.name << " is NaN";
  }
}

}  // namespace octoarm::testing
