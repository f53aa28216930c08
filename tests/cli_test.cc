// The command line as a user meets it: help, version, exit codes, and
// one-line errors that name the file and the field.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "tests/testing/run_command.h"
#include "tests/testing/temp_dir.h"
#include "tests/testing/without_timing.h"

namespace octoarm {
namespace {

using testing::RunShell;
using testing::WithoutTiming;

const std::string kOctoarm = OCTOARM_BINARY;

TEST(Cli, HelpListsCommandsWithAnExample) {
  const auto result = RunShell(kOctoarm + " --help");
  EXPECT_EQ(result.exit_code, 0);
  EXPECT_NE(result.output.find("validate"), std::string::npos);
  EXPECT_NE(result.output.find("Example:"), std::string::npos);
}

// The simulation commands start without loading the video stack or the
// solver: `octoarm` links neither, and hands video commands to octoarm-video.
TEST(Cli, TheSimulationBinaryLoadsNoVideoOrSolverLibrary) {
  const auto libraries = RunShell("ldd " + kOctoarm);
  ASSERT_EQ(libraries.exit_code, 0) << libraries.output;
  for (const char* library : {"libopencv", "libceres", "libgdal", "libhdf5", "libglog"}) {
    EXPECT_EQ(libraries.output.find(library), std::string::npos) << library << " in\n" << libraries.output;
  }
  const auto video = RunShell(kOctoarm + " track --help");
  EXPECT_EQ(video.exit_code, 0);
  EXPECT_NE(video.output.find("Usage: octoarm track"), std::string::npos) << video.output;
}

TEST(Cli, EverySubcommandHelpHasAnExampleAndTheGlobalOptions) {
  const auto list = RunShell(kOctoarm + " --help");
  std::size_t position = list.output.find("Commands:\n");
  ASSERT_NE(position, std::string::npos);
  std::istringstream lines(list.output.substr(position + 10));
  std::string line;
  int commands = 0;
  while (std::getline(lines, line) && !line.empty()) {
    const std::string name = line.substr(2, line.find(' ', 2) - 2);
    const auto help = RunShell(kOctoarm + " " + name + " --help");
    EXPECT_EQ(help.exit_code, 0) << name;
    for (const char* expected : {"--out", "--quiet", "--log-level", "Example:\n  octoarm "}) {
      EXPECT_NE(help.output.find(expected), std::string::npos) << name << " --help lacks " << expected;
    }
    ++commands;
  }
  EXPECT_GE(commands, 1);
}

TEST(Cli, VersionPrintsTheProjectVersion) {
  const auto result = RunShell(kOctoarm + " --version");
  EXPECT_EQ(result.exit_code, 0);
  EXPECT_EQ(result.output.rfind("octoarm ", 0), 0u);
}

TEST(Cli, BadCommandLinesExitWithTwo) {
  EXPECT_EQ(RunShell(kOctoarm).exit_code, 2);
  const auto unknown = RunShell(kOctoarm + " frobnicate");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_EQ(unknown.output, "error: unknown command 'frobnicate' (octoarm --help lists the commands)\n");
  EXPECT_EQ(RunShell(kOctoarm + " validate").exit_code, 2);
  EXPECT_EQ(RunShell(kOctoarm + " validate x.json --no-such-flag").exit_code, 2);
  EXPECT_EQ(RunShell(kOctoarm + " validate x.json --log-level loud").exit_code, 2);
}

TEST(Cli, BadInputExitsWithOneAndOneLineNamingFileAndField) {
  testing::TempDir dir;
  const std::string file = dir.Write("case.json", R"({"schema": "octoarm.scenario/1", "rod": {"length": -1},
      "target": {"position": [0.1, 0.1]}})");
  const auto result = RunShell(kOctoarm + " validate " + file);
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_EQ(result.output, "error: " + file + ": rod.length: must be > 0, got -1\n");
  const auto missing = RunShell(kOctoarm + " validate " + dir.path().string() + "/absent.json");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_EQ(missing.output, "error: " + dir.path().string() + "/absent.json: no such file or folder\n");
}

TEST(Cli, SetOverridesAreAppliedAndValidated) {
  testing::TempDir dir;
  const std::string file =
      dir.Write("case.json", R"({"schema": "octoarm.scenario/1", "target": {"position": [0.1, 0.1]}})");
  const auto ok = RunShell(kOctoarm + " validate --quiet " + file +
                           " --set control.mu_tilde=40 --set 'target.position=[0.1,0.08]' --write --out " +
                           dir.path().string() + "/out");
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  const auto resolved = nlohmann::json::parse(std::ifstream(dir.path() / "out" / "scenario.json"));
  EXPECT_EQ(resolved["control"]["mu_tilde"], 40);
  EXPECT_EQ(resolved["target"]["position"], nlohmann::json::parse("[0.1, 0.08]"));
  const auto bad = RunShell(kOctoarm + " validate " + file + " --set obstacles=5");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_EQ(bad.output, "error: --set obstacles: expected an array, got a number\n");
  // A run too large for the machine is refused before anything is allocated, naming the option.
  const auto huge = RunShell(kOctoarm + " simulate data/scenarios/bend_formation.json --set time.duration=1e9 --out " +
                             dir.path().string() + "/huge");
  EXPECT_EQ(huge.exit_code, 1);
  // The limit is 8 GiB on a machine of 16 GiB or more (half the memory below that).
  if (static_cast<double>(sysconf(_SC_PHYS_PAGES)) * sysconf(_SC_PAGE_SIZE) >= 16.0 * (1 << 30)) {
    EXPECT_EQ(huge.output,
              "error: --set time.duration: 100000000001 output frames of 101 nodes need about 3010035 GiB, more than "
              "the 8 GiB allowed: raise time.output_interval or shorten time.duration\n");
  }
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "huge" / "simulation.json"));
  const auto overflow = RunShell(kOctoarm + " validate " + file + " --set control.mu_tilde=1e999");
  EXPECT_EQ(overflow.exit_code, 1);
  EXPECT_EQ(overflow.output, "error: --set control.mu_tilde: number out of range: 1e999\n");
  const std::string huge_file =
      dir.Write("huge.json", R"({"schema": "octoarm.scenario/1", "time": {"duration": 1e999}})");
  const auto huge_number = RunShell(kOctoarm + " validate " + huge_file);
  EXPECT_EQ(huge_number.exit_code, 1);
  EXPECT_EQ(huge_number.output, "error: " + huge_file + ": not valid JSON: number overflow parsing '1e999'\n");
  const auto on_a_session = RunShell(kOctoarm + " validate data/sessions/clean --set control.mu_tilde=40");
  EXPECT_EQ(on_a_session.exit_code, 1);
  EXPECT_EQ(on_a_session.output, "error: --set: applies to scenarios, not to session folders\n");
}

TEST(Cli, EveryCommandValidatesTheRenderSection) {
  testing::TempDir dir;
  const std::string file = dir.Write(
      "case.json", R"({"schema": "octoarm.scenario/1", "target": {"position": [0.1, 0.1]}, "render": {"fsp": 30}})");
  for (const char* command : {"validate", "simulate", "equilibrium"}) {
    const auto result = RunShell(kOctoarm + " " + command + " " + file + " --out " + dir.path().string() + "/out");
    EXPECT_EQ(result.exit_code, 1) << command;
    EXPECT_NE(result.output.find("render.fsp: unknown key"), std::string::npos) << command << ": " << result.output;
  }
}

}  // namespace
}  // namespace octoarm

namespace octoarm {
namespace {

TEST(CliSynth, WritesASessionThatLoadsAndFailsCleanlyOnBadInput) {
  testing::TempDir dir;
  const std::string scenario = dir.Write("tiny.json", R"({"schema": "octoarm.scenario/1",
      "rod": {"elements": 20}, "target": {"position": [0.1, 0.1]}, "time": {"duration": 0.2},
      "render": {"width": 160, "height": 120, "meters_per_pixel": 0.002, "base_px": [40, 100], "fps": 10,
                 "supersample": 2}})");
  const std::string session = (dir.path() / "session").string();
  const auto ok = RunShell(kOctoarm + " synth --quiet " + scenario + " --out " + session);
  ASSERT_EQ(ok.exit_code, 0) << ok.output;
  for (const char* file : {"session.json", "video.mp4", "markers.csv", "truth.json", "scenario.json"}) {
    EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(session) / file)) << file;
  }
  // validate prints the resolved session: `base`, absent from the file, is "auto".
  const auto validated = RunShell(kOctoarm + " validate --quiet " + session);
  ASSERT_EQ(validated.exit_code, 0) << validated.output;
  EXPECT_EQ(nlohmann::json::parse(validated.output).at("base"), "auto") << validated.output;
  EXPECT_FALSE(nlohmann::json::parse(std::ifstream(std::filesystem::path(session) / "session.json")).contains("base"));
  const auto truth = nlohmann::json::parse(std::ifstream(std::filesystem::path(session) / "truth.json"));
  EXPECT_EQ(truth["schema"], "octoarm.truth/1");
  EXPECT_EQ(truth["frames"].size(), 3u);  // 0, 0.1, 0.2 s at 10 fps

  const auto bad = RunShell(kOctoarm + " synth " + scenario + " --set render.width=0 --out " + session + "2");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_EQ(bad.output, "error: --set render.width: must be > 0, got 0\n");
  EXPECT_FALSE(std::filesystem::exists(session + "2/session.json"));
}

}  // namespace
}  // namespace octoarm

namespace octoarm {
namespace {

// A short bend propagation filmed small: enough frames for a bend track.
constexpr char kShortPropagation[] = R"({"schema": "octoarm.scenario/1", "name": "short",
    "rod": {"elements": 40}, "control": {"mu_tilde": 40, "indicator_width": 0.01},
    "target": {"position": [0.2, 0.1]},
    "initial": {"curvature": [[0.0, 10], [0.03, 10], [0.06, 80], [0.09, 10], [0.2, 0]]},
    "time": {"duration": 0.8, "output_interval": 0.01},
    "render": {"width": 320, "height": 240, "meters_per_pixel": 0.001, "base_px": [110, 200], "fps": 20}})";

TEST(CliPipeline, RunWritesEveryStageAndTheIndex) {
  testing::TempDir dir;
  const std::string scenario = dir.Write("short.json", kShortPropagation);
  const std::string session = (dir.path() / "sessions" / "short").string();
  ASSERT_EQ(RunShell(kOctoarm + " synth --quiet " + scenario + " --out " + session).exit_code, 0);
  const std::string out = (dir.path() / "runs").string();
  const auto run = RunShell(kOctoarm + " run --quiet " + (dir.path() / "sessions").string() + " --out " + out);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  for (const char* file :
       {"tracking.json", "overlay.mp4", "reconstruction.json", "simulation.json", "comparison.json", "report.html"}) {
    EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(out) / "short" / file)) << file;
  }
  const auto comparison =
      nlohmann::json::parse(std::ifstream(std::filesystem::path(out) / "short" / "comparison.json"));
  EXPECT_EQ(comparison["schema"], "octoarm.comparison/1");
  // The video is the simulation filmed: its profile must follow the simulation's.
  EXPECT_GT(comparison["metrics"]["correlation"].get<double>(), 0.8);
  std::ifstream index(std::filesystem::path(out) / "index.html");
  const std::string html((std::istreambuf_iterator<char>(index)), std::istreambuf_iterator<char>());
  EXPECT_NE(html.find("href=\"short/report.html\""), std::string::npos);

  // --set changes the scenario the video is compared with, nothing else.
  const std::string rerun = (dir.path() / "rerun").string();
  const auto with_set = RunShell(kOctoarm + " run --quiet " + session + " --set control.mu_tilde=12 --out " + rerun);
  ASSERT_EQ(with_set.exit_code, 0) << with_set.output;
  const auto simulation =
      nlohmann::json::parse(std::ifstream(std::filesystem::path(rerun) / "short" / "simulation.json"));
  EXPECT_EQ(simulation["scenario"]["control"]["mu_tilde"], 12);
  const auto bad = RunShell(kOctoarm + " run --quiet " + session + " --set control.mu_tilde=-1 --out " + rerun);
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.output.find("error: --set control.mu_tilde: must be >= 0, got -1"), std::string::npos) << bad.output;

  // The workflow's steps: `index` writes run's page from the files, and
  // `simulate --session` the simulation run compares with.
  auto read = [](const std::filesystem::path& file) {
    std::stringstream text;
    text << std::ifstream(file, std::ios::binary).rdbuf();
    return text.str();
  };
  const std::string page = read(std::filesystem::path(out) / "index.html");
  ASSERT_EQ(RunShell(kOctoarm + " index --quiet " + out).exit_code, 0);
  EXPECT_EQ(read(std::filesystem::path(out) / "index.html"), page);
  const std::string alone = (dir.path() / "alone").string();
  ASSERT_EQ(RunShell(kOctoarm + " simulate --quiet --session " + session + " --out " + alone).exit_code, 0);
  const auto by_run = nlohmann::json::parse(std::ifstream(std::filesystem::path(out) / "short" / "simulation.json"));
  const auto by_session = nlohmann::json::parse(std::ifstream(std::filesystem::path(alone) / "simulation.json"));
  for (const char* field : {"inputs", "stage_options", "frames", "bend", "scenario"}) {
    EXPECT_EQ(by_session[field], by_run[field]) << field;
  }
}

TEST(CliPipeline, CompareWithoutASimulationNamesTheField) {
  testing::TempDir dir;
  const std::string scenario = dir.Write("short.json", kShortPropagation);
  const std::string session = (dir.path() / "short").string();
  ASSERT_EQ(RunShell(kOctoarm + " synth --quiet " + scenario + " --out " + session).exit_code, 0);
  const auto session_file = std::filesystem::path(session) / "session.json";
  auto document = nlohmann::json::parse(std::ifstream(session_file));
  document.erase("simulation");
  std::ofstream(session_file) << document.dump();
  const auto result = RunShell(kOctoarm + " compare --quiet " + session + " --out " + (dir.path() / "out").string());
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_EQ(result.output, "error: " + session_file.string() +
                               ": simulation: no simulation to compare with: name a scenario in this field, or fit "
                               "one to the video (octoarm fit SESSION --params control.mu_tilde,target.position, "
                               "or octoarm run --fit ...); compare also takes --sim SIM_DIR\n");
  // `run` names both remedies before it tracks anything.
  const auto run = RunShell(kOctoarm + " run --quiet " + session + " --out " + (dir.path() / "run").string());
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.output.find("error: " + session_file.string() +
                            ": simulation: no scenario to compare with: name one in this field, or fit one with "
                            "--fit PARAMS (e.g. --fit control.mu_tilde,target.position)\n"),
            std::string::npos)
      << run.output;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "run" / "short" / "tracking.json"));
}

// The band around the video's profile: by default at 0.9, a few per cent
// of the video's filtered speed about it at each of its times (it may leave
// the video's value out where the bootstrap finds the estimate biased);
// --band 0 draws none and
// a level outside [0, 1) is a bad command line. A simulation coarser than
// the video is refused in one line that says what to do.
TEST(CliCompare, TheBandAndTheSimulationsInterval) {
  testing::TempDir dir;
  const std::string scenario = dir.Write("short.json", kShortPropagation);
  const std::string session = (dir.path() / "short").string();
  ASSERT_EQ(RunShell(kOctoarm + " synth --quiet " + scenario + " --out " + session).exit_code, 0);
  const std::filesystem::path out = dir.path() / "out";
  const auto compared = RunShell(kOctoarm + " compare --quiet " + session + " --out " + out.string());
  ASSERT_EQ(compared.exit_code, 0) << compared.output;
  const auto comparison = nlohmann::json::parse(std::ifstream(out / "comparison.json"));
  const auto& band = comparison["experiment"]["band"];
  ASSERT_TRUE(band.is_object()) << comparison["experiment"].dump();
  EXPECT_EQ(band["level"], 0.9);
  EXPECT_EQ(band["replicates"], 100);
  // The band holds the truth the session was rendered from (truth.json's
  // same quantity at the frame times) over the clip, and is narrow where
  // the filter has samples on both sides: its median half-width is a few
  // per cent of the profile (wider in the first frames, whose speed is a
  // one-sided difference the filter's edge holds).
  const auto truth = nlohmann::json::parse(std::ifstream(std::filesystem::path(session) / "truth.json"))["bend"];
  std::map<long long, double> expected;
  for (std::size_t j = 0; j < truth["t"].size(); ++j) {
    const auto& speed = truth["material_speed_base_relative_filtered"][j];
    if (speed.is_number()) expected[std::llround(truth["t"][j].get<double>() * 1e6)] = speed.get<double>();
  }
  const auto& t = comparison["experiment"]["t"];
  const auto& v = comparison["experiment"]["speed_filtered"];
  ASSERT_GE(band["t"].size(), 3u);
  int holds = 0, points = 0;
  std::vector<double> half_widths;
  for (std::size_t k = 0; k < band["t"].size(); ++k) {
    const double at = band["t"][k], low = band["low"][k], high = band["high"][k];
    EXPECT_LT(low, high) << at;
    for (std::size_t j = 0; j < t.size(); ++j) {
      if (std::abs(t[j].get<double>() - at) <= 1e-9) half_widths.push_back(0.5 * (high - low) / v[j].get<double>());
    }
    const auto it = expected.find(std::llround(at * 1e6));
    if (it == expected.end()) continue;
    ++points;
    holds += low <= it->second && it->second <= high;
  }
  ASSERT_EQ(half_widths.size(), band["t"].size());
  std::nth_element(half_widths.begin(), half_widths.begin() + half_widths.size() / 2, half_widths.end());
  EXPECT_LE(half_widths[half_widths.size() / 2], 0.05);
  ASSERT_GE(points, 3);
  EXPECT_GE(holds, 0.8 * points) << holds << " of " << points;
  const double inside = comparison["metrics"]["inside_band_fraction"];
  EXPECT_GE(inside, 0.0);
  EXPECT_LE(inside, 1.0);

  ASSERT_EQ(RunShell(kOctoarm + " compare --quiet --band 0 " + session + " --out " + out.string()).exit_code, 0);
  const auto without = nlohmann::json::parse(std::ifstream(out / "comparison.json"));
  EXPECT_TRUE(without["experiment"]["band"].is_null());
  EXPECT_TRUE(without["metrics"]["inside_band_fraction"].is_null());
  const auto bad = RunShell(kOctoarm + " compare --quiet --band 1.5 " + session + " --out " + out.string());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("--band: must be in [0, 1), got 1.5"), std::string::npos) << bad.output;

  // The video is at 20 frames/s; a simulation output every 0.1 s is coarser.
  const std::string coarse = (dir.path() / "coarse").string();
  ASSERT_EQ(RunShell(kOctoarm + " simulate --quiet " + scenario + " --set time.output_interval=0.1 --out " + coarse)
                .exit_code,
            0);
  const auto refused =
      RunShell(kOctoarm + " compare --quiet " + session + " --sim " + coarse + " --out " + out.string());
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_EQ(refused.output, "error: " + (std::filesystem::path(coarse) / "simulation.json").string() +
                                ": output interval 0.1 s is coarser than the video's frame interval 0.05 s: simulate "
                                "with time.output_interval at most 0.05\n");
}

// `run --fit` on a video alone: the fit's files, the fitted scenario
// holding the best value, every evaluation recorded, the report's section.
// A rerun keeps every current output; a changed input redoes exactly the
// stages downstream of it; --force redoes everything.
TEST(CliRun, ARerunRedoesOnlyWhatAChangedInputFeeds) {
  testing::TempDir dir;
  const std::filesystem::path session = dir.path() / "clean", out = dir.path() / "out";
  std::filesystem::copy("data/sessions/clean", session, std::filesystem::copy_options::recursive);
  const std::string command = kOctoarm + " run --quiet " + session.string() + " --out " + out.string();
  ASSERT_EQ(RunShell(command).exit_code, 0);
  const char* kFiles[] = {"tracking.json",   "overlay.mp4",     "reconstruction.json",
                          "simulation.json", "comparison.json", "report.html"};
  auto times = [&] {
    std::map<std::string, std::filesystem::file_time_type> t;
    for (const char* file : kFiles) t[file] = std::filesystem::last_write_time(out / "clean" / file);
    return t;
  };
  const auto first = times();
  const auto rerun = RunShell(kOctoarm + " run " + session.string() + " --out " + out.string());
  ASSERT_EQ(rerun.exit_code, 0) << rerun.output;
  EXPECT_NE(rerun.output.find("comparison.json is up to date"), std::string::npos) << rerun.output;
  EXPECT_EQ(times(), first) << "an unchanged session is left as it is";

  // A mark moved by 0.1 px: tracking and everything after it, not the simulation.
  std::string marks;
  {
    std::ifstream in(session / "markers.csv");
    marks.assign(std::istreambuf_iterator<char>(in), {});
  }
  const std::size_t at = marks.find("239.4435");
  ASSERT_NE(at, std::string::npos);
  marks.replace(at, 8, "239.5435");
  std::ofstream(session / "markers.csv") << marks;
  ASSERT_EQ(RunShell(command).exit_code, 0);
  const auto second = times();
  for (const char* file : kFiles) {
    if (std::string(file) == "simulation.json") {
      EXPECT_EQ(second.at(file), first.at(file)) << file;
    } else {
      EXPECT_GT(second.at(file), first.at(file)) << file;
    }
  }
  ASSERT_EQ(RunShell(command + " --force").exit_code, 0);
  const auto forced = times();
  for (const char* file : kFiles) EXPECT_GT(forced.at(file), second.at(file)) << file;
}

TEST(CliRun, ParallelSessionsWriteWhatASequentialRunWrites) {
  testing::TempDir dir;
  const std::filesystem::path one = dir.path() / "one", two = dir.path() / "two";
  const std::string sessions = " data/sessions/clean data/sessions/noisy data/sessions/turning_base";
  ASSERT_EQ(RunShell(kOctoarm + " run --quiet --jobs 1" + sessions + " --out " + one.string()).exit_code, 0);
  ASSERT_EQ(RunShell(kOctoarm + " run --quiet --jobs 3" + sessions + " --out " + two.string()).exit_code, 0);
  int compared = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(one)) {
    const std::filesystem::path relative = std::filesystem::relative(entry.path(), one);
    if (!entry.is_regular_file()) continue;
    ASSERT_TRUE(std::filesystem::exists(two / relative)) << relative;
    if (entry.path().extension() != ".json") continue;
    const auto a = nlohmann::json::parse(std::ifstream(entry.path()));
    const auto b = nlohmann::json::parse(std::ifstream(two / relative));
    EXPECT_EQ(WithoutTiming(a), WithoutTiming(b)) << relative;
    ++compared;
  }
  EXPECT_EQ(compared, 12);  // tracking, reconstruction, simulation, comparison per session.
  std::ifstream index_one(one / "index.html"), index_two(two / "index.html");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(index_one), {}),
            std::string(std::istreambuf_iterator<char>(index_two), {}));
}

TEST(CliFit, RunFitsTheVideoAndReportsTheFit) {
  testing::TempDir dir;
  const std::string scenario = dir.Write("short.json", kShortPropagation);
  const std::string session = (dir.path() / "short").string();
  ASSERT_EQ(RunShell(kOctoarm + " synth --quiet " + scenario + " --out " + session).exit_code, 0);
  const std::string options =
      " --scenario " + scenario + " --bound control.mu_tilde=10,80 --starts 2 --max-iterations 3";
  const std::string out = (dir.path() / "run").string();
  const auto run =
      RunShell(kOctoarm + " run --quiet " + session + " --fit control.mu_tilde" + options + " --out " + out);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::filesystem::path folder = std::filesystem::path(out) / "short";
  for (const char* file : {"fit.json", "scenario.json", "simulation.json", "comparison.json", "report.html"}) {
    EXPECT_TRUE(std::filesystem::exists(folder / file)) << file;
  }
  const auto fit = nlohmann::json::parse(std::ifstream(folder / "fit.json"));
  EXPECT_EQ(fit["schema"], "octoarm.fit/1");
  const double best = fit["best"]["control.mu_tilde"].get<double>();
  EXPECT_GE(best, 10);
  EXPECT_LE(best, 80);
  EXPECT_EQ(fit["start"]["video_time"].get<double>(), 0.0);
  EXPECT_EQ(fit["evaluations"].size(), fit["summary"]["evaluations"].get<std::size_t>());
  for (const auto& evaluation : fit["evaluations"]) {
    EXPECT_TRUE(evaluation["cost"].is_number() || evaluation.contains("failure")) << evaluation.dump();
  }
  const auto fitted = nlohmann::json::parse(std::ifstream(folder / "scenario.json"));
  EXPECT_EQ(fitted["control"]["mu_tilde"].get<double>(), best);
  std::ifstream report(folder / "report.html");
  const std::string html((std::istreambuf_iterator<char>(report)), std::istreambuf_iterator<char>());
  EXPECT_NE(html.find("<h2>Fit</h2>"), std::string::npos);
  EXPECT_NE(html.find("cost along control.mu_tilde"), std::string::npos);

  // --start: the first frame at or after it (20 frames/s).
  const std::string later = (dir.path() / "later").string();
  const auto fit_later = RunShell(kOctoarm + " fit --quiet " + session + " --params control.mu_tilde --start 0.32" +
                                  options + " --out " + later);
  ASSERT_EQ(fit_later.exit_code, 0) << fit_later.output;
  const auto later_fit = nlohmann::json::parse(std::ifstream(std::filesystem::path(later) / "fit.json"));
  EXPECT_DOUBLE_EQ(later_fit["start"]["video_time"].get<double>(), 0.35);
}

// `pursuit` on a moving-target simulation: both pursuers start at the
// closest point, share its times, and their distances are reported; a
// static-target-free simulation is refused naming the file.
TEST(CliPursuit, ComparesBothPursuersWithTheClosestPoint) {
  testing::TempDir dir;
  const std::string scenario = dir.Write("short.json", kShortPropagation);
  const std::string sim = (dir.path() / "sim").string();
  ASSERT_EQ(
      RunShell(kOctoarm + " simulate --quiet " + scenario + " --set 'target.velocity=[-0.2,0]' --out " + sim).exit_code,
      0);
  const auto run = RunShell(kOctoarm + " pursuit --quiet " + sim + " --out " + sim);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const auto pursuit = nlohmann::json::parse(std::ifstream(std::filesystem::path(sim) / "pursuit.json"));
  EXPECT_EQ(pursuit["schema"], "octoarm.pursuit/1");
  for (const char* law : {"classical_pursuit", "motion_camouflage"}) {
    EXPECT_EQ(pursuit[law]["t"], pursuit["s_bar"]["t"]) << law;
    EXPECT_EQ(pursuit[law]["x"][0], pursuit["s_bar"]["x"][0]) << law;
    EXPECT_GE(pursuit[law]["max_distance"].get<double>(), pursuit[law]["mean_distance"].get<double>()) << law;
    EXPECT_GT(pursuit[law]["frechet_distance"].get<double>(), 0) << law;
  }
  const std::string passive = (dir.path() / "passive").string();
  ASSERT_EQ(
      RunShell(kOctoarm + " simulate --quiet " + scenario + " --set control=null --set target=null --out " + passive)
          .exit_code,
      0);
  const auto refused = RunShell(kOctoarm + " pursuit --quiet " + passive + " --out " + passive);
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_EQ(refused.output, "error: " + (std::filesystem::path(passive) / "simulation.json").string() +
                                ": no point target in the frames (s_bar and target are missing)\n");
}

// A target at infinity (eq. 13) has its direction in every frame; pursuit
// needs a point target and says so.
TEST(CliPursuit, ATargetAtInfinityHasADirectionButNoPursuit) {
  testing::TempDir dir;
  const std::string sim = (dir.path() / "sim").string();
  ASSERT_EQ(RunShell(kOctoarm +
                     " simulate --quiet data/scenarios/target_at_infinity.json --set time.duration=0.2 --out " + sim)
                .exit_code,
            0);
  const auto simulation = nlohmann::json::parse(std::ifstream(std::filesystem::path(sim) / "simulation.json"));
  const double slope = simulation["scenario"]["target"]["at_infinity"]["slope"].get<double>();
  // Frames carry 9 significant digits (docs/formats.md).
  for (const auto& frame : simulation["frames"]) {
    EXPECT_NEAR(frame["target_direction"][0].get<double>(), 1 / std::sqrt(1 + slope * slope), 1e-9);
    EXPECT_NEAR(frame["target_direction"][1].get<double>(), slope / std::sqrt(1 + slope * slope), 1e-9);
  }
  const auto refused = RunShell(kOctoarm + " pursuit --quiet " + sim + " --out " + sim);
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_NE(refused.output.find("no point target in the frames"), std::string::npos) << refused.output;
}

// Proposition 1 as a sweep: in reach the distance to the target falls with
// the gain, out of reach the tip's misalignment does, at infinity every
// point matches the closed form, and the dynamic runs settle onto the
// low-gain equilibria.
TEST(CliEquilibrium, SweepsProposition1) {
  testing::TempDir dir;
  auto sweep = [&](const std::string& scenario, const std::string& values, const std::string& name) {
    const std::string out = (dir.path() / name).string();
    const auto run = RunShell(kOctoarm + " equilibrium --quiet " + scenario + " --sweep control.mu_tilde=" + values +
                              " --confirm 2 --out " + out);
    EXPECT_EQ(run.exit_code, 0) << run.output;
    EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(out) / "sweep.csv"));
    EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(out) / "sweep.html"));
    return nlohmann::json::parse(std::ifstream(std::filesystem::path(out) / "equilibrium.json"))["sweep"]["points"];
  };
  const auto in_reach = sweep("data/scenarios/bend_formation.json", "5,10,20", "in_reach");
  ASSERT_EQ(in_reach.size(), 3u);
  for (std::size_t i = 0; i < in_reach.size(); ++i) {
    EXPECT_TRUE(in_reach[i]["in_reach"].get<bool>());
    if (i > 0) {
      EXPECT_LT(in_reach[i]["distance_to_target"], in_reach[i - 1]["distance_to_target"]);
    }
  }
  // First and last confirmed: mu_tilde 5 and 20 settle within 20 s.
  for (const std::size_t i : {0u, 2u}) {
    EXPECT_NEAR(in_reach[i]["dynamic"]["distance_to_target"].get<double>(),
                in_reach[i]["distance_to_target"].get<double>(), 1e-4);
  }
  EXPECT_FALSE(in_reach[1].contains("dynamic"));
  const auto out_of_reach = sweep("data/scenarios/bend_propagation.json", "10,20,40", "out_of_reach");
  for (std::size_t i = 1; i < out_of_reach.size(); ++i) {
    EXPECT_FALSE(out_of_reach[i]["in_reach"].get<bool>());
    EXPECT_LT(out_of_reach[i]["tip_misalignment"], out_of_reach[i - 1]["tip_misalignment"]);
  }
  for (const auto& point : sweep("data/scenarios/target_at_infinity.json", "10,40", "infinity")) {
    EXPECT_LT(point["closed_form_max_error"].get<double>(), 1e-6);
  }
  const auto bad = RunShell(kOctoarm + " equilibrium data/scenarios/bend_formation.json --sweep control.mu_tilde=5,x");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_EQ(bad.output, "error: --sweep control.mu_tilde: equilibrium sweeps a numeric field; not a number: 'x'\n");
}

// The flutter boundary of bend formation along mu_tilde for both damping
// models, each side confirmed by a dynamic run; scenarios without an
// equilibrium refused.
TEST(CliStability, FindsTheFlutterBoundaryOverAGrid) {
  testing::TempDir dir;
  const std::string out = (dir.path() / "grid").string();
  const auto run = RunShell(kOctoarm +
                            " stability --quiet data/scenarios/bend_formation.json --sweep control.mu_tilde=20:40:10 "
                            "--sweep rod.damping_model=inertia_scaled,paper --set rod.damping=0.001 --out " +
                            out);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  for (const char* file : {"stability.csv", "stability.html"})
    EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(out) / file)) << file;
  const auto stability = nlohmann::json::parse(std::ifstream(std::filesystem::path(out) / "stability.json"));
  const auto& points = stability["points"];
  ASSERT_EQ(points.size(), 6u);
  EXPECT_EQ(points[0]["control.mu_tilde"], 20);
  EXPECT_EQ(points[0]["rod.damping_model"], "inertia_scaled");
  EXPECT_EQ(points[5]["rod.damping_model"], "paper");
  for (const auto& p : points) {
    EXPECT_EQ(p["stable"].get<bool>(), p["leading_eigenvalue"]["re"].get<double>() < 0);
    if (p.contains("dynamic")) {
      EXPECT_TRUE(p["dynamic"]["agrees"].get<bool>()) << p["control.mu_tilde"];
    }
  }
  // docs/simulation.md at zeta 0.001: inertia_scaled cycles from mu_tilde 30,
  // paper settles at 30 and cycles at 40.
  EXPECT_TRUE(points[0]["stable"].get<bool>());
  EXPECT_FALSE(points[1]["stable"].get<bool>());
  EXPECT_TRUE(points[4]["stable"].get<bool>());
  EXPECT_FALSE(points[5]["stable"].get<bool>());
  const auto& boundary = stability["boundary"];
  ASSERT_EQ(boundary.size(), 2u);
  EXPECT_EQ(boundary[1]["rod.damping_model"], "paper");
  EXPECT_GT(boundary[1]["control.mu_tilde"].get<double>(), 30);
  EXPECT_LT(boundary[1]["control.mu_tilde"].get<double>(), 40);
  EXPECT_EQ(boundary[1]["kind"], "flutter");
  EXPECT_TRUE(points[4].contains("dynamic") && points[5].contains("dynamic"));

  auto error = [&](const std::string& arguments) {
    const auto result = RunShell(kOctoarm + " stability " + arguments + " --out " + (dir.path() / "bad").string());
    EXPECT_EQ(result.exit_code, 1) << arguments;
    return result.output;
  };
  EXPECT_EQ(error("data/scenarios/moving_target.json"),
            "error: data/scenarios/moving_target.json: target.velocity: a moving target has no equilibrium; "
            "stability needs a fixed target\n");
  EXPECT_EQ(error("data/scenarios/bend_formation.json --set 'base_motion.angle=[[0,0],[1,0.3]]'"),
            "error: data/scenarios/bend_formation.json: base_motion: a driven base has no equilibrium; stability "
            "needs a fixed clamp\n");
  EXPECT_EQ(error("data/scenarios/bend_formation.json --sweep rod.damping_model=paper,inertia_scaled"),
            "error: --sweep rod.damping_model: the first swept field must be numeric (the boundary is found along "
            "it)\n");
  EXPECT_EQ(error("data/scenarios/bend_formation.json --sweep control.mu_tilde=40:20:5"),
            "error: --sweep control.mu_tilde: a range is first:last:step with first <= last and step > 0, got "
            "'40:20:5'\n");
}

// A fit's command line is checked before the video is touched.
TEST(CliFit, BadRequestsNameTheOption) {
  testing::TempDir dir;
  const std::string out = " --out " + (dir.path() / "out").string();
  const std::string session = " data/sessions/reaching";
  auto error = [&](const std::string& arguments) {
    const auto result = RunShell(kOctoarm + " fit" + session + " " + arguments + out);
    EXPECT_EQ(result.exit_code, 1) << arguments;
    return result.output;
  };
  EXPECT_EQ(error("--params control.mu_tilde --cost path,speed"),
            "error: --cost path,speed: unknown term 'speed' (path, profile, kappa, centerline)\n");
  EXPECT_EQ(error("--params control.mu_tilde --cost path=-1"),
            "error: --cost path=-1: the weight must be a positive number, got '-1'\n");
  EXPECT_EQ(error("--params control.mu_tilde --bound target.position=0,1"),
            "error: --bound target.position: not one of the fitted fields (--params)\n");
  EXPECT_EQ(error("--params control.mu_tilde,control.mu_tilde"), "error: --params control.mu_tilde: named twice\n");
  EXPECT_EQ(error("--params control.mu_tilde --bound control.mu_tilde=80,5"),
            "error: --bound control.mu_tilde: the lower bound must be below the upper one, got [80,5]\n");
  EXPECT_EQ(error("--params control.mu_tilde --bound control.mu_tilde=five"),
            "error: --bound control.mu_tilde: expected low,high or [[low, ...], [high, ...]], got 'five'\n");
  EXPECT_EQ(error("--params control.mu_tilde --starts 0"), "error: fit options: starts: must be in [1, 1000], got 0\n");
  EXPECT_EQ(error("--params control.mu"), "error: --params control.mu: no such scenario field\n");
  EXPECT_EQ(error("--params rod.damping_model"),
            "error: --params rod.damping_model: not a numeric scenario field (its value is \"inertia_scaled\")\n");
  EXPECT_EQ(RunShell(kOctoarm + " fit" + session + out).exit_code, 2);  // --params is required
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "out" / "tracking.json"));
}

// One photograph of an arm: tracked and reconstructed, and `run` says why
// it does not compare (one frame has no bend speed) without failing.
// session.json's `base`: "fixed" keeps base_px in every frame and says the
// user decided it.
TEST(CliTrack, ABaseTheSessionHoldsFixedIsTheSessionsInEveryFrame) {
  testing::TempDir dir;
  const auto session = dir.path() / "clean";
  std::filesystem::create_directories(session);
  auto document = nlohmann::json::parse(std::ifstream("data/sessions/clean/session.json"));
  document["video"] = std::filesystem::absolute("data/sessions/clean/video.mp4").string();
  document["markers"] = std::filesystem::absolute("data/sessions/clean/markers.csv").string();
  document["background"] = std::filesystem::absolute("data/sessions/clean/background.png").string();
  document["simulation"] = nullptr;
  document.erase("marker_arclengths");
  document["base"] = "fixed";
  std::ofstream(session / "session.json") << document.dump();
  const std::string out = (dir.path() / "out").string();
  const auto run = RunShell(kOctoarm + " track --quiet --no-overlay " + session.string() + " --out " + out);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const auto tracking = nlohmann::json::parse(std::ifstream(out + "/tracking.json"));
  const nlohmann::json& summary = tracking.at("summary");
  EXPECT_EQ(summary.at("base_decision").at("mode"), "fixed");
  EXPECT_EQ(summary.at("base_decision").at("test"), "user");
  EXPECT_EQ(summary.at("base_decision").at("moves"), false);
  EXPECT_EQ(summary.at("base_moves"), false);
  EXPECT_EQ(summary.at("passes"), 1);
  EXPECT_EQ(summary.at("ok_frames"), summary.at("frames"));
  EXPECT_EQ(summary.at("base_sources").at("session"), summary.at("frames"));
}

TEST(CliPipeline, ASinglePhotographIsReconstructedAndNotCompared) {
  testing::TempDir dir;
  const auto session = dir.path() / "sessions" / "photo";
  std::filesystem::create_directories(session);
  std::filesystem::copy_file("data/sessions/dlc_sequence/frames/frame_00010.png", session / "arm.png");
  auto document = nlohmann::json::parse(std::ifstream("data/sessions/dlc_sequence/session.json"));
  document["video"] = "arm.png";
  document.erase("markers");
  document.erase("marker_arclengths");
  document["simulation"] = std::filesystem::absolute("data/sessions/dlc_sequence/scenario.json").string();
  std::ofstream(session / "session.json") << document.dump();
  const std::string out = (dir.path() / "out").string();
  const auto run = RunShell(kOctoarm + " run --quiet " + (dir.path() / "sessions").string() + " --out " + out);
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_EQ(run.output, "warning: " + session.string() +
                            ": not compared: the video has no bend speed (fewer than two frames were reconstructed)\n" +
                            out + "/index.html\n");
  const auto tracking = nlohmann::json::parse(std::ifstream(out + "/photo/tracking.json"));
  EXPECT_EQ(tracking.at("summary").at("video_kind"), "image");
  EXPECT_EQ(tracking.at("summary").at("background"), "none: per-frame colour model (GrabCut)");
  // The session leaves `base` out: the tracker decides on the arm's axis,
  // which passes through base_px, and says how.
  const nlohmann::json& decision = tracking.at("summary").at("base_decision");
  EXPECT_EQ(decision.at("mode"), "auto");
  EXPECT_EQ(decision.at("moves"), false);
  EXPECT_EQ(decision.at("test"), "axis");
  EXPECT_LT(decision.at("displacement_radii").get<double>(), 1.0);
  EXPECT_LT(decision.at("displacement_px").get<double>(), 5.0);
  EXPECT_TRUE(tracking.at("frames").at(0).at("ok").get<bool>());
  const auto reconstruction = nlohmann::json::parse(std::ifstream(out + "/photo/reconstruction.json"));
  EXPECT_EQ(reconstruction.at("frames").size(), 1u);
  EXPECT_TRUE(reconstruction.at("bend").at("main_segment").is_null());
  std::stringstream index;
  index << std::ifstream(out + "/index.html").rdbuf();
  EXPECT_NE(index.str().find("not compared: the video has no bend speed"), std::string::npos);
  // With --fit there is no bend to fit to: the same, and no fit.
  const std::string fitted = (dir.path() / "fitted").string();
  const auto run_fit = RunShell(kOctoarm + " run --quiet " + (dir.path() / "sessions").string() +
                                " --fit control.mu_tilde --out " + fitted);
  EXPECT_EQ(run_fit.exit_code, 0) << run_fit.output;
  EXPECT_EQ(run_fit.output, "warning: " + session.string() +
                                ": not compared: the video has no bend speed (fewer than two frames were "
                                "reconstructed)\n" +
                                fitted + "/index.html\n");
  EXPECT_FALSE(std::filesystem::exists(fitted + "/photo/fit.json"));
}

}  // namespace
}  // namespace octoarm

namespace octoarm {
namespace {

TEST(CliSimulate, WritesSimulationJsonWithTheResolvedScenario) {
  testing::TempDir dir;
  const std::string scenario = dir.Write("bf.json", R"({"schema": "octoarm.scenario/1", "rod": {"elements": 30},
      "target": {"position": [0.1, 0.1]}, "time": {"duration": 0.3}})");
  const auto ok = RunShell(kOctoarm + " simulate --quiet " + scenario + " --out " + dir.path().string());
  ASSERT_EQ(ok.exit_code, 0) << ok.output;
  const auto sim = nlohmann::json::parse(std::ifstream(dir.path() / "simulation.json"));
  EXPECT_EQ(sim["schema"], "octoarm.simulation/1");
  EXPECT_EQ(sim["s"].size(), 31u);
  EXPECT_EQ(sim["frames"].size(), 31u);  // t = 0, 0.01, ..., 0.3
  EXPECT_EQ(sim["scenario"]["rod"]["elements"], 30);
  EXPECT_EQ(sim["scenario"]["rod"]["damping_model"], "inertia_scaled");
  EXPECT_EQ(sim["frames"][0]["muscle_top"].size(), 31u);
  EXPECT_EQ(sim["stage"]["stage"], "simulate");
}

TEST(CliSimulate, ADivergingRunExitsOneAndWritesNothing) {
  testing::TempDir dir;
  // A fixed step of half a second cannot follow the dynamics: Newton fails.
  const std::string scenario = dir.Write("bad.json", R"({"schema": "octoarm.scenario/1", "rod": {"elements": 30},
      "target": {"position": [0.1, 0.1]}, "time": {"duration": 2.0, "dt": 0.5, "output_interval": 0.5}})");
  const auto result = RunShell(kOctoarm + " simulate --quiet " + scenario + " --out " + dir.path().string());
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_EQ(result.output.rfind("error: simulation diverged at t = ", 0), 0u) << result.output;
  EXPECT_NE(result.output.find("hint: "), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "simulation.json"));
}

// A long run at one frame per second: the bend's 1 Hz low-pass cannot run
// on it, and the trajectory is written all the same, the bend skipped with
// its reason and a warning.
TEST(CliSimulate, AnAnalysisThatCannotRunIsSkippedAndTheTrajectoryWritten) {
  testing::TempDir dir;
  const std::string scenario = dir.Write("bf.json", R"({"schema": "octoarm.scenario/1", "rod": {"elements": 20},
      "target": {"position": [0.1, 0.1]}, "time": {"duration": 60, "output_interval": 1}})");
  const auto result = RunShell(kOctoarm + " simulate --quiet " + scenario + " --out " + dir.path().string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const std::string reason = "a 1 Hz low-pass needs more than 2 frames per second, got 1";
  EXPECT_EQ(result.output, "warning: simulation: bend skipped: " + reason +
                               "\nwarning: simulation: bend.s_bar_speed.speed_filtered skipped: " + reason + "\n" +
                               (dir.path() / "simulation.json").string() + "\n");
  const auto sim = nlohmann::json::parse(std::ifstream(dir.path() / "simulation.json"));
  EXPECT_EQ(sim["frames"].size(), 61u);  // t = 0, 1, ..., 60
  EXPECT_EQ(sim["skipped"], nlohmann::json::parse(R"([{"analysis": "bend", "reason": ")" + reason +
                                                  R"("}, {"analysis": "bend.s_bar_speed.speed_filtered", "reason": ")" +
                                                  reason + R"("}])"));
  EXPECT_TRUE(sim["bend"]["main_segment"].is_null());
  EXPECT_EQ(sim["bend"]["reason"], reason);
  EXPECT_TRUE(sim["bend"]["s_bar_speed"]["speed_filtered"].is_null());
  EXPECT_EQ(sim["bend"]["s_bar_speed"]["speed"].size(), 61u);
}

// A gain of 1e12 1/m: the step size collapses at once, and the run says so
// at the simulated time it happened, with the fields to change.
TEST(CliSimulate, AFarTooHighGainIsReportedAsDivergedAtOnce) {
  testing::TempDir dir;
  const auto result =
      RunShell(kOctoarm + " simulate --quiet data/scenarios/bend_formation.json --set control.mu_tilde=1e12 --out " +
               dir.path().string());
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_EQ(result.output.rfind("error: simulation diverged at t = ", 0), 0u) << result.output;
  EXPECT_NE(result.output.find("(step size collapse (mean step "), std::string::npos) << result.output;
  EXPECT_NE(
      result.output.find("\nhint: try a tighter time.tolerance, a smaller fixed time.dt, or a lower control.mu_tilde; "
                         "no simulation.json was written\n"),
      std::string::npos)
      << result.output;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "simulation.json"));
}

// A session filmed at 1.5 frames/s: tracking and the reconstruction are
// written; the bend, which needs more than 2 frames/s for its 1 Hz filter,
// is skipped with its reason and a warning.
TEST(CliReconstruct, ASessionTooSparseForTheBendIsReconstructedAndTheBendSkipped) {
  testing::TempDir dir;
  const std::filesystem::path session = dir.path() / "sparse";
  std::filesystem::copy("data/sessions/clean", session, std::filesystem::copy_options::recursive);
  nlohmann::json file = nlohmann::json::parse(std::ifstream(session / "session.json"));
  file["fps"] = 1.5;
  std::ofstream(session / "session.json") << file.dump(2);
  const std::filesystem::path out = dir.path() / "out";
  const auto result = RunShell(kOctoarm + " reconstruct --quiet " + session.string() + " --out " + out.string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const std::string warning =
      "warning: reconstruction: bend skipped: a 1 Hz low-pass needs more than 2 frames per second, got 1.4";
  EXPECT_EQ(result.output.rfind(warning, 0), 0u) << result.output;
  EXPECT_TRUE(std::filesystem::exists(out / "tracking.json"));
  const auto reconstruction = nlohmann::json::parse(std::ifstream(out / "reconstruction.json"));
  EXPECT_EQ(reconstruction["frames"].size(), 61u);
  ASSERT_EQ(reconstruction["skipped"].size(), 1u);
  EXPECT_EQ(reconstruction["skipped"][0]["analysis"], "bend");
  EXPECT_TRUE(reconstruction["bend"]["main_segment"].is_null());
}

}  // namespace
}  // namespace octoarm

namespace octoarm {
namespace {

std::string ReadText(const std::filesystem::path& file) {
  std::stringstream text;
  text << std::ifstream(file, std::ios::binary).rdbuf();
  return text.str();
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

const std::string kSweep =
    " sweep --quiet data/scenarios/bend_formation.json --set time.duration=0.5 "
    "--sweep control.mu_tilde=20,40 --sweep 'target.position=[0.1,0.08];[0.12,0.06]'";

// Each row is its point simulated alone (`simulate --set`), in grid order,
// and Proposition 1 holds along the gain: in reach, a higher gain ends closer.
TEST(CliSweep, EveryPointOfTheGridIsTheSimulationAtThatPoint) {
  testing::TempDir dir;
  const auto run = RunShell(kOctoarm + kSweep + " --jobs 2 --out " + dir.path().string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::vector<std::string> rows = Lines(ReadText(dir.path() / "sweep.csv"));
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows[0],
            "control.mu_tilde,target.position[0],target.position[1],diverged,final_distance_to_target,final_s_bar,"
            "max_penetration_ratio,max_step,min_step,newton_iterations,reached,rejected_steps,steps,tip[0],tip[1],"
            "warnings");
  const char* const points[] = {"20,0.1,0.08,0,", "20,0.12,0.06,0,", "40,0.1,0.08,0,", "40,0.12,0.06,0,"};
  std::vector<double> distance;
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(rows[i + 1].rfind(points[i], 0), 0u) << rows[i + 1];
    distance.push_back(std::stod(rows[i + 1].substr(std::string(points[i]).size())));
  }
  EXPECT_LT(distance[2], distance[0]);
  EXPECT_LT(distance[3], distance[1]);
  const auto alone = RunShell(kOctoarm +
                              " simulate --quiet data/scenarios/bend_formation.json --set time.duration=0.5 "
                              "--set control.mu_tilde=40 --set 'target.position=[0.12,0.06]' --out " +
                              (dir.path() / "alone").string());
  ASSERT_EQ(alone.exit_code, 0) << alone.output;
  const auto summary = nlohmann::json::parse(std::ifstream(dir.path() / "alone" / "simulation.json"))["summary"];
  EXPECT_EQ(distance[3], summary["final_distance_to_target"].get<double>());
  EXPECT_NE(rows[4].find("," + std::to_string(summary["steps"].get<int>()) + ","), std::string::npos);

  const auto plan = RunShell(kOctoarm + kSweep + " --plan");
  EXPECT_EQ(plan.output, "{\"points\":4,\"simulated_seconds\":2.0}\n");
}

// Batches joined are the whole grid run at once, byte for byte; a batch out
// of order, a missing one or a slice outside the grid is refused.
TEST(CliSweep, BatchesGatherIntoTheWholeGrid) {
  testing::TempDir dir;
  const std::string whole = (dir.path() / "whole").string(), first = (dir.path() / "first").string(),
                    rest = (dir.path() / "rest").string(), joined = (dir.path() / "joined").string();
  ASSERT_EQ(RunShell(kOctoarm + kSweep + " --jobs 1 --out " + whole).exit_code, 0);
  ASSERT_EQ(RunShell(kOctoarm + kSweep + " --points 0:1 --out " + first).exit_code, 0);
  ASSERT_EQ(RunShell(kOctoarm + kSweep + " --points 1:4 --out " + rest).exit_code, 0);
  const auto gathered =
      RunShell(kOctoarm + kSweep + " --gather " + first + "/sweep.csv " + rest + "/sweep.csv --out " + joined);
  ASSERT_EQ(gathered.exit_code, 0) << gathered.output;
  EXPECT_EQ(ReadText(joined + "/sweep.csv"), ReadText(whole + "/sweep.csv"));

  const auto swapped = RunShell(kOctoarm + kSweep + " --gather " + rest + "/sweep.csv " + first + "/sweep.csv");
  EXPECT_EQ(swapped.exit_code, 1);
  EXPECT_EQ(swapped.output.rfind("error: " + rest + "/sweep.csv:2: expected point 0 (20,0.1,0.08), got '20,0.12,", 0),
            0u)
      << swapped.output;
  const auto missing = RunShell(kOctoarm + kSweep + " --gather " + first + "/sweep.csv");
  EXPECT_EQ(missing.output, "error: --gather: 1 of the grid's 4 points in the files given\n");
  const auto outside = RunShell(kOctoarm + kSweep + " --points 3:5");
  EXPECT_EQ(outside.exit_code, 1);
  EXPECT_EQ(outside.output, "error: --points 3:5: expected I:J with 0 <= I < J <= 4 (the grid's points)\n");
}

TEST(CliSweep, BadValuesNameTheField) {
  auto error = [](const std::string& sweep) {
    return RunShell(kOctoarm + " sweep data/scenarios/bend_formation.json --sweep '" + sweep + "'").output;
  };
  EXPECT_EQ(error("target.position=[0.1,x];[0.1,0.2]"),
            "error: --sweep target.position: a vector is [number, number, ...], got '[0.1,x]'\n");
  EXPECT_EQ(error("target.position=[0.1,0.08];0.3"),
            "error: --sweep target.position: every value must have the shape of the first ('[0.1,0.08]'), got "
            "'0.3'\n");
  EXPECT_EQ(error("control.mu_tilde=20,-1"), "error: --set control.mu_tilde: must be >= 0, got -1\n");
}

// index.html plots a sweep.csv beside it; a figure it does not hold is named.
TEST(CliIndex, PlotsTheSweepBesideTheSessions) {
  testing::TempDir dir;
  ASSERT_EQ(RunShell(kOctoarm + kSweep + " --out " + dir.path().string()).exit_code, 0);
  const auto index = RunShell(kOctoarm + " index --quiet " + dir.path().string());
  ASSERT_EQ(index.exit_code, 0) << index.output;
  const std::string page = ReadText(dir.path() / "index.html");
  EXPECT_NE(page.find("octoarm: 0 sessions"), std::string::npos);
  EXPECT_NE(page.find("<h2>Sweep</h2>"), std::string::npos);
  EXPECT_NE(page.find("final_distance_to_target over control.mu_tilde"), std::string::npos);
  EXPECT_NE(page.find("target.position[0] = 0.12, target.position[1] = 0.06"), std::string::npos);
  const auto bad = RunShell(kOctoarm + " index " + dir.path().string() + " --sweep-figure speed");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_EQ(bad.output.rfind("error: " + (dir.path() / "sweep.csv").string() +
                                 ": no column 'speed' to plot (the header: control.mu_tilde,",
                             0),
            0u)
      << bad.output;
}

}  // namespace
}  // namespace octoarm
