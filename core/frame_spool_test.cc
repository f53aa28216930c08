#include "core/frame_spool.h"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <stdexcept>

#include "tests/testing/temp_dir.h"

namespace octoarm {
namespace {

TrackedFrame Frame(int index) {
  TrackedFrame frame;
  frame.index = index;
  frame.t_s = index / 30.0;
  frame.ok = index % 2 == 0;
  frame.reason = frame.ok ? "" : "arm not found: frame " + std::to_string(index);
  for (int k = 0; k <= index % 5; ++k) {
    frame.centerline_px.emplace_back(200.0 + k + index * 1e-3, 390.0 - k / 3.0);
    frame.centerline_m.emplace_back(k * 0.005, -k * 1.0 / 7.0);
  }
  if (index % 3 == 0) frame.marks = {{2, {205, 389.25}, {0.0025, 1.0 / 3.0}, 0.875}};
  frame.base_px = {200.5, 390.0 + index};
  frame.base_source = index % 4 ? "tracked" : "filled";
  frame.tip_cut_px = index * 0.5;
  return frame;
}

void ExpectSame(const TrackedFrame& a, const TrackedFrame& b) {
  EXPECT_EQ(a.index, b.index);
  EXPECT_EQ(a.t_s, b.t_s);
  EXPECT_EQ(a.ok, b.ok);
  EXPECT_EQ(a.reason, b.reason);
  EXPECT_EQ(a.centerline_px, b.centerline_px);
  EXPECT_EQ(a.centerline_m, b.centerline_m);
  ASSERT_EQ(a.marks.size(), b.marks.size());
  for (std::size_t k = 0; k < a.marks.size(); ++k) {
    EXPECT_EQ(a.marks[k].marker, b.marks[k].marker);
    EXPECT_EQ(a.marks[k].position_px, b.marks[k].position_px);
    EXPECT_EQ(a.marks[k].position_m, b.marks[k].position_m);
    EXPECT_EQ(a.marks[k].likelihood, b.marks[k].likelihood);
  }
  EXPECT_EQ(a.base_px, b.base_px);
  EXPECT_EQ(a.base_source, b.base_source);
  EXPECT_EQ(a.tip_cut_px, b.tip_cut_px);
}

TEST(TrackedFrameSpool, FramesReadBackExactlyOnEveryReplayAndAfterMoreAreAdded) {
  TrackedFrameSpool spool;
  for (int index = 0; index < 40; ++index) spool.Add(Frame(index));
  for (int replay = 0; replay < 2; ++replay) {
    int next = 0;
    spool.Frames().ForEach([&](std::size_t k, const TrackedFrame& frame) {
      EXPECT_EQ(k, static_cast<std::size_t>(next));
      ExpectSame(frame, Frame(next++));
    });
    EXPECT_EQ(next, 40);
  }
  spool.Add(Frame(40));
  EXPECT_EQ(spool.Frames().size(), 41u);
  int count = 0;
  spool.Frames().ForEach([&](std::size_t, const TrackedFrame& frame) { ExpectSame(frame, Frame(count++)); });
  EXPECT_EQ(count, 41);
}

TEST(TrackedFrameSpool, LeavesNoFileInTheTemporaryDirectory) {
  octoarm::testing::TempDir dir;
  const char* saved = std::getenv("TMPDIR");
  const std::string restore = saved ? saved : "";
  setenv("TMPDIR", dir.path().c_str(), 1);
  {
    TrackedFrameSpool spool;
    spool.Add(Frame(1));
    EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
  }
  setenv("TMPDIR", (dir.path() / "missing").c_str(), 1);
  EXPECT_THROW(TrackedFrameSpool(), std::exception);
  if (saved) {
    setenv("TMPDIR", restore.c_str(), 1);
  } else {
    unsetenv("TMPDIR");
  }
}

}  // namespace
}  // namespace octoarm
