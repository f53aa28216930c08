#include "tracking/tracker.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <deque>
#include <filesystem>
#include <functional>
#include <memory>
#include <opencv2/core/utility.hpp>
#include <optional>
#include <set>
#include <utility>

#include "core/error.h"
#include "core/limits.h"
#include "core/log/logging.h"
#include "core/parallel.h"
#include "core/polyline.h"
#include "tracking/background_model.h"
#include "tracking/base_tracking.h"
#include "tracking/centerline_extractor.h"
#include "tracking/ordered_parallel_map.h"
#include "tracking/overlay.h"
#include "tracking/tip_filter.h"
#include "tracking/tracking.h"

namespace octoarm::tracking {
namespace {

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

  TrackedVideo result = TrackBase(session, marks, base_markers, options, video.info.size, overlay_path, run_pass);
  result.fps = video.fps;
  TrackingSummary& summary = result.summary;
  summary.passes = passes;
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
