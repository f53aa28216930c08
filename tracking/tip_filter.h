#pragma once
// Tracking-internal: the one in-order step after the parallel per-frame
// work. A frame's tip can run into something joined to it for that frame
// only (a compression trail behind a fast tip, a speck, a passing particle)
// that its own pixels cannot tell from the arm. Its neighbours can: the
// arm's length changes smoothly in time, so a length that exceeds what the
// two frames on either side predict (by more than the video's own length
// noise) is cut back to the prediction. Shorter tips are left alone (a tip
// lost for a frame has nothing to be restored from).

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "tracking/tracking.h"

namespace octoarm::tracking {

// Lengths go in in frame order; each frame's decision comes out once the
// two frames after it are in (or at the end).
class TipFilter {
 public:
  static constexpr int kLookahead = 2;
  // Decisions wait (at the start) until this many frames give the noise.
  static constexpr std::size_t kMinDeviations = 5;
  // ...but never more than this many frames wait (a video whose first
  // frames have no centerline would otherwise hold them all).
  static constexpr std::size_t kMaxWaiting = 16;

  explicit TipFilter(const TipFilterOptions& options) : options_(options) {}

  // The next frame's centerline length [px]; NaN for a frame without one.
  void Add(double length_px);
  // The oldest undecided frame's final length (NaN stays NaN), once it has
  // kLookahead successors and kMinDeviations frames measured the noise (or
  // kMaxWaiting frames wait), or `at_end`; nullopt while it must wait.
  std::optional<double> Decide(bool at_end);

  int trimmed() const { return trimmed_; }

 private:
  TipFilterOptions options_;
  std::vector<double> lengths_;     // per frame: final once decided, raw after.
  std::vector<double> raw_;         // per frame, as added.
  std::vector<double> deviations_;  // from the nearest pair prediction, in units of one length's noise.
  std::size_t next_ = 0;           // the oldest undecided frame.
  int trimmed_ = 0;
};

// Arc length of a polyline.
double PolylineLength(const std::vector<Eigen::Vector2d>& polyline);
// The polyline cut at arc length `length` from its start, resampled to its
// former number of points (uniform in arc length).
std::vector<Eigen::Vector2d> CutPolyline(const std::vector<Eigen::Vector2d>& polyline, double length);

}  // namespace octoarm::tracking
