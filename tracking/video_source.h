#pragma once
// Tracking-internal: streams the frames of a session's video in order, one
// at a time, whatever the container: a video file (OpenCV's FFmpeg backend),
// a folder of images (natural order), a printf pattern (img_%04d.png), a
// multi-page TIFF, or one image file (a still photograph: a one-frame clip).
// Frames are never all held in memory.

#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/session.h"

namespace octoarm::tracking {

// One frame of the video. `image` is 8-bit, 1 or 3 channels (BGR); it is
// empty when the frame could not be decoded, and `error` says why.
struct VideoFrame {
  int index = 0;  // frame number in the whole video (not in the range).
  cv::Mat image;
  std::string error;
};

struct VideoInfo {
  std::string path;
  std::string kind;                // "video", "folder", "pattern", "tiff" (multi-page) or "image" (one image file).
  cv::Size size;                   // of the first frame of the range.
  int channels = 0;                // of the first frame: 1 or 3.
  std::optional<double> fps;       // the container's frame rate, when it gives one (image sequences do not).
  std::optional<int> frame_count;  // frames in the whole video, when known.
  int first = 0;                   // first frame of the range.
  std::optional<int> last;         // last frame of the range; nullopt: until the video ends.
};

class VideoSource {
 public:
  // Opens `path` and decodes the first frame of `range` to learn its size.
  // Throws InputError naming the file for a missing, empty, unreadable or
  // truncated video, a range past the end, or frames smaller than 8x8 px.
  static std::unique_ptr<VideoSource> Open(const std::string& path, const FrameRange& range);
  virtual ~VideoSource() = default;

  const VideoInfo& info() const { return info_; }

  // The next frame of the range in order; false when the range is done. A
  // frame that fails to decode comes back with an empty image and `error`.
  virtual bool Next(VideoFrame& frame) = 0;

  // Decodes the frames `indices` (sorted, within the range) with a reader
  // independent of Next(), for background estimation. Frames that fail to
  // decode are left out.
  virtual std::vector<VideoFrame> ReadSample(const std::vector<int>& indices) = 0;

 protected:
  VideoInfo info_;
};

// Sorts file names as a person would: "img2" before "img10".
bool NaturalLess(const std::string& a, const std::string& b);

// Converts any decoded image to 8 bits, 1 or 3 channels (BGR).
cv::Mat ToWorkingImage(const cv::Mat& image);

}  // namespace octoarm::tracking
