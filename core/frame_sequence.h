#pragma once
// Frames in order that need not be in memory: a stage's result replayed
// from where it keeps it (a vector, a spool file, states it turns into
// frames on the way), as often as a writer needs, one frame alive at a time.
// This is how a long recording's frames reach the output files with memory
// flat in the number of frames.

#include <cstddef>
#include <functional>
#include <utility>
#include <vector>

namespace octoarm {

template <typename Frame>
class FrameSequence {
 public:
  // Called with each frame's position in the sequence (0, 1, ...) and the frame.
  using Visit = std::function<void(std::size_t, const Frame&)>;
  using Replay = std::function<void(const Visit&)>;

  FrameSequence() = default;
  // `replay` calls its argument once per frame, `size` frames, in order.
  FrameSequence(std::size_t size, Replay replay) : size_(size), replay_(std::move(replay)) {}

  // The frames of `frames`, which must outlive the sequence.
  static FrameSequence Of(const std::vector<Frame>& frames) {
    return FrameSequence(frames.size(), [&frames](const Visit& visit) {
      for (std::size_t k = 0; k < frames.size(); ++k) visit(k, frames[k]);
    });
  }

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  void ForEach(const Visit& visit) const {
    if (replay_) replay_(visit);
  }

 private:
  std::size_t size_ = 0;
  Replay replay_;
};

}  // namespace octoarm
