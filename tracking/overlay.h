#pragma once
// Tracking-internal: overlay.mp4, each frame with the
// mask outline, the centerline, the marks and the frame number, for a
// person to check the tracking at a glance.

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

#include "core/centerline.h"

namespace octoarm::tracking {

// Draws the overlay of one frame: outline green (red when not ok), the
// centerline yellow with the base as a cyan dot, marks magenta with their
// ids, the frame number and status top left. `image` empty: a black frame.
cv::Mat DrawOverlay(const cv::Mat& image, cv::Size size, const TrackedFrame& frame,
                    const std::vector<std::vector<cv::Point>>& outline);

class OverlayWriter {
 public:
  // Throws InputError naming `path` when the writer cannot be opened.
  OverlayWriter(const std::string& path, double fps, cv::Size size, const std::string& codec);
  void Write(const cv::Mat& image, const TrackedFrame& frame, const std::vector<std::vector<cv::Point>>& outline);
  int frames_written() const { return frames_written_; }

 private:
  cv::VideoWriter writer_;
  cv::Size size_;
  int frames_written_ = 0;
};

}  // namespace octoarm::tracking
