#pragma once
// Tracking-internal: the arm's base over the video. The first pass seeds
// every frame at the base marks (when session.json holds the base free and
// marks give it) or at base_px. When the base moves (session.json says so,
// or under auto base_px lies off the arm's proximal axis), further passes
// seed every frame at the base ends the previous pass tracked, while each
// tracks more frames; the chosen pass keeps the first pass's frames it lost,
// its base ends that jump off their neighbours' path are not ok, and its
// unmeasured bases are filled in time.

#include <Eigen/Core>
#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/frame_spool.h"
#include "core/session.h"
#include "tracking/tracker.h"
#include "tracking/tracking.h"

namespace octoarm::tracking {

// The reason's category for the summary: the text before any ':' or '(' detail.
std::string ReasonKey(const std::string& reason);

// What a pass keeps of each frame in memory: the frame itself goes to the
// pass's spool, these few numbers decide the base passes and fill the bases.
struct FrameFacts {
  int index = 0;
  bool ok = false;
  bool arm_lost = false;  // not ok: no arm at the base.
  std::optional<Eigen::Vector2d> tracked_base_px;
  double tracked_base_radius_px = 0;
  std::optional<double> base_axis_offset_px;  // the seed's distance from the arm's proximal axis.
  Eigen::Vector2d base_px = Eigen::Vector2d::Zero();
  std::string base_source;
  std::string reason_key;  // ReasonKey of a frame not ok.
  bool tip_cut = false;
  bool decode_error = false;
};

// One pass over the video: its frames (pixels) on disk, their facts, and
// the summary's counts.
struct Pass {
  std::shared_ptr<TrackedFrameSpool> frames = std::make_shared<TrackedFrameSpool>();
  std::vector<FrameFacts> facts;
  TrackingSummary summary;
};

// One pass over the video with the bases `seed_of` gives (by frame index),
// its overlay written to `overlay_path` (empty: none).
using PassRunner = std::function<Pass(const std::function<BaseSeed(int)>& seed_of, const std::string& overlay_path)>;

// The marker ids whose arc length is 0: marks of the base.
std::set<int> BaseMarkers(const Session& session);

// The passes `run_pass` makes for the session's base, and the chosen pass's
// frames as they are written: filled bases, in lab metres. The summary is
// the chosen pass's with the base's decision, sources and direction; its
// pass count, times and rates are the caller's. `image` is the video's size.
TrackedVideo TrackBase(const Session& session, const MarkerTable* marks, const std::set<int>& base_markers,
                       const TrackingOptions& options, cv::Size image, const std::string& overlay_path,
                       const PassRunner& run_pass);

// TrackBase's steps.

// The least-squares line in time through (frame index, position) points,
// at `index`; none when the points span a single frame.
std::optional<Eigen::Vector2d> LineInTime(const std::vector<std::pair<int, Eigen::Vector2d>>& points, int index);

// Bases measured in some frames, by frame index; At() fills the others:
// linear in time between the measured frames around, held at the ends.
class BaseTrack {
 public:
  void Add(int index, const Eigen::Vector2d& base_px) { points_.emplace_back(index, base_px); }
  bool empty() const { return points_.empty(); }
  std::size_t size() const { return points_.size(); }

  // Requires !empty(); the frames added in increasing index.
  Eigen::Vector2d At(int index) const;

  // As At, but past the first and last measured frames the base goes on at
  // the velocity of the line through the 5 measured nearest the end: a pass
  // seeded so reaches the frames a moving base has carried out of the
  // component search radius, where a held base would not.
  Eigen::Vector2d Extrapolated(int index) const;

 private:
  std::vector<std::pair<int, Eigen::Vector2d>> points_;
};

// What the pass at the session's base (every frame seeded at base_px) says
// of the base: how far base_px lies from the arm's proximal axis, as the
// largest median over 5 ok frames in a row, against the arm's radius there
// (the median over the ok frames); whether some frame found no arm there.
struct AxisEvidence {
  int frames = 0;  // ok frames with a measured axis.
  double displacement_px = 0;
  double radius_px = 0;
  bool lost = false;
};

AxisEvidence AxisEvidenceOf(const Pass& pass);

// The base moves beyond doubt when base_px lies farther than one arm radius
// from the arm's axis in 5 ok frames in a row: then it lies off the arm. A
// base on the arm's root lies on that axis whatever the shape of its end
// (within a pixel or two on the rendered cut, round, mantle and image-edge
// ends), and a frame that finds no arm at base_px says nothing by itself.
bool AxisShowsMotion(const AxisEvidence& evidence);

// Frames whose base was not measured (no mark, and not ok with a tracked
// base end) get it from the measured frames: linear in time between them,
// held at the ends. Relabels the facts; returns the measured bases.
BaseTrack FillBases(std::vector<FrameFacts>& facts);

// A later pass's frames with the first pass's in their place where the first
// tracked a frame ok at base_px, its arm's axis within one radius of it, and
// the later pass did not: a decision that the base moves never costs such a
// frame. Returns the replacements by position; updates `later`'s facts and counts.
std::map<std::size_t, TrackedFrame> KeepFramesOfTheFirstPass(const Pass& first, Pass& later);

// The reason of a frame whose tracked base end leaves its neighbours' path.
inline constexpr char kBaseJumpReason[] = "base end off its neighbours' path";

// A tracked base end that leaves the path of its neighbours' ends: farther
// than 6 of their scatters (and a pixel) from the line in time through the 3
// measured frames on each side, the scatter being the video's median such
// distance (a Rayleigh median, 1.18 scatters). A base carried by a body moves
// smoothly at frame rates; a measured end that jumps off that path is the
// detector's miss (a root that curves where it leaves a mantle), and its
// frame is not ok rather than measured from the wrong point. Returns the
// reasons by position.
std::map<std::size_t, std::string> BaseJumps(const std::vector<FrameFacts>& facts);

// `jumps`' frames not ok in the facts and the counts.
void MarkBaseJumps(const std::map<std::size_t, std::string>& jumps, Pass& pass);

}  // namespace octoarm::tracking
