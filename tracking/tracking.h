#pragma once
// The tracking stage: a session's video -> the arm's ordered
// centerline in every frame (core/centerline.h). One entry point, TrackArm;
// OpenCV stays behind this header.
//
// Per frame: background subtraction with illumination normalisation,
// Otsu binarization, the connected component at the base with its holes
// filled, Zhang-Suen / Guo-Hall thinning into a skeleton graph, the base-to-tip path that
// best agrees with the frame's marks (without marks: the longest geodesic
// from the base), spurs pruned, ends recovered, sub-pixel refinement across
// the mask, uniform resampling, and pixels -> lab metres by core/camera.h.

#include <Eigen/Core>
#include <functional>
#include <map>
#include <optional>
#include <string>

#include "core/centerline.h"
#include "core/check.h"
#include "core/frame_sequence.h"
#include "core/session.h"

namespace octoarm::tracking {

struct SegmenterOptions {
  // Frames sampled evenly over the range to estimate the background when the
  // session has no background image.
  int background_samples = 31;
  // Scale every frame to the background's brightness before differencing, so
  // a global illumination change (flicker) does not flood the mask.
  bool normalize_illumination = true;
  // Side [px] of the Gaussian kernel that smooths the difference image (odd; 1: none).
  int blur_px = 3;
  // The threshold is Otsu's, or lower when the background class below it is
  // tight: this many of its standard deviations above its mean.
  double noise_sigmas = 5.0;
  // Radius, as a fraction of the image diagonal, within which the component
  // nearest to the base is taken as the arm.
  double base_search_fraction = 0.03;
  // Without a background image and with none to estimate (a still
  // photograph, or an arm that holds still): GrabCut iterations of each
  // frame's colour model of arm and scene.
  int colour_model_iterations = 3;

  void Check(const OptionsCheck& check) const;
};

enum class ThinningMethod { kZhangSuen, kGuoHall };

struct CenterlineOptions {
  ThinningMethod thinning = ThinningMethod::kZhangSuen;
  // End branches shorter than this many local radii (the distance transform
  // at their junction) are thinning artefacts and pruned.
  double spur_radii = 2.0;
  // The tip lies this many local radii inside the arm's end. The end is
  // where the ridge of the difference image, followed past the skeleton,
  // falls to half the arm's contrast there; the radius is the half chord at
  // that level just before the end. A sharply imaged rounded tip is 1, a cut
  // one 0; a tip only a few pixels wide loses part of its cap's contrast to
  // blur and compression, and on rendered 640x480 mp4 its half-contrast end
  // lies about half a radius past the tip (tracking_accuracy_test).
  double tip_inset_radii = 0.5;
  // Points of the output centerline, base to tip, uniform in arc length.
  int points = 101;
  // A mark farther than this many local radii (+1 px for its own placement)
  // from the centerline flags the frame.
  double mark_tolerance_radii = 2.0;
  // Marks below this likelihood (DeepLabCut's pcutoff) are ignored.
  double min_mark_likelihood = 0.6;

  void Check(const OptionsCheck& check) const;
};

// The in-order check of the tips (tracking/tip_filter.h): a frame whose
// centerline is longer than its neighbours predict is cut back.
struct TipFilterOptions {
  bool enabled = true;
  // A length is cut when it exceeds the mean of every symmetric pair of
  // neighbours (at least two pairs) by more than max(floor_px, sigmas *
  // sigma), sigma the robust spread of the lengths' deviations from their
  // neighbours' mean over the latest frames.
  double sigmas = 5.0;
  double floor_px = 2.0;

  void Check(const OptionsCheck& check) const;
};

struct TrackingOptions {
  SegmenterOptions segmenter;
  CenterlineOptions centerline;
  TipFilterOptions tip_filter;
  // Threads that process frames, besides the one that decodes; 0: one per core.
  int threads = 2;
  // Frames in flight (decoded, in processing, waiting for the overlay):
  // bounds memory, with at most 17 more held by the tip check's look-ahead.
  int queue_frames = 8;
  // Called on the tracking thread as each frame is done, in order: `total` is
  // the frames in the range (0 while unknown); the last call has done ==
  // total. Empty: silent.
  std::function<void(int done, int total)> progress;
  // FourCC of overlay.mp4: "mp4v" (MPEG-4 Part 2, fast) or "avc1" (H.264).
  std::string overlay_codec = "mp4v";
  // Under session.json "base": "fixed", a frame whose arm's proximal axis
  // passes farther than this many arm radii from base_px is not ok ("base
  // away from base_px"). (Under "auto" one radius, in 5 ok frames in a row,
  // decides that the base moves: docs/tracking.md.)
  double base_motion_radii = 3.0;
  // At most this many passes over the video for a moving base (the first
  // included): each seeds every frame with the bases the previous measured,
  // carried on at their velocity past the first and last measured frames.
  int base_passes = 2;

  // Throws InputError naming the first field out of its range.
  void Check(const OptionsCheck& check = OptionsCheck("tracking options")) const;
};

// The evidence that decided whether the base moves: session.json's `base`
// ("user"), a base mark ("marks"), the arm's proximal axis against base_px
// ("axis"), or none (no frame measured).
enum class BaseEvidence { kNone, kUser, kMarks, kAxis };

// As tracking.json writes it: "none", "user", "marks" or "axis".
constexpr const char* BaseEvidenceName(BaseEvidence evidence) {
  return evidence == BaseEvidence::kUser    ? "user"
         : evidence == BaseEvidence::kMarks ? "marks"
         : evidence == BaseEvidence::kAxis  ? "axis"
                                            : "none";
}

// How the tracker decided whether the base moves, with its evidence.
struct BaseDecision {
  BaseMode mode = BaseMode::kAuto;  // what session.json asked.
  bool moves = false;
  BaseEvidence test = BaseEvidence::kNone;
  // How far base_px lies from the arm's proximal axis (the largest median
  // over 5 ok frames in a row), and the same in arm radii there.
  double displacement_px = 0;
  double displacement_radii = 0;
};

struct TrackingSummary {
  int frames = 0;     // frames in the track (the range, as decoded).
  int ok_frames = 0;  // frames with ok = true.
  // Frames not ok, by reason (the text before any ':' detail).
  std::map<std::string, int> reasons;
  int decode_errors = 0;   // frames that failed to decode (also in `reasons`).
  int tips_cut = 0;        // ok frames whose tip TipFilterOptions cut back.
  std::string video_kind;  // "video", "folder", "pattern", "tiff" or "image".
  // "session image", "estimated from N frames", or "none: per-frame colour model (GrabCut)".
  std::string background;
  double mean_threshold = 0.0;  // mean Otsu threshold on the difference image [grey levels].
  // The lab x axis in the image: the session's base_direction_px, else +x.
  Eigen::Vector2d base_direction_px = Eigen::Vector2d(1, 0);
  std::string base_direction_source = "image +x";  // "session" or "image +x".
  // Frames by how their base was found (TrackedFrame::base_source).
  std::map<std::string, int> base_sources;
  bool base_moves = false;  // the base was measured in every frame (a base mark, or a base seen to move).
  int passes = 1;           // passes over the video.
  BaseDecision base_decision;
  double wall_seconds = 0.0;
  double frames_per_second = 0.0;  // frames / wall_seconds, decode and overlay included.

  // One line: "tracked 90/90 frames ok in 1.2 s (75 frames/s); background: ...".
  std::string BriefReport() const;
};

struct TrackingResult {
  CenterlineTrack track;
  TrackingSummary summary;
};

// The tracked frames as they are written out, one at a time (with lab
// metres and filled bases), replayed from a temporary file: memory stays
// flat in the number of frames. The sequence owns its storage.
struct TrackedVideo {
  double fps = 0.0;
  FrameSequence<TrackedFrame> frames;
  TrackingSummary summary;
};

// Tracks the arm through `session.video` over `session.frames`. `marks`
// (nullable) are the session's marks (io::LoadMarkers). `overlay_path`
// non-empty: also writes the overlay video there. Throws InputError for bad
// input (unreadable video or background, base outside the image, no fps for
// an image sequence, bad options); a frame that cannot be tracked or
// decoded is a frame with ok = false and a reason, not an exception.
TrackedVideo TrackArmFrames(const Session& session, const MarkerTable* marks, const TrackingOptions& options,
                            const std::string& overlay_path);
// The same, with the frames in memory.
TrackingResult TrackArm(const Session& session, const MarkerTable* marks, const TrackingOptions& options,
                        const std::string& overlay_path);

// Call once, before starting threads that each track a session: OpenCV's
// own threads off for the process (the sessions keep the cores busy). Its
// thread count is process-wide and changing it crashes a parallel_for_
// running in another thread, so tracking then leaves it as it is.
void TrackerThreadsForConcurrentSessions();

}  // namespace octoarm::tracking
