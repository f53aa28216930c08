#pragma once
// Tracked frames kept on disk instead of in memory while a stage needs them
// again (the tracker's passes, reconstruction's passes over a track): an
// unlinked temporary file in the temporary directory ($TMPDIR, else /tmp),
// gone with the process however it ends. Frames read back exactly as added.

#include <cstddef>
#include <cstdio>
#include <memory>
#include <string>

#include "core/centerline.h"
#include "core/frame_sequence.h"

namespace octoarm {

class TrackedFrameSpool {
 public:
  // Throws std::runtime_error naming the directory when no file can be made there.
  TrackedFrameSpool();
  ~TrackedFrameSpool();
  TrackedFrameSpool(TrackedFrameSpool&&) noexcept;
  TrackedFrameSpool& operator=(TrackedFrameSpool&&) noexcept;

  void Add(const TrackedFrame& frame);
  std::size_t size() const { return size_; }
  // The frames added, in order, read back from the file on each replay;
  // the spool must outlive the sequence, and no frame may be added during a replay.
  FrameSequence<TrackedFrame> Frames() const;

 private:
  struct File;
  std::unique_ptr<File> file_;
  std::size_t size_ = 0;
};

}  // namespace octoarm
