// The bad-input corpus (tests/bad_inputs/, docs/reliability.md): each case
// folder holds its input files and a case.json with the command line, the
// exit status and the exact stderr. The case runs in a fresh copy of its
// folder (so messages name short relative paths and nothing is written
// into the tree), with the files of `copy` added from the repository. An
// accepted input (a byte order mark, CRLF lines) expects exit 0 and an empty
// stderr; `min_memory_gib` skips a case on a smaller machine.
//
//   {"what": "a negative rod length", "args": ["validate", "scenario.json"],
//    "exit": 1, "stderr": "error: scenario.json: rod.length: must be > 0, got -0.2",
//    "copy": {"video.mp4": "data/sessions/clean/video.mp4"}}

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tests/testing/temp_dir.h"

namespace octoarm {
namespace {

namespace fs = std::filesystem;

const fs::path kCorpus = OCTOARM_BAD_INPUTS;
const fs::path kRoot = OCTOARM_SOURCE_ROOT;
const std::string kOctoarm = OCTOARM_BINARY;

std::string ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::vector<std::string> CaseNames() {
  std::vector<std::string> names;
  for (const fs::directory_entry& entry : fs::directory_iterator(kCorpus)) {
    if (fs::exists(entry.path() / "case.json")) names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::string Quote(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) {
    if (c == '\'') {
      quoted += "'\\''";
    } else {
      quoted += c;
    }
  }
  quoted += '\'';
  return quoted;
}

class BadInput : public ::testing::TestWithParam<std::string> {};

TEST_P(BadInput, ExitsWithItsStatusAndItsOneLine) {
  const fs::path source = kCorpus / GetParam();
  const nlohmann::json spec = nlohmann::json::parse(ReadText(source / "case.json"));
  // A message that quotes the 8 GiB limit holds on machines of 16 GiB or more
  // (below, the limit is half the memory).
  const double memory_gib = static_cast<double>(sysconf(_SC_PHYS_PAGES)) * sysconf(_SC_PAGE_SIZE) / (1 << 30);
  if (memory_gib < spec.value("min_memory_gib", 0.0)) GTEST_SKIP() << "needs " << spec["min_memory_gib"] << " GiB";
  const octoarm::testing::TempDir scratch;  // removed however the test ends
  const fs::path work = scratch.path() / GetParam();
  fs::copy(source, work, fs::copy_options::recursive);
  fs::remove(work / "case.json");
  const nlohmann::json copy = spec.value("copy", nlohmann::json::object());
  for (auto it = copy.begin(); it != copy.end(); ++it) {
    const fs::path to = work / it.key();
    fs::create_directories(to.parent_path());
    fs::copy_file(kRoot / it.value().get<std::string>(), to, fs::copy_options::overwrite_existing);
  }
  std::string command = "cd " + Quote(work.string()) + " && " + Quote(kOctoarm);
  for (const nlohmann::json& arg : spec.at("args")) {
    command += ' ';
    command += Quote(arg.get<std::string>());
  }
  command += " >stdout.txt 2>stderr.txt </dev/null";
  const int status = std::system(command.c_str());
  const int exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  const std::string err = ReadText(work / "stderr.txt");
  EXPECT_EQ(exit_code, spec.at("exit").get<int>()) << spec.value("what", std::string()) << "\nstderr:\n" << err;
  // One line, or nothing for an input that is accepted.
  const std::string expected = spec.at("stderr").get<std::string>();
  EXPECT_EQ(err, expected.empty() ? "" : expected + "\n") << spec.value("what", std::string());
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadInput, ::testing::ValuesIn(CaseNames()),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

}  // namespace
}  // namespace octoarm
