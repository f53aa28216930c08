#pragma once
// Tracking-internal: one frame from pixels to a TrackedFrame (pixels only;
// TrackArm converts to metres once the base direction is known).

#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "core/centerline.h"
#include "core/session.h"
#include "tracking/centerline_extractor.h"
#include "tracking/segmenter.h"
#include "tracking/video_source.h"

namespace octoarm::tracking {

struct FrameOutput {
  TrackedFrame frame;                           // centerline_m and marks' position_m not yet set.
  cv::Mat image;                                // the decoded frame, kept for the overlay (empty when not needed).
  std::vector<std::vector<cv::Point>> outline;  // mask outline, frame pixels.
  std::optional<double> threshold;              // the frame's difference threshold, when it was segmented.
};

class FrameTracker {
 public:
  FrameTracker(const Segmenter& segmenter, const Eigen::Vector2d& base_px, const CenterlineOptions& options)
      : segmenter_(segmenter), base_px_(base_px), options_(options) {}

  // Thread-safe. `marks` are this frame's marks; `t_s` its time.
  FrameOutput Track(const VideoFrame& frame, double t_s, const std::vector<Mark>& marks, bool keep_image) const;

 private:
  const Segmenter& segmenter_;
  Eigen::Vector2d base_px_;
  CenterlineOptions options_;
};

}  // namespace octoarm::tracking
