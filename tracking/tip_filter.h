#pragma once
// Tracking-internal: the one in-order step after the parallel per-frame
// work. A frame's tip can run into something joined to it for that frame
// only (a compression trail behind a fast tip, a speck, a passing particle)
// that its own pixels cannot tell from the arm. Its neighbours can: the
// arm's length changes smoothly in time, so a length that exceeds what the
// frames on either side predict (by more than the video's own length
// noise) is cut back to the prediction. Shorter tips are left alone (a tip
// lost for a frame has nothing to be restored from).

#include <deque>
#include <optional>
#include <vector>

#include "tracking/tracking.h"

namespace octoarm::tracking {

// Lengths go in in frame order; each frame's decision comes out once the
// kLookahead frames after it are in (or at the end).
class TipFilter {
 public:
  // Frames on either side whose pairs predict a frame's length.
  static constexpr int kLookahead = 3;
  // Decisions wait (at the start) until this many frames give the noise;
  // without them nothing is cut...
  static constexpr std::size_t kMinDeviations = 5;
  // ...but at most kMaxWaiting + 1 frames are held (a video whose first
  // frames have no centerline would otherwise hold them all).
  static constexpr std::size_t kMaxWaiting = 16;
  // The noise is measured over the latest this many frames.
  static constexpr std::size_t kNoiseWindow = 256;
  // MadSigma of the deviations from the nearest of the kLookahead pair
  // means, in units of one length's noise, for white noise (the nearest is
  // narrower than any one pair's sqrt(1.5)); tip_filter_test measures it.
  static constexpr double kNearestDeviationSpread = 0.523;

  explicit TipFilter(const TipFilterOptions& options) : options_(options) {}

  // The next frame's centerline length [px]; nullopt for a frame without one.
  void Add(std::optional<double> length_px);

  // One frame's final length; nullopt for a frame without a centerline.
  struct Decision {
    std::optional<double> length_px;
  };
  // The oldest undecided frame's decision, once it has kLookahead
  // successors and kMinDeviations frames measured the noise (or kMaxWaiting
  // frames wait), or `at_end`; nullopt while it must wait.
  std::optional<Decision> Decide(bool at_end);

  int trimmed() const { return trimmed_; }

 private:
  TipFilterOptions options_;
  std::vector<std::optional<double>> lengths_;  // per frame: final once decided, raw after.
  std::vector<std::optional<double>> raw_;      // per frame, as added.
  std::deque<double> deviations_;               // from the nearest pair's mean [px], latest kNoiseWindow.
  std::size_t next_ = 0;                        // the oldest undecided frame.
  int trimmed_ = 0;
};

}  // namespace octoarm::tracking
