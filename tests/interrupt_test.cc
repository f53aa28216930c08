// Ctrl-C and kill during `octoarm run` on a committed session: at several
// points of the run the process ends with 128 + the signal, leaves no
// temporary or half-written file under --out, keeps every output finished
// before intact, and a following run completes, reusing those outputs, with
// what an uninterrupted run writes.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "tests/testing/run_command.h"
#include "tests/testing/temp_dir.h"
#include "tests/testing/without_timing.h"

extern char** environ;

namespace octoarm {
namespace {

namespace fs = std::filesystem;
const std::string kOctoarm = OCTOARM_BINARY;

// Starts `octoarm run SESSION --out OUT --quiet`, sends `signal_number`
// after `delay` or, when `after_file` is given, as soon as that file
// appears under OUT (a stage just finished), and returns the exit status.
int RunAndInterrupt(const fs::path& session, const fs::path& out, std::chrono::milliseconds delay, int signal_number,
                    const std::string& after_file) {
  std::vector<std::string> args = {kOctoarm, "run", "--quiet", session.string(), "--out", out.string()};
  std::vector<char*> argv;
  for (std::string& arg : args) argv.push_back(arg.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return -2;
  int status = 0;
  if (after_file.empty()) {
    std::this_thread::sleep_for(delay);
  } else {
    while (!fs::exists(out / after_file) && waitpid(pid, &status, WNOHANG) == 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
  kill(pid, signal_number);
  waitpid(pid, &status, 0);
  // Before main installs the handlers (loading the libraries), the signal's
  // default action ends the process, as a shell reports it: 128 + the signal.
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Every regular file under `out`, relative, with its last write time.
std::map<std::string, fs::file_time_type> Files(const fs::path& out) {
  std::map<std::string, fs::file_time_type> files;
  if (!fs::exists(out)) return files;
  for (const auto& entry : fs::recursive_directory_iterator(out)) {
    if (entry.is_regular_file()) files[fs::relative(entry.path(), out).string()] = entry.last_write_time();
  }
  return files;
}

nlohmann::json ReadJson(const fs::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
}

TEST(Interrupt, AKilledRunLeavesNothingPartialAndTheNextRunResumes) {
  testing::TempDir dir;
  const fs::path session = dir.path() / "clean";
  fs::copy("data/sessions/clean", session, fs::copy_options::recursive);
  const fs::path reference = dir.path() / "reference";
  const auto whole = testing::RunShell(kOctoarm + " run --quiet " + session.string() + " --out " + reference.string());
  ASSERT_EQ(whole.exit_code, 0) << whole.output;
  const auto expected = Files(reference);

  int interrupted = 0;
  // At start-up, during tracking, and just after each stage's output appears,
  // by both signals.
  struct Point {
    int delay_ms;
    std::string after_file;
    int signal_number;
  };
  const Point points[] = {{50, "", SIGINT},
                          {400, "", SIGTERM},
                          {0, "clean/tracking.json", SIGINT},
                          {0, "clean/reconstruction.json", SIGTERM},
                          {0, "clean/simulation.json", SIGINT},
                          {0, "clean/comparison.json", SIGTERM}};
  for (const Point& point : points) {
    const std::string at = point.after_file.empty() ? std::to_string(point.delay_ms) + " ms" : point.after_file;
    SCOPED_TRACE("signal " + std::to_string(point.signal_number) + " at " + at);
    const fs::path out = dir.path() / ("out_" + std::to_string(&point - points));
    const int status =
        RunAndInterrupt(session, out, std::chrono::milliseconds(point.delay_ms), point.signal_number, point.after_file);
    // A run that finished before the signal exits 0; one that was stopped, 128 + the signal.
    ASSERT_TRUE(status == 0 || status == 128 + point.signal_number) << "exit status " << status;
    if (status != 0) ++interrupted;
    std::printf("signal %d at %s: exit %d, %zu of %zu files written\n", point.signal_number, at.c_str(), status,
                Files(out).size(), expected.size());
    const auto left = Files(out);
    for (const auto& [file, time] : left) {
      const std::string name = fs::path(file).filename().string();
      EXPECT_NE(name[0], '.') << "temporary left behind: " << file;
      EXPECT_TRUE(expected.count(file)) << "a file an uninterrupted run does not write: " << file;
      if (fs::path(file).extension() == ".json") {
        EXPECT_FALSE(ReadJson(out / file).is_discarded()) << "not whole: " << file;
      }
    }
    // The next run completes, leaves what was finished as it was, and
    // writes what an uninterrupted run writes.
    const auto rerun = testing::RunShell(kOctoarm + " run --quiet " + session.string() + " --out " + out.string());
    ASSERT_EQ(rerun.exit_code, 0) << rerun.output;
    const auto after = Files(out);
    for (const auto& [file, time] : left) {
      // The comparison stage ends with its report.html: without it the stage is redone.
      const bool stage_whole =
          fs::path(file).filename() != "comparison.json" || left.count((fs::path(file).parent_path() / "report.html"));
      if (fs::path(file).extension() == ".json" && stage_whole) {
        EXPECT_EQ(after.at(file), time) << "redone: " << file;
      }
    }
    ASSERT_EQ(after.size(), expected.size());
    for (const auto& [file, time] : expected) {
      ASSERT_TRUE(after.count(file)) << file;
      if (fs::path(file).extension() != ".json") continue;
      EXPECT_EQ(testing::WithoutTiming(ReadJson(out / file)), testing::WithoutTiming(ReadJson(reference / file)))
          << file;
    }
  }
  // The points after a stage's output catch the run mid-way.
  EXPECT_GE(interrupted, 4);
}

}  // namespace
}  // namespace octoarm
