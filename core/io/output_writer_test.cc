#include "core/io/output_writer.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/version.h"
#include "tests/testing/temp_dir.h"

namespace octoarm::io {
namespace {

using octoarm::testing::TempDir;

std::string ReadAll(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

TEST(Sha256, MatchesTheFipsTestVectors) {
  // FIPS 180-2 appendix B.1 and the empty message.
  EXPECT_EQ(Sha256OfBytes("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Sha256OfBytes(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  TempDir dir;
  EXPECT_EQ(Sha256OfFile(dir.Write("abc.txt", "abc")), Sha256OfBytes("abc"));
}

TEST(DescribeInput, FolderHashChangesWithAnyFile) {
  TempDir dir;
  dir.Write("session/a.txt", "1");
  dir.Write("session/b/c.txt", "2");
  const InputRecord before = DescribeInput(dir.path() / "session");
  dir.Write("session/b/c.txt", "3");
  const InputRecord after = DescribeInput(dir.path() / "session");
  EXPECT_NE(before.sha256, after.sha256);
  EXPECT_EQ(before.sha256.size(), 64u);
}

TEST(WriteJsonOutput, StampsSchemaVersionAndInputs) {
  TempDir dir;
  const std::string input = dir.Write("scenario.json", "{}");
  const auto out = dir.path() / "out" / "simulation.json";  // the folder is created
  WriteJsonOutput(out, "simulation", {{"summary", {{"steps", 3}}}}, {DescribeInput(input)});
  const nlohmann::json written = nlohmann::json::parse(ReadAll(out));
  EXPECT_EQ(written["schema"], "octoarm.simulation/1");
  EXPECT_EQ(written["octoarm_version"], Version());
  EXPECT_EQ(written["inputs"][0]["path"], input);
  EXPECT_EQ(written["inputs"][0]["sha256"], "44136fa355b3678a1146ad16f7e8649e94fb4fc21fe77e8310c060f61caaff8a");
  EXPECT_EQ(written["summary"]["steps"], 3);
}

TEST(WriteJsonOutput, RefusesNonFiniteNumbersAndKeepsTheOldFile) {
  TempDir dir;
  const auto out = dir.path() / "result.json";
  WriteJsonOutput(out, "simulation", {{"value", 1.0}}, {});
  const std::string old_contents = ReadAll(out);
  try {
    WriteJsonOutput(out, "simulation", {{"frames", {{{"x", {0.0, std::nan("")}}}}}}, {});
    FAIL() << "expected a refusal";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "refusing to write a non-finite number at frames[0].x[1]");
  }
  EXPECT_EQ(ReadAll(out), old_contents);
}

TEST(WriteFileAtomic, FailedWriteLeavesTheOldFileIntactAndNoTemporary) {
  TempDir dir;
  const auto folder = dir.path() / "locked";
  std::filesystem::create_directories(folder);
  const auto file = folder / "out.json";
  WriteFileAtomic(file, "old");
  // A folder nobody may write into makes the temporary file impossible (root
  // bypasses permissions, so /dev/full is used below as well).
  chmod(folder.c_str(), 0500);
  const bool permissions_enforced = access(folder.c_str(), W_OK) != 0;
  if (permissions_enforced) {
    EXPECT_THROW(WriteFileAtomic(file, "new"), std::runtime_error);
  }
  chmod(folder.c_str(), 0700);
  EXPECT_EQ(ReadAll(file), "old");

  // Renaming over a non-empty folder fails after the temporary was written:
  // the target stays as it was and the temporary is cleaned up.
  const auto blocker = dir.path() / "blocker";
  std::filesystem::create_directories(blocker / "child");
  try {
    WriteFileAtomic(blocker, "data");
    FAIL() << "rename over a folder must fail";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot replace the file"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(std::filesystem::is_directory(blocker / "child"));
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
    EXPECT_NE(entry.path().filename().string().rfind(".blocker.", 0), 0u) << "temporary left behind: " << entry.path();
  }
}

TEST(AtomicFile, AFileAbandonedHalfwayLeavesTheOldOneAndNoTemporary) {
  TempDir dir;
  const auto file = dir.path() / "frames.json";
  WriteFileAtomic(file, "old");
  {
    AtomicFile partial(file);
    for (int chunk = 0; chunk < 4; ++chunk) {
      partial.text.append(300000, 'x');  // more than a chunk: written out to the temporary
      partial.Spill();
    }
  }  // destroyed without Commit(), as when an exception unwinds the writer
  EXPECT_EQ(ReadAll(file), "old");
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir.path())) ++entries;
  EXPECT_EQ(entries, 1u);

  AtomicFile whole(file);
  for (int chunk = 0; chunk < 4; ++chunk) {
    whole.text.append(300000, 'y');
    whole.Spill();
  }
  whole.Commit();
  EXPECT_EQ(ReadAll(file), std::string(1200000, 'y'));
}

TEST(WriteFileAtomic, ReplacesContentsCompletely) {
  TempDir dir;
  const auto file = dir.path() / "f.txt";
  WriteFileAtomic(file, std::string(100000, 'a'));
  WriteFileAtomic(file, "short");
  EXPECT_EQ(ReadAll(file), "short");
}

// The writer's own serialiser reads back as the value it wrote: floats stay
// floats, strings are escaped; with significant digits, numbers are rounded.
TEST(DumpJson, ReadsBackAsTheValue) {
  const nlohmann::json value = {
      {"a", {0.1, 3.0, 1e-5, -2.5e20, 123456789012.0, 7}}, {"b \"q\"", "line\nnext"}, {"c", nullptr}, {"d", true}};
  const std::string text = DumpJson(value);
  EXPECT_EQ(nlohmann::json::parse(text), value);
  EXPECT_EQ(text, value.dump());
  EXPECT_EQ(DumpJson(nlohmann::json::array({0.123456789, 2.0}), 4), "[0.1235,2.0]");
}

}  // namespace
}  // namespace octoarm::io
