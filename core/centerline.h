#pragma once
// What tracking hands to reconstruction: per video frame the arm's ordered
// centerline (base to tip) and the marks seen in it (SPEC.md tracking.json).

#include <Eigen/Core>
#include <string>
#include <vector>

namespace octoarm {

// A mark in one frame, in both frames of reference.
struct FrameMark {
  int marker = 0;  // id, base (0) to tip.
  Eigen::Vector2d position_px = Eigen::Vector2d::Zero();
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();  // lab frame
  double likelihood = 1.0;
};

struct TrackedFrame {
  int index = 0;       // frame number in the video.
  double t_s = 0.0;    // index / fps.
  bool ok = false;     // false: later stages skip this frame.
  std::string reason;  // why not ok ("arm not found", "touches the image border", ...).
  // Ordered base to tip, uniformly resampled in arc length.
  std::vector<Eigen::Vector2d> centerline_px;
  std::vector<Eigen::Vector2d> centerline_m;  // the same points, lab frame.
  std::vector<FrameMark> marks;
  // The arm's base in this frame [px] (the centerline starts there when
  // the frame is ok), and how it was found: "session" (the session's
  // base_px), "mark" (the mark at arc length 0), "tracked" (the tracked
  // base end of the arm) or "filled" (in time from the measured frames).
  Eigen::Vector2d base_px = Eigen::Vector2d::Zero();
  std::string base_source;
  // Pixels of arc length the in-order tip check cut from this frame's
  // tracked tip (longer than its neighbours allowed); 0: untouched.
  double tip_cut_px = 0.0;
};

struct CenterlineTrack {
  double fps = 0.0;
  std::vector<TrackedFrame> frames;
};

}  // namespace octoarm
