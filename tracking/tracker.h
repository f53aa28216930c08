#pragma once
// Tracking-internal: one frame from pixels to a TrackedFrame (pixels only;
// TrackArm converts to metres once the base direction is known).

#include <opencv2/core.hpp>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/centerline.h"
#include "core/session.h"
#include "tracking/centerline_extractor.h"
#include "tracking/segmenter.h"
#include "tracking/video_source.h"

namespace octoarm::tracking {

// Where a frame's base is looked for: the arm is the component there, and
// the centerline starts there or (`track`) at the tracked base end near it.
struct BaseSeed {
  Eigen::Vector2d px = Eigen::Vector2d::Zero();
  bool track = false;
  std::string source;  // TrackedFrame::base_source of a seed the centerline starts at.
};

struct FrameOutput {
  TrackedFrame frame;                              // centerline_m and marks' position_m not yet set.
  std::optional<Eigen::Vector2d> tracked_base_px;  // the tracked base end, when the mask has a skeleton.
  double tracked_base_radius_px = 0;               // the arm's radius there.
  std::optional<double> base_axis_offset_px;       // the seed's distance from the arm's proximal axis.
  cv::Mat image;                                   // the decoded frame, kept for the overlay (empty when not needed).
  std::vector<std::vector<cv::Point>> outline;     // mask outline, frame pixels.
  std::optional<double> threshold;                 // the frame's difference threshold, when it was segmented.
};

class FrameTracker {
 public:
  // `segmenter` looks for the arm at `base_px`; a frame seeded elsewhere
  // gets a segmenter of the same background and `segmenter_options` there.
  // `base_markers`: the marker ids at arc length 0. `fixed_base_radii` > 0:
  // the base holds still (session.json base "fixed"), and a frame whose arm
  // lies farther than that many radii from the seed's axis is not ok.
  FrameTracker(const Segmenter& segmenter, const SegmenterOptions& segmenter_options, const Eigen::Vector2d& base_px,
               const CenterlineOptions& options, std::set<int> base_markers, double fixed_base_radii = 0)
      : segmenter_(segmenter),
        segmenter_options_(segmenter_options),
        base_px_(base_px),
        options_(options),
        base_markers_(std::move(base_markers)),
        fixed_base_radii_(fixed_base_radii) {}

  // Thread-safe. `marks` are this frame's marks; `t_s` its time; `base` where its base is looked for.
  FrameOutput Track(const VideoFrame& frame, double t_s, const std::vector<Mark>& marks, bool keep_image,
                    const BaseSeed& base) const;

 private:
  const Segmenter& segmenter_;
  SegmenterOptions segmenter_options_;
  Eigen::Vector2d base_px_;
  CenterlineOptions options_;
  std::set<int> base_markers_;
  double fixed_base_radii_;
};

// The reason of a frame whose arm has left a base that session.json holds fixed.
inline constexpr char kBaseAwayReason[] = "base away from base_px (base: fixed)";

}  // namespace octoarm::tracking
