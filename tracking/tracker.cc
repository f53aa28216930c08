#include "tracking/tracker.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <deque>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <opencv2/core/utility.hpp>
#include <optional>
#include <set>
#include <utility>

#include "core/camera.h"
#include "core/error.h"
#include "core/frame_spool.h"
#include "core/limits.h"
#include "core/log/logging.h"
#include "core/parallel.h"
#include "core/polyline.h"
#include "core/statistics.h"
#include "tracking/centerline_extractor.h"
#include "tracking/ordered_parallel_map.h"
#include "tracking/overlay.h"
#include "tracking/tip_filter.h"
#include "tracking/tracking.h"

namespace octoarm::tracking {
namespace {

// The reason's category for the summary: the text before any ':' or '(' detail.
std::string ReasonKey(const std::string& reason) {
  std::string key = reason.substr(0, reason.find_first_of(":("));
  while (!key.empty() && key.back() == ' ') key.pop_back();
  return key;
}

// OpenCV's thread count for the pass, restored after it: the stage runs its
// own threads over frames, and nested parallel_for_ inside each would
// oversubscribe the cores. cv::setNumThreads rebuilds OpenCV's process-wide
// thread arena (TBB's: terminated and initialised again), which crashes a
// parallel_for_ running meanwhile in another thread; so a count already at
// the pass's is left alone, and a caller that runs trackers side by side
// sets it once before they start (TrackerThreadsForConcurrentSessions).
class ScopedOpenCvThreads {
 public:
  explicit ScopedOpenCvThreads(int threads) : saved_(cv::getNumThreads()), threads_(threads) {
    if (threads_ != saved_) cv::setNumThreads(threads_);
  }
  ~ScopedOpenCvThreads() {
    if (threads_ != saved_) cv::setNumThreads(saved_);
  }

 private:
  int saved_, threads_;
};

// Up to `count` frame indices spread evenly over [first, last].
std::vector<int> SampleIndices(int first, int last, int count) {
  std::vector<int> indices;
  const int span = last - first + 1;
  const int n = std::min(count, span);
  for (int k = 0; k < n; ++k) {
    const int index =
        first + static_cast<int>(std::lround(n == 1 ? 0.0 : static_cast<double>(k) * (span - 1) / (n - 1)));
    if (indices.empty() || index != indices.back()) indices.push_back(index);
  }
  return indices;
}

std::string SessionFile(const Session& session) {
  return session.folder.empty() ? "session.json" : session.folder + "/session.json";
}

// The session's video, opened and checked against the session.
struct OpenedVideo {
  std::unique_ptr<VideoSource> source;
  VideoInfo info;
  double fps = 0;
};

OpenedVideo OpenVideo(const Session& session) {
  const std::string session_file = SessionFile(session);
  if (!(session.meters_per_pixel > 0)) throw InputError(session_file, "meters_per_pixel must be > 0");
  OpenedVideo video;
  video.source = VideoSource::Open(session.video, session.frames);
  video.info = video.source->info();
  const Eigen::Vector2d& base_px = session.base_px;
  if (!(base_px.x() >= 0 && base_px.y() >= 0 && base_px.x() <= video.info.size.width - 1 &&
        base_px.y() <= video.info.size.height - 1)) {
    throw InputError(session_file,
                     fmt::format("base_px ({}, {}) lies outside the {}x{} video {}", base_px.x(), base_px.y(),
                                 video.info.size.width, video.info.size.height, session.video));
  }
  video.fps = session.fps.value_or(video.info.fps.value_or(0.0));
  if (!(video.fps > 0)) {
    throw InputError(session_file, "fps is required: the video " + session.video + " does not give a frame rate");
  }
  return video;
}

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

// What tracking `video` implies, refused before the first frame is read:
// in memory, the images of the video's size held at once (the background
// sample, the frames queued and in flight, each with its grey, mask and
// distance images) and a few numbers per frame (FrameFacts); on disk, the
// spools of two passes (each frame's centerline in pixels and its marks;
// counted with room for the metres too, which are made on replay) in the
// temporary directory.
void CheckMemory(const Session& session, const OpenedVideo& video, const TrackingOptions& options) {
  const cv::Size size = video.info.size;
  const double pixels = static_cast<double>(size.width) * size.height;
  const int workers = WorkerCount(options.threads);
  const double images = options.segmenter.background_samples + 2.0 * (options.queue_frames + workers);
  const double image_bytes = images * pixels * (std::max(1, video.info.channels) + 3 * sizeof(float));
  if (const auto excess =
          MemoryExcess(image_bytes, fmt::format("{} frames of {}x{} px in flight", images, size.width, size.height))) {
    throw InputError(session.video, *excess);
  }
  if (!video.info.last) return;
  const double frames = *video.info.last - video.info.first + 1.0;
  if (const auto excess = MemoryExcess(image_bytes + frames * 2 * (sizeof(FrameFacts) + 32),
                                       fmt::format("the facts of {} frames", frames),
                                       "track a shorter range (session.json frames.first, frames.last)")) {
    throw InputError(session.video, *excess);
  }
  const double spool_bytes = 2 * frames * (options.centerline.points * 2 * sizeof(Eigen::Vector2d) + 256.0);
  std::error_code error;
  const std::filesystem::path folder = std::filesystem::temp_directory_path(error);
  const std::filesystem::space_info space = std::filesystem::space(folder, error);
  if (!error && spool_bytes > static_cast<double>(space.available)) {
    throw InputError(session.video,
                     fmt::format("tracking {} frames spools about {:.0f} MiB in {}, which has {:.0f} MiB free: set "
                                 "TMPDIR to a larger disk, or track a shorter range (session.json frames.first, "
                                 "frames.last)",
                                 frames, spool_bytes / (1 << 20), folder.string(),
                                 static_cast<double>(space.available) / (1 << 20)));
  }
}

// The session's image of the empty scene, or one estimated from frames
// spread over the range, or none (empty: the per-frame colour model);
// `description` says which.
cv::Mat Background(const Session& session, OpenedVideo& video, const SegmenterOptions& options,
                   std::string& description) {
  const VideoInfo& info = video.info;
  if (session.background) {
    description = "session image";
    return LoadBackgroundImage(*session.background, info.size, info.channels);
  }
  // An unknown length: sample the first stretch of the video.
  const int last = info.last.value_or(info.first + 10 * options.background_samples);
  std::vector<VideoFrame> sample =
      video.source->ReadSample(SampleIndices(info.first, last, options.background_samples));
  std::vector<cv::Mat> images;
  for (VideoFrame& frame : sample) {
    if (frame.image.channels() != info.channels) continue;
    images.push_back(std::move(frame.image));
  }
  if (images.empty()) throw InputError(session.video, "no frame could be decoded to estimate the background");
  log::Debug("{} background samples decoded", images.size());
  cv::Mat background = EstimateBackground(images, session.base_px, options);
  description = background.empty() ? kPerFrameColourModel : fmt::format("estimated from {} frames", images.size());
  return background;
}

// The marks of one frame (the table is sorted by frame); none without a table.
std::vector<Mark> MarksOf(const MarkerTable* marks, int frame) {
  std::vector<Mark> out;
  if (!marks) return out;
  auto it = std::lower_bound(marks->marks.begin(), marks->marks.end(), frame,
                             [](const Mark& m, int f) { return m.frame < f; });
  for (; it != marks->marks.end() && it->frame == frame; ++it) out.push_back(*it);
  return out;
}

// The in-order end of the per-frame work: a frame waits for the tip
// check's look-ahead, then is final (its tip possibly cut back) and goes to
// the overlay and the pass.
class InOrderFrames {
 public:
  InOrderFrames(const TipFilterOptions& options, OverlayWriter* overlay, Pass& pass)
      : tip_filter_(options), overlay_(overlay), pass_(pass) {}

  void Add(FrameOutput output) {
    std::optional<double> tracked_px;
    if (output.frame.ok) tracked_px = PolylineLength(output.frame.centerline_px);
    tip_filter_.Add(tracked_px);
    pending_.emplace_back(std::move(output), tracked_px);
    Decide(false);
  }

  // After the last frame: decides the frames still waiting for look-ahead.
  void Finish() {
    Decide(true);
    pass_.summary.tips_cut = tip_filter_.trimmed();
    pass_.summary.mean_threshold = threshold_count_ ? threshold_sum_ / threshold_count_ : 0.0;
  }

 private:
  void Decide(bool at_end) {
    while (const std::optional<TipFilter::Decision> decision = tip_filter_.Decide(at_end)) {
      auto& [output, tracked_px] = pending_.front();
      if (tracked_px && decision->length_px && *decision->length_px < *tracked_px) {
        output.frame.centerline_px = CutPolyline(output.frame.centerline_px, *decision->length_px);
        output.frame.tip_cut_px = *tracked_px - *decision->length_px;
      }
      Emit(output);
      pending_.pop_front();
    }
  }

  void Emit(FrameOutput& output) {
    const TrackedFrame& frame = output.frame;
    if (overlay_) overlay_->Write(output.image, frame, output.outline);
    if (output.threshold) {
      threshold_sum_ += *output.threshold;
      ++threshold_count_;
    }
    TrackingSummary& summary = pass_.summary;
    ++summary.frames;
    if (frame.ok) {
      ++summary.ok_frames;
    } else {
      ++summary.reasons[ReasonKey(frame.reason)];
      if (frame.reason.rfind("frame failed to decode", 0) == 0) ++summary.decode_errors;
    }
    pass_.facts.push_back({frame.index, frame.ok, !frame.ok && frame.reason.rfind("arm not found", 0) == 0,
                           output.tracked_base_px, output.tracked_base_radius_px, output.base_axis_offset_px,
                           frame.base_px, frame.base_source, frame.ok ? "" : ReasonKey(frame.reason),
                           frame.tip_cut_px > 0, frame.reason.rfind("frame failed to decode", 0) == 0});
    pass_.frames->Add(frame);
  }

  TipFilter tip_filter_;
  std::deque<std::pair<FrameOutput, std::optional<double>>> pending_;  // with the tracked length of ok frames.
  OverlayWriter* overlay_;
  Pass& pass_;
  double threshold_sum_ = 0;
  int threshold_count_ = 0;
};

// Every frame of the range through `tracker` into `pass`: one thread
// decodes, `options.threads` track, this thread checks the tips in order
// and writes the overlay.
void TrackFrames(OpenedVideo& video, const FrameTracker& tracker, const MarkerTable* marks,
                 const std::function<BaseSeed(int)>& seed_of, const TrackingOptions& options,
                 const std::string& overlay_path, Pass& pass) {
  std::unique_ptr<OverlayWriter> overlay;
  if (!overlay_path.empty()) {
    overlay = std::make_unique<OverlayWriter>(overlay_path, video.fps, video.info.size, options.overlay_codec);
  }
  const bool keep_images = overlay != nullptr;
  const int workers = WorkerCount(options.threads);
  const int total = video.info.last ? *video.info.last - video.info.first + 1 : 0;
  ScopedOpenCvThreads opencv_threads(1);
  InOrderFrames in_order(options.tip_filter, overlay.get(), pass);
  int done = 0;
  OrderedParallelMap(
      workers, options.queue_frames,
      [&]() -> std::optional<VideoFrame> {
        VideoFrame frame;
        if (!video.source->Next(frame)) return std::nullopt;
        return frame;
      },
      [&](VideoFrame&& frame) {
        return tracker.Track(frame, frame.index / video.fps, MarksOf(marks, frame.index), keep_images,
                             seed_of(frame.index));
      },
      [&](FrameOutput&& output) {
        in_order.Add(std::move(output));
        ++done;
        if (options.progress) options.progress(done, total);
      });
  in_order.Finish();
  // The last call says the work is done, also when the length was unknown.
  if (options.progress && done != total) options.progress(done, done);
}

// The lab x axis in the image: the session's base direction, else +x of the image.
void ChooseBaseDirection(const Session& session, TrackingSummary& summary) {
  summary.base_direction_px = session.base_direction_px.value_or(Eigen::Vector2d(1, 0));
  summary.base_direction_source = session.base_direction_px ? "session" : "image +x";
}

// The least-squares line in time through (frame index, position) points,
// at `index`; none when the points span a single frame.
std::optional<Eigen::Vector2d> LineInTime(const std::vector<std::pair<int, Eigen::Vector2d>>& points, int index) {
  double st = 0, stt = 0;
  Eigen::Vector2d sp = Eigen::Vector2d::Zero(), stp = Eigen::Vector2d::Zero();
  for (const auto& [frame, position] : points) {
    const double t = frame - index;
    st += t, stt += t * t, sp += position, stp += t * position;
  }
  const double n = static_cast<double>(points.size()), denominator = n * stt - st * st;
  if (denominator == 0) return std::nullopt;
  const Eigen::Vector2d velocity = (n * stp - st * sp) / denominator;
  return Eigen::Vector2d(sp / n - velocity * (st / n));
}

// Bases measured in some frames, by frame index; At() fills the others:
// linear in time between the measured frames around, held at the ends.
class BaseTrack {
 public:
  void Add(int index, const Eigen::Vector2d& base_px) { points_.emplace_back(index, base_px); }
  bool empty() const { return points_.empty(); }
  std::size_t size() const { return points_.size(); }

  // Requires !empty(); the frames added in increasing index.
  Eigen::Vector2d At(int index) const {
    auto after = std::lower_bound(points_.begin(), points_.end(), index,
                                  [](const std::pair<int, Eigen::Vector2d>& p, int i) { return p.first < i; });
    if (after == points_.end()) return points_.back().second;
    if (after->first == index || after == points_.begin()) return after->second;
    const auto& [i1, b1] = *after;
    const auto& [i0, b0] = *(after - 1);
    const double w = static_cast<double>(index - i0) / (i1 - i0);
    return (1 - w) * b0 + w * b1;
  }

  // As At, but past the first and last measured frames the base goes on at
  // the velocity of the line through the 5 measured nearest the end: a pass
  // seeded so reaches the frames a moving base has carried out of the
  // component search radius, where a held base would not.
  Eigen::Vector2d Extrapolated(int index) const {
    const bool before = index<points_.front().first, after = index> points_.back().first;
    if (!before && !after) return At(index);
    const std::size_t n = std::min<std::size_t>(5, points_.size());
    if (n < 2) return At(index);
    const auto first = before ? points_.begin() : points_.end() - n;
    return LineInTime({first, first + n}, index).value_or(At(index));
  }

 private:
  std::vector<std::pair<int, Eigen::Vector2d>> points_;
};

// The marker ids whose arc length is 0: marks of the base.
std::set<int> BaseMarkers(const Session& session) {
  std::set<int> ids;
  for (std::size_t id = 0; id < session.marker_arclengths_m.size(); ++id) {
    if (session.marker_arclengths_m[id] == 0.0) ids.insert(static_cast<int>(id));
  }
  return ids;
}

// The base marks (likelihood at least `min_likelihood`, inside the image),
// the first base marker's in a frame, by frame index.
std::map<int, Eigen::Vector2d> BaseMarks(const MarkerTable* marks, const std::set<int>& base_markers,
                                         double min_likelihood, cv::Size image) {
  std::map<int, Eigen::Vector2d> bases;
  if (!marks) return bases;
  for (const Mark& mark : marks->marks) {
    const Eigen::Vector2d& p = mark.position_px;
    if (!base_markers.count(mark.marker) || mark.likelihood < min_likelihood) continue;
    if (!(p.x() >= -0.5 && p.y() >= -0.5 && p.x() <= image.width - 0.5 && p.y() <= image.height - 0.5)) continue;
    bases.emplace(mark.frame, p);
  }
  return bases;
}

void ToLabMetres(const Camera& camera, TrackedFrame& frame) {
  frame.centerline_m.clear();
  for (const Eigen::Vector2d& p : frame.centerline_px) frame.centerline_m.push_back(camera.LabFromPixel(p));
  for (FrameMark& mark : frame.marks) mark.position_m = camera.LabFromPixel(mark.position_px);
}

// The tracked base ends of the ok frames.
BaseTrack MeasuredBases(const Pass& pass) {
  BaseTrack track;
  for (const FrameFacts& frame : pass.facts) {
    if (frame.ok && frame.tracked_base_px) track.Add(frame.index, *frame.tracked_base_px);
  }
  return track;
}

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

AxisEvidence AxisEvidenceOf(const Pass& pass) {
  AxisEvidence evidence;
  std::vector<double> offsets, radius;
  for (const FrameFacts& frame : pass.facts) {
    evidence.lost = evidence.lost || frame.arm_lost;
    if (!(frame.ok || frame.reason_key == ReasonKey(kBaseAwayReason)) || !frame.base_axis_offset_px) continue;
    offsets.push_back(*frame.base_axis_offset_px);
    radius.push_back(frame.tracked_base_radius_px);
  }
  evidence.frames = static_cast<int>(offsets.size());
  if (offsets.empty()) return evidence;
  constexpr std::size_t kRun = 5;
  for (std::size_t k = 0; k + kRun <= offsets.size(); ++k) {
    evidence.displacement_px = std::max(evidence.displacement_px,
                                        Median(std::vector<double>(offsets.begin() + k, offsets.begin() + k + kRun)));
  }
  if (offsets.size() < kRun) evidence.displacement_px = Median(offsets);
  evidence.radius_px = Median(radius);
  return evidence;
}

// The base moves beyond doubt when base_px lies farther than one arm radius
// from the arm's axis in 5 ok frames in a row: then it lies off the arm. A
// base on the arm's root lies on that axis whatever the shape of its end
// (within a pixel or two on the rendered cut, round, mantle and image-edge
// ends), and a frame that finds no arm at base_px says nothing by itself.
bool AxisShowsMotion(const AxisEvidence& evidence) {
  if (evidence.frames == 0) return evidence.lost;
  return evidence.displacement_px > evidence.radius_px;
}

// The overlay of pass `pass` beside the final one, renamed over it when chosen.
std::string PassOverlayPath(const std::string& overlay_path, int pass) {
  if (overlay_path.empty()) return "";
  const std::filesystem::path path(overlay_path);
  return (path.parent_path() / fmt::format("{}.pass{}{}", path.stem().string(), pass, path.extension().string()))
      .string();
}

// Frames whose base was not measured (no mark, and not ok with a tracked
// base end) get it from the measured frames: linear in time between them,
// held at the ends. Relabels the facts; returns the measured bases.
BaseTrack FillBases(std::vector<FrameFacts>& facts) {
  BaseTrack measured;
  for (FrameFacts& frame : facts) {
    if (frame.base_source == "tracked" && !frame.ok) frame.base_source = "filled";
    if (frame.base_source == "mark" || frame.base_source == "tracked" || frame.base_source == "session") {
      measured.Add(frame.index, frame.base_px);
    }
  }
  return measured;
}

// A later pass's frames with the first pass's in their place where the first
// tracked a frame ok at base_px, its arm's axis within one radius of it, and
// the later pass did not: a decision that the base moves never costs such a
// frame. Returns the replacements by position; updates `later`'s facts and counts.
std::map<std::size_t, TrackedFrame> KeepFramesOfTheFirstPass(const Pass& first, Pass& later) {
  std::map<std::size_t, TrackedFrame> kept;
  if (first.facts.size() != later.facts.size()) return kept;
  std::set<std::size_t> positions;
  for (std::size_t k = 0; k < first.facts.size(); ++k) {
    const FrameFacts& a = first.facts[k];
    if (later.facts[k].ok || !a.ok || !a.base_axis_offset_px) continue;
    if (*a.base_axis_offset_px <= a.tracked_base_radius_px) positions.insert(k);
  }
  if (positions.empty()) return kept;
  first.frames->Frames().ForEach([&](std::size_t k, const TrackedFrame& frame) {
    if (positions.count(k)) kept.emplace(k, frame);
  });
  TrackingSummary& summary = later.summary;
  for (std::size_t k : positions) {
    FrameFacts& replaced = later.facts[k];
    if (--summary.reasons[replaced.reason_key] == 0) summary.reasons.erase(replaced.reason_key);
    if (replaced.decode_error) --summary.decode_errors;
    replaced = first.facts[k];
    ++summary.ok_frames;
    if (replaced.tip_cut) ++summary.tips_cut;
  }
  return kept;
}

// A tracked base end that leaves the path of its neighbours' ends: farther
// than 6 of their scatters (and a pixel) from the line in time through the 3
// measured frames on each side, the scatter being the video's median such
// distance (a Rayleigh median, 1.18 scatters). A base carried by a body moves
// smoothly at frame rates; a measured end that jumps off that path is the
// detector's miss (a root that curves where it leaves a mantle), and its
// frame is not ok rather than measured from the wrong point. Returns the
// reasons by position.
std::map<std::size_t, std::string> BaseJumps(const std::vector<FrameFacts>& facts) {
  constexpr int kSide = 3;
  std::vector<std::size_t> positions;
  for (std::size_t k = 0; k < facts.size(); ++k) {
    if (facts[k].ok && facts[k].base_source == "tracked") positions.push_back(k);
  }
  const int n = static_cast<int>(positions.size());
  std::vector<std::pair<std::size_t, double>> distances;
  for (int m = kSide; m + kSide < n; ++m) {
    std::vector<std::pair<int, Eigen::Vector2d>> around;
    for (int j = m - kSide; j <= m + kSide; ++j) {
      if (j != m) around.emplace_back(facts[positions[j]].index, facts[positions[j]].base_px);
    }
    const FrameFacts& frame = facts[positions[m]];
    distances.emplace_back(positions[m], (frame.base_px - *LineInTime(around, frame.index)).norm());
  }
  std::map<std::size_t, std::string> jumps;
  if (distances.empty()) return jumps;
  std::vector<double> values;
  for (const auto& [position, distance] : distances) values.push_back(distance);
  const double scatter = Median(values) / 1.1774;
  const double limit = std::max(1.0, 6 * scatter);
  for (const auto& [position, distance] : distances) {
    if (distance > limit) {
      jumps.emplace(position, fmt::format("{}: {:.1f} px from the line through the {} frames around (limit {:.1f} px, "
                                          "6 times their scatter)",
                                          kBaseJumpReason, distance, 2 * kSide, limit));
    }
  }
  return jumps;
}

// `jumps`' frames not ok in the facts and the counts.
void MarkBaseJumps(const std::map<std::size_t, std::string>& jumps, Pass& pass) {
  for (const auto& [position, reason] : jumps) {
    FrameFacts& frame = pass.facts[position];
    frame.ok = false;
    frame.reason_key = ReasonKey(reason);
    --pass.summary.ok_frames;
    ++pass.summary.reasons[frame.reason_key];
    if (frame.tip_cut) --pass.summary.tips_cut;
  }
}

// The chosen pass's frames as they are written: from its spool (or the
// first pass's frames kept in their place), each with its filled base (when
// the base moves: FillBases relabelled the facts) and in lab metres.
FrameSequence<TrackedFrame> FinalFrames(Pass pass, std::map<std::size_t, TrackedFrame> kept,
                                        std::map<std::size_t, std::string> jumps, bool moving, BaseTrack measured,
                                        const Camera& camera) {
  struct Final {
    std::shared_ptr<TrackedFrameSpool> spool;
    std::vector<FrameFacts> facts;
    std::map<std::size_t, TrackedFrame> kept;
    std::map<std::size_t, std::string> jumps;
    BaseTrack measured;
    bool moving;
    Camera camera;
  };
  auto final = std::make_shared<Final>(Final{std::move(pass.frames), std::move(pass.facts), std::move(kept),
                                             std::move(jumps), std::move(measured), moving, camera});
  const std::size_t size = final->spool->size();
  return FrameSequence<TrackedFrame>(size, [final](const FrameSequence<TrackedFrame>::Visit& visit) {
    final->spool->Frames().ForEach([&](std::size_t k, const TrackedFrame& spooled) {
      const auto kept = final->kept.find(k);
      TrackedFrame frame = kept != final->kept.end() ? kept->second : spooled;
      if (const auto jump = final->jumps.find(k); jump != final->jumps.end()) {
        frame.ok = false;
        frame.reason = jump->second;
      }
      if (final->moving) {
        frame.base_source = final->facts[k].base_source;
        if (frame.base_source == "filled" && !final->measured.empty()) frame.base_px = final->measured.At(frame.index);
      }
      ToLabMetres(final->camera, frame);
      visit(k, frame);
    });
  });
}

}  // namespace

FrameOutput FrameTracker::Track(const VideoFrame& frame, double t_s, const std::vector<Mark>& marks, bool keep_image,
                                const BaseSeed& base) const {
  FrameOutput out;
  out.frame.index = frame.index;
  out.frame.t_s = t_s;
  out.frame.base_px = base.px;
  out.frame.base_source = base.track ? "filled" : base.source;
  for (const Mark& mark : marks) {
    FrameMark m;
    m.marker = mark.marker;
    m.position_px = mark.position_px;
    m.likelihood = mark.likelihood;
    out.frame.marks.push_back(m);
  }
  if (keep_image) out.image = frame.image;
  if (frame.image.empty()) {
    out.frame.reason = "frame failed to decode: " + frame.error;
    return out;
  }
  for (const Mark& mark : marks) {
    const Eigen::Vector2d& p = mark.position_px;
    if (mark.likelihood >= options_.min_mark_likelihood &&
        !(p.x() >= -0.5 && p.y() >= -0.5 && p.x() <= frame.image.cols - 0.5 && p.y() <= frame.image.rows - 0.5)) {
      out.frame.reason = fmt::format("{}mark outside the image: marker {}{} at ({:.1f}, {:.1f}) px, image {}x{}",
                                     base_markers_.count(mark.marker) ? "base " : "", mark.marker,
                                     base_markers_.count(mark.marker) ? " (arc length 0)" : "", p.x(), p.y(),
                                     frame.image.cols, frame.image.rows);
      return out;
    }
  }
  try {
    const Segmentation segmentation = base.px == base_px_
                                          ? segmenter_.Segment(frame.image, marks, options_.min_mark_likelihood)
                                          : Segmenter(segmenter_.background(), base.px, segmenter_options_)
                                                .Segment(frame.image, marks, options_.min_mark_likelihood);
    if (segmentation.arm) out.outline = segmentation.arm->outline;
    out.threshold = segmentation.threshold;
    CenterlineResult centerline = ExtractCenterline(segmentation, base.px, marks, options_, base.track);
    out.frame.ok = centerline.ok;
    out.frame.reason = centerline.reason;
    out.frame.centerline_px = std::move(centerline.centerline_px);
    out.tracked_base_px = centerline.tracked_base_px;
    out.tracked_base_radius_px = centerline.tracked_base_radius_px;
    out.base_axis_offset_px = centerline.base_axis_offset_px;
    // The arm left a base held fixed: that is why the frame is not ok, also
    // when the arm continuing behind base_px looks like a branch of it.
    if (fixed_base_radii_ > 0 && centerline.base_axis_offset_px &&
        *centerline.base_axis_offset_px > fixed_base_radii_ * centerline.tracked_base_radius_px) {
      out.frame.ok = false;
      out.frame.reason =
          fmt::format("{}: the arm's proximal axis passes {:.1f} px from it (limit {:.1f} px)", kBaseAwayReason,
                      *centerline.base_axis_offset_px, fixed_base_radii_ * centerline.tracked_base_radius_px);
    }
    if (base.track && centerline.tracked_base_px) {
      out.frame.base_px = centerline.base_px;
      out.frame.base_source = "tracked";
    }
  } catch (const cv::Exception& e) {
    // An OpenCV failure on one frame's data flags that frame only.
    out.frame.ok = false;
    out.frame.reason = std::string("tracking failed: ") + e.what();
  }
  return out;
}

void TrackingOptions::Check(const OptionsCheck& check) const {
  segmenter.Check(check.Member("segmenter"));
  centerline.Check(check.Member("centerline"));
  tip_filter.Check(check.Member("tip_filter"));
  check.NonNegative("threads", threads)
      .AtLeast("queue_frames", queue_frames, 1)
      .Require(overlay_codec.size() == 4, "overlay_codec", "'" + overlay_codec + "'", "a four-character code")
      .Positive("base_motion_radii", base_motion_radii)
      .AtLeast("base_passes", base_passes, 1);
}

std::string TrackingSummary::BriefReport() const {
  std::string text = fmt::format(
      "tracked {}/{} frames ok in {:.2f} s ({:.0f} frames/s); {} input, background {}, mean threshold {:.1f}",
      ok_frames, frames, wall_seconds, frames_per_second, video_kind, background, mean_threshold);
  if (tips_cut > 0) text += fmt::format("; {} tips cut back to their neighbours' length", tips_cut);
  if (base_moves) {
    text += fmt::format("; base measured per frame in {} pass{}:", passes, passes == 1 ? "" : "es");
    for (const auto& [source, count] : base_sources) text += fmt::format(" {} {}", count, source);
  }
  for (const auto& [reason, count] : reasons) text += fmt::format("; {} x {}", count, reason);
  return text;
}

TrackedVideo TrackArmFrames(const Session& session, const MarkerTable* marks, const TrackingOptions& options,
                            const std::string& overlay_path) {
  const auto start = std::chrono::steady_clock::now();
  options.Check();
  OpenedVideo video = OpenVideo(session);
  CheckMemory(session, video, options);
  std::string background_description;
  const cv::Mat background = Background(session, video, options.segmenter, background_description);
  log::Debug("background {} after {:.3f} s", background_description,
             std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  const Segmenter segmenter(background, session.base_px, options.segmenter);
  const std::set<int> base_markers = BaseMarkers(session);
  const bool fixed = session.base == BaseMode::kFixed;
  const FrameTracker tracker(segmenter, options.segmenter, session.base_px, options.centerline, base_markers,
                             fixed ? options.base_motion_radii : 0.0);

  // One pass over the video with the bases `seed_of` gives; `overlay` empty: none.
  int passes = 0;
  auto run_pass = [&](const std::function<BaseSeed(int)>& seed_of, const std::string& overlay) {
    if (passes++ > 0) video = OpenVideo(session);
    Pass pass;
    pass.summary.video_kind = video.info.kind;
    pass.summary.background = background_description;
    TrackFrames(video, tracker, marks, seed_of, options, overlay, pass);
    if (pass.facts.empty()) throw InputError(session.video, "no frame in the range could be read");
    return pass;
  };

  Pass chosen;
  std::map<std::size_t, TrackedFrame> kept;
  BaseDecision decision;
  decision.mode = session.base;
  const std::map<int, Eigen::Vector2d> base_marks =
      BaseMarks(marks, base_markers, options.centerline.min_mark_likelihood, video.info.size);
  if (!base_marks.empty() && !fixed) {
    // The base mark where the frame has one, else the marks' track in time
    // (interpolated, held at the ends): a base moves smoothly, and the tracked
    // base end of a thick, cut base wanders by pixels.
    decision.moves = true;
    decision.test = BaseEvidence::kMarks;
    BaseTrack mark_track;
    for (const auto& [index, base] : base_marks) mark_track.Add(index, base);
    chosen = run_pass(
        [&](int index) {
          const auto it = base_marks.find(index);
          return it != base_marks.end() ? BaseSeed{it->second, false, "mark"}
                                        : BaseSeed{mark_track.At(index), false, "filled"};
        },
        overlay_path);
  } else {
    chosen = run_pass([&](int) { return BaseSeed{session.base_px, false, "session"}; }, overlay_path);
    const AxisEvidence evidence = AxisEvidenceOf(chosen);
    decision.displacement_px = evidence.displacement_px;
    decision.displacement_radii = evidence.displacement_px / std::max(1e-9, evidence.radius_px);
    const bool user = session.base != BaseMode::kAuto;
    decision.test = user ? BaseEvidence::kUser : evidence.frames > 0 ? BaseEvidence::kAxis : BaseEvidence::kNone;
    const bool track_base = session.base == BaseMode::kMoves || (!user && AxisShowsMotion(evidence));
    log::Debug("base_px lies up to {:.2f} px ({:.2f} radii) from the arm's proximal axis over {} ok frames{}",
               evidence.displacement_px, decision.displacement_radii, evidence.frames,
               evidence.lost ? "; some frames find no arm there" : "");
    // A moving base: every frame again from the bases the last pass measured,
    // while each pass tracks more frames. Each writes its own overlay; the
    // chosen one's takes the overlay's name at the end.
    std::optional<Pass> first;
    std::vector<std::string> overlays = {overlay_path};
    std::size_t chosen_overlay = 0;
    for (int pass = 2; track_base && pass <= options.base_passes; ++pass) {
      const BaseTrack measured = MeasuredBases(chosen);
      if (measured.empty()) break;
      overlays.push_back(PassOverlayPath(overlay_path, pass));
      Pass next = run_pass(
          [&](int index) {
            return BaseSeed{measured.Extrapolated(index), true, ""};
          },
          overlays.back());
      if (pass > 2 && next.summary.ok_frames <= chosen.summary.ok_frames) break;
      if (pass == 2) first = std::move(chosen);
      chosen = std::move(next);
      chosen_overlay = overlays.size() - 1;
    }
    if (first) {
      kept = KeepFramesOfTheFirstPass(*first, chosen);
      // Under auto a moving base must track at least what the still one did.
      decision.moves = user || chosen.summary.ok_frames >= first->summary.ok_frames;
      if (!decision.moves) {
        chosen = std::move(*first);
        kept.clear();
        chosen_overlay = 0;
      }
    }
    if (!overlay_path.empty()) {
      std::error_code ignored;
      for (std::size_t k = 1; k < overlays.size(); ++k) {
        if (k == chosen_overlay) {
          std::filesystem::rename(overlays[k], overlay_path);
        } else {
          std::filesystem::remove(overlays[k], ignored);
        }
      }
    }
  }
  const bool moving = decision.moves;
  std::map<std::size_t, std::string> jumps;
  BaseTrack measured;
  if (moving) {
    jumps = BaseJumps(chosen.facts);
    MarkBaseJumps(jumps, chosen);
    measured = FillBases(chosen.facts);
  }
  TrackedVideo result;
  result.fps = video.fps;
  result.summary = std::move(chosen.summary);
  TrackingSummary& summary = result.summary;
  summary.passes = passes;
  summary.base_moves = moving;
  summary.base_decision = decision;
  for (const FrameFacts& frame : chosen.facts) ++summary.base_sources[frame.base_source];
  ChooseBaseDirection(session, summary);
  result.frames = FinalFrames(std::move(chosen), std::move(kept), std::move(jumps), moving, std::move(measured),
                              Camera(session.meters_per_pixel, session.base_px, summary.base_direction_px));
  summary.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  summary.frames_per_second = summary.frames / std::max(1e-9, summary.wall_seconds);
  log::Info("{}", summary.BriefReport());
  return result;
}

TrackingResult TrackArm(const Session& session, const MarkerTable* marks, const TrackingOptions& options,
                        const std::string& overlay_path) {
  TrackedVideo video = TrackArmFrames(session, marks, options, overlay_path);
  TrackingResult result;
  result.summary = std::move(video.summary);
  result.track.fps = video.fps;
  result.track.frames.reserve(video.frames.size());
  video.frames.ForEach([&](std::size_t, const TrackedFrame& frame) { result.track.frames.push_back(frame); });
  return result;
}

void TrackerThreadsForConcurrentSessions() { cv::setNumThreads(1); }

}  // namespace octoarm::tracking
