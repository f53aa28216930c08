// `octoarm reproduce`: one page with every simulated figure of the paper,
// each panel's files beside it, and the numbers the docs quote.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <regex>

#include "tests/testing/run_command.h"
#include "tests/testing/temp_dir.h"

namespace octoarm {
namespace {

using testing::RunShell;

const std::string kOctoarm = OCTOARM_BINARY;

std::string Read(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

nlohmann::json ReadJson(const std::filesystem::path& path) { return nlohmann::json::parse(Read(path)); }

TEST(Reproduce, OnePageWithEveryFigureAndItsFiles) {
  testing::TempDir dir;
  const std::filesystem::path out = dir.path() / "paper";
  const auto run = RunShell(kOctoarm + " reproduce --quiet --out " + out.string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_EQ(run.output, (out / "reproduce.html").string() + "\n");
  const std::string html = Read(out / "reproduce.html");
  for (const char* heading : {"Fig. 3: reaching a static target", "Fig. 4: a moving target",
                              "Fig. 5c: the simulated bend-speed profile", "Sec. IV-C: a target at infinity",
                              "Proposition 1: equilibria over the gain", "Linear stability: where Prop. 2 fails"}) {
    EXPECT_NE(html.find(std::string("<h2>") + heading + "</h2>"), std::string::npos) << heading;
  }
  // Offline: no URL, the plotting library inlined; every link is a file written beside the page.
  EXPECT_EQ(html.find("://"), std::string::npos);
  EXPECT_EQ(html.find("<script src"), std::string::npos);
  // The page's own markup: the inlined scripts and the plots' specs left out.
  std::string markup;
  for (std::size_t at = 0; at < html.size();) {
    const std::size_t script = html.find("<script", at);
    markup += html.substr(at, script - at);
    if (script == std::string::npos) break;
    const std::size_t end = html.find("</script>", script);
    if (end == std::string::npos) break;
    at = end + std::string("</script>").size();
  }
  const std::regex href("href=\"([^\"]+)\"");
  int links = 0;
  for (auto it = std::sregex_iterator(markup.begin(), markup.end(), href); it != std::sregex_iterator();
       ++it, ++links) {
    EXPECT_TRUE(std::filesystem::exists(out / (*it)[1].str())) << (*it)[1].str();
  }
  EXPECT_GE(links, 20);
  // Arm figures are drawn as SVG, plots are Vega-Lite containers.
  int figures = 0;
  for (const char* tag : {"<svg", "<div class=\"vl\""}) {
    for (std::size_t at = markup.find(tag); at != std::string::npos; at = markup.find(tag, at + 1)) ++figures;
  }
  EXPECT_EQ(figures, 18);

  // The compiled-in scenarios are the repository's.
  for (const char* name :
       {"bend_formation", "bend_propagation", "obstacle", "hole", "moving_target", "target_at_infinity"}) {
    EXPECT_EQ(Read(out / name / "scenario.json"),
              Read(std::filesystem::path("data/scenarios") / (std::string(name) + ".json")))
        << name;
  }
  // The figures' numbers (docs/simulation.md).
  EXPECT_EQ(ReadJson(out / "moving_target" / "pursuit.json")["closer_at_equal_times"], "classical_pursuit");
  const auto in_reach = ReadJson(out / "prop1_in_reach" / "equilibrium.json")["sweep"]["points"];
  for (std::size_t i = 1; i < in_reach.size(); ++i)
    EXPECT_LT(in_reach[i]["distance_to_target"], in_reach[i - 1]["distance_to_target"]);
  const auto boundary = ReadJson(out / "stability" / "stability.json")["boundary"];
  ASSERT_EQ(boundary.size(), 2u);
  EXPECT_EQ(boundary[0]["rod.damping_model"], "inertia_scaled");
  EXPECT_NEAR(boundary[0]["control.mu_tilde"].get<double>(), 28.8, 0.5);
  EXPECT_EQ(boundary[1]["rod.damping_model"], "paper");
  EXPECT_NEAR(boundary[1]["control.mu_tilde"].get<double>(), 43.4, 0.5);

  // Another folder of scenarios must hold all six cases; nothing is written otherwise.
  std::filesystem::create_directories(dir.path() / "mine");
  std::filesystem::copy_file("data/scenarios/bend_formation.json", dir.path() / "mine" / "bend_formation.json");
  const std::filesystem::path other = dir.path() / "other";
  const auto missing =
      RunShell(kOctoarm + " reproduce --scenarios " + (dir.path() / "mine").string() + " --out " + other.string());
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_EQ(missing.output, "error: " + (dir.path() / "mine").string() + ": no bend_propagation.json in this folder\n");
  EXPECT_FALSE(std::filesystem::exists(other / "bend_formation"));
}

}  // namespace
}  // namespace octoarm
