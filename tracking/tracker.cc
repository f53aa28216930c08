#include "tracking/tracker.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <deque>
#include <memory>
#include <opencv2/core/utility.hpp>
#include <optional>
#include <thread>
#include <utility>

#include "core/camera.h"
#include "core/error.h"
#include "core/log/logging.h"
#include "core/polyline.h"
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

// Restores OpenCV's thread count: the stage runs its own threads over
// frames, and nested parallel_for_ inside each would oversubscribe the cores.
class ScopedOpenCvThreads {
 public:
  explicit ScopedOpenCvThreads(int threads) : saved_(cv::getNumThreads()) { cv::setNumThreads(threads); }
  ~ScopedOpenCvThreads() { cv::setNumThreads(saved_); }

 private:
  int saved_;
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

// The base direction from the first ok frames: from the base to the
// centerline point at `fraction` of its length, averaged.
std::optional<Eigen::Vector2d> FitBaseDirection(const CenterlineTrack& track, const Eigen::Vector2d& base_px,
                                                int frames, double fraction) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  int used = 0;
  for (const TrackedFrame& frame : track.frames) {
    if (!frame.ok || frame.centerline_px.size() < 2) continue;
    const std::size_t k =
        std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(fraction * (frame.centerline_px.size() - 1))));
    const Eigen::Vector2d d = frame.centerline_px[k] - base_px;
    if (d.norm() == 0) continue;
    sum += d.normalized();
    if (++used == frames) break;
  }
  if (used == 0 || sum.norm() == 0) return std::nullopt;
  return sum.normalized();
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
// the overlay and the track.
class InOrderFrames {
 public:
  InOrderFrames(const TipFilterOptions& options, OverlayWriter* overlay, TrackingResult& result)
      : tip_filter_(options), overlay_(overlay), result_(result) {}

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
    result_.summary.tips_cut = tip_filter_.trimmed();
    result_.summary.mean_threshold = threshold_count_ ? threshold_sum_ / threshold_count_ : 0.0;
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
    if (overlay_) overlay_->Write(output.image, output.frame, output.outline);
    if (output.threshold) {
      threshold_sum_ += *output.threshold;
      ++threshold_count_;
    }
    if (!output.frame.ok && output.frame.reason.rfind("frame failed to decode", 0) == 0) {
      ++result_.summary.decode_errors;
    }
    result_.track.frames.push_back(std::move(output.frame));
  }

  TipFilter tip_filter_;
  std::deque<std::pair<FrameOutput, std::optional<double>>> pending_;  // with the tracked length of ok frames.
  OverlayWriter* overlay_;
  TrackingResult& result_;
  double threshold_sum_ = 0;
  int threshold_count_ = 0;
};

// Every frame of the range through `tracker` into `result`: one thread
// decodes, `options.threads` track, this thread checks the tips in order
// and writes the overlay.
void TrackFrames(OpenedVideo& video, const FrameTracker& tracker, const MarkerTable* marks,
                 const TrackingOptions& options, const std::string& overlay_path, TrackingResult& result) {
  std::unique_ptr<OverlayWriter> overlay;
  if (!overlay_path.empty()) {
    overlay = std::make_unique<OverlayWriter>(overlay_path, video.fps, video.info.size, options.overlay_codec);
  }
  const bool keep_images = overlay != nullptr;
  const int workers = options.threads > 0 ? options.threads : std::max(1u, std::thread::hardware_concurrency());
  const int total = video.info.last ? *video.info.last - video.info.first + 1 : 0;
  ScopedOpenCvThreads opencv_threads(1);
  InOrderFrames in_order(options.tip_filter, overlay.get(), result);
  int done = 0;
  OrderedParallelMap(
      workers, options.queue_frames,
      [&]() -> std::optional<VideoFrame> {
        VideoFrame frame;
        if (!video.source->Next(frame)) return std::nullopt;
        return frame;
      },
      [&](VideoFrame&& frame) {
        return tracker.Track(frame, frame.index / video.fps, MarksOf(marks, frame.index), keep_images);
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

// The lab x axis in the image: the session's base direction, else one
// fitted from the first ok frames, else +x of the image.
void ChooseBaseDirection(const Session& session, const TrackingOptions& options, TrackingResult& result) {
  TrackingSummary& summary = result.summary;
  if (session.base_direction_px) {
    summary.base_direction_px = *session.base_direction_px;
    return;
  }
  summary.fitted_base_direction_px = FitBaseDirection(result.track, session.base_px, options.base_direction_frames,
                                                      options.base_direction_arc_fraction);
  if (summary.fitted_base_direction_px) {
    summary.base_direction_px = *summary.fitted_base_direction_px;
    return;
  }
  log::Warning("{}: no frame was tracked to fit the base direction; using +x of the image", session.video);
  summary.base_direction_px = Eigen::Vector2d(1, 0);
}

void ToLabMetres(const Camera& camera, CenterlineTrack& track) {
  for (TrackedFrame& frame : track.frames) {
    frame.centerline_m.clear();
    for (const Eigen::Vector2d& p : frame.centerline_px) frame.centerline_m.push_back(camera.LabFromPixel(p));
    for (FrameMark& mark : frame.marks) mark.position_m = camera.LabFromPixel(mark.position_px);
  }
}

// The frame counts and rates of the summary.
void Summarize(const CenterlineTrack& track, std::chrono::steady_clock::time_point start, TrackingSummary& summary) {
  for (const TrackedFrame& frame : track.frames) {
    if (frame.ok) {
      ++summary.ok_frames;
    } else {
      ++summary.reasons[ReasonKey(frame.reason)];
    }
  }
  summary.frames = static_cast<int>(track.frames.size());
  summary.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  summary.frames_per_second = summary.frames / std::max(1e-9, summary.wall_seconds);
}

}  // namespace

FrameOutput FrameTracker::Track(const VideoFrame& frame, double t_s, const std::vector<Mark>& marks,
                                bool keep_image) const {
  FrameOutput out;
  out.frame.index = frame.index;
  out.frame.t_s = t_s;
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
      out.frame.reason = fmt::format("mark outside the image: marker {} at ({:.1f}, {:.1f}) px, image {}x{}",
                                     mark.marker, p.x(), p.y(), frame.image.cols, frame.image.rows);
      return out;
    }
  }
  try {
    const Segmentation segmentation = segmenter_.Segment(frame.image, marks, options_.min_mark_likelihood);
    if (segmentation.arm) out.outline = segmentation.arm->outline;
    out.threshold = segmentation.threshold;
    CenterlineResult centerline = ExtractCenterline(segmentation, base_px_, marks, options_);
    out.frame.ok = centerline.ok;
    out.frame.reason = centerline.reason;
    out.frame.centerline_px = std::move(centerline.centerline_px);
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
      .AtLeast("base_direction_frames", base_direction_frames, 1)
      .Require(base_direction_arc_fraction > 0 && base_direction_arc_fraction <= 1, "base_direction_arc_fraction",
               base_direction_arc_fraction, "in (0, 1]");
}

std::string TrackingSummary::BriefReport() const {
  std::string text = fmt::format(
      "tracked {}/{} frames ok in {:.2f} s ({:.0f} frames/s); {} input, background {}, mean threshold {:.1f}",
      ok_frames, frames, wall_seconds, frames_per_second, video_kind, background, mean_threshold);
  if (tips_cut > 0) text += fmt::format("; {} tips cut back to their neighbours' length", tips_cut);
  for (const auto& [reason, count] : reasons) text += fmt::format("; {} x {}", count, reason);
  return text;
}

TrackingResult TrackArm(const Session& session, const MarkerTable* marks, const TrackingOptions& options,
                        const std::string& overlay_path) {
  const auto start = std::chrono::steady_clock::now();
  options.Check();
  OpenedVideo video = OpenVideo(session);
  TrackingResult result;
  result.summary.video_kind = video.info.kind;
  result.track.fps = video.fps;
  const cv::Mat background = Background(session, video, options.segmenter, result.summary.background);
  const Segmenter segmenter(background, session.base_px, options.segmenter);
  const FrameTracker tracker(segmenter, session.base_px, options.centerline);
  TrackFrames(video, tracker, marks, options, overlay_path, result);
  if (result.track.frames.empty()) throw InputError(session.video, "no frame in the range could be read");
  ChooseBaseDirection(session, options, result);
  ToLabMetres(Camera(session.meters_per_pixel, session.base_px, result.summary.base_direction_px), result.track);
  Summarize(result.track, start, result.summary);
  log::Info("{}", result.summary.BriefReport());
  return result;
}

}  // namespace octoarm::tracking
