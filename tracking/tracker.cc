#include "tracking/tracker.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>

#include <fmt/format.h>
#include <opencv2/core/utility.hpp>

#include "core/camera.h"
#include "core/error.h"
#include "core/logging.h"
#include "core/polyline.h"
#include "core/progress.h"
#include "tracking/centerline_extractor.h"
#include "tracking/overlay.h"
#include "tracking/tip_filter.h"
#include "tracking/tracking.h"

namespace octoarm::tracking {
namespace {

struct Work {
  long sequence = 0;
  VideoFrame frame;
};

// A bounded FIFO between the decoding thread and the workers.
class WorkQueue {
 public:
  explicit WorkQueue(std::size_t capacity) : capacity_(capacity) {}
  void Push(Work work) {
    std::unique_lock lock(mutex_);
    not_full_.wait(lock, [&] { return items_.size() < capacity_ || closed_; });
    if (closed_) return;
    items_.push_back(std::move(work));
    not_empty_.notify_one();
  }
  bool Pop(Work& work) {
    std::unique_lock lock(mutex_);
    not_empty_.wait(lock, [&] { return !items_.empty() || closed_; });
    if (items_.empty()) return false;
    work = std::move(items_.front());
    items_.pop_front();
    not_full_.notify_one();
    return true;
  }
  void Close() {
    std::lock_guard lock(mutex_);
    closed_ = true;
    not_empty_.notify_all();
    not_full_.notify_all();
  }

 private:
  std::size_t capacity_;
  std::deque<Work> items_;
  bool closed_ = false;
  std::mutex mutex_;
  std::condition_variable not_empty_, not_full_;
};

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

std::vector<int> SampleIndices(int first, int last, int count) {
  std::vector<int> indices;
  const int span = last - first + 1;
  const int n = std::min(count, span);
  for (int k = 0; k < n; ++k) {
    const int index = first + static_cast<int>(std::lround(n == 1 ? 0.0 : static_cast<double>(k) * (span - 1) / (n - 1)));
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
    const Segmentation segmentation = segmenter_.Segment(frame.image);
    out.outline = segmentation.outline;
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
  std::string text = fmt::format("tracked {}/{} frames ok in {:.2f} s ({:.0f} frames/s); {} input, background {}, mean threshold {:.1f}",
                                 ok_frames, frames, wall_seconds, frames_per_second, video_kind, background, mean_threshold);
  if (tips_cut > 0) text += fmt::format("; {} tips cut back to their neighbours' length", tips_cut);
  for (const auto& [reason, count] : reasons) text += fmt::format("; {} x {}", count, reason);
  return text;
}

TrackingResult TrackArm(const Session& session, const MarkerTable* marks, const TrackingOptions& options,
                        const std::string& overlay_path) {
  const auto start = std::chrono::steady_clock::now();
  options.Check();
  const std::string session_file = session.folder.empty() ? "session.json" : session.folder + "/session.json";
  if (!(session.meters_per_pixel > 0)) throw InputError(session_file, "meters_per_pixel must be > 0");

  std::unique_ptr<VideoSource> source = VideoSource::Open(session.video, session.frames);
  const VideoInfo info = source->info();
  const Eigen::Vector2d base_px = session.base_px;
  if (!(base_px.x() >= 0 && base_px.y() >= 0 && base_px.x() <= info.size.width - 1 &&
        base_px.y() <= info.size.height - 1)) {
    throw InputError(session_file, fmt::format("base_px ({}, {}) lies outside the {}x{} video {}", base_px.x(),
                                               base_px.y(), info.size.width, info.size.height, session.video));
  }
  const double fps = session.fps ? *session.fps : info.fps;
  if (!(fps > 0)) {
    throw InputError(session_file, "fps is required: the video " + session.video + " does not give a frame rate");
  }

  TrackingResult result;
  TrackingSummary& summary = result.summary;
  summary.video_kind = info.kind;
  result.track.fps = fps;

  // Background: the session's image, or estimated from frames spread over the range.
  cv::Mat background;
  if (session.background) {
    background = LoadBackgroundImage(*session.background, info.size, info.channels);
    summary.background = "session image";
  } else {
    // An unknown length: sample the first stretch of the video.
    const int last = info.last >= 0 ? info.last : info.first + 10 * options.segmenter.background_samples;
    std::vector<VideoFrame> sample = source->ReadSample(SampleIndices(info.first, last, options.segmenter.background_samples));
    std::vector<cv::Mat> images;
    for (VideoFrame& frame : sample) {
      if (frame.image.channels() != info.channels) continue;
      images.push_back(std::move(frame.image));
    }
    if (images.empty()) throw InputError(session.video, "no frame could be decoded to estimate the background");
    background = EstimateBackground(images, base_px, options.segmenter);
    summary.background = fmt::format("estimated from {} frames", images.size());
  }
  const Segmenter segmenter(background, base_px, options.segmenter);
  const FrameTracker tracker(segmenter, base_px, options.centerline);

  // Marks by frame (the table is sorted by frame).
  auto marks_of = [&](int frame) {
    std::vector<Mark> out;
    if (!marks) return out;
    auto it = std::lower_bound(marks->marks.begin(), marks->marks.end(), frame,
                               [](const Mark& m, int f) { return m.frame < f; });
    for (; it != marks->marks.end() && it->frame == frame; ++it) out.push_back(*it);
    return out;
  };

  std::unique_ptr<OverlayWriter> overlay;
  if (!overlay_path.empty()) overlay = std::make_unique<OverlayWriter>(overlay_path, fps, info.size, options.overlay_codec);
  const bool keep_images = overlay != nullptr;

  // Pipeline: one thread decodes into a bounded queue, `workers` track, this
  // thread puts the results back in order and writes the overlay.
  const int workers = options.threads > 0 ? options.threads : std::max(1u, std::thread::hardware_concurrency());
  ScopedOpenCvThreads opencv_threads(1);
  WorkQueue queue(static_cast<std::size_t>(options.queue_frames));
  std::mutex done_mutex;
  std::condition_variable done_changed;
  std::map<long, FrameOutput> done;
  long next_emit = 0;
  long produced = -1;  // total frames decoded, known when decoding ends.
  std::exception_ptr failure;

  std::thread decoder([&] {
    long sequence = 0;
    try {
      VideoFrame frame;
      while (source->Next(frame)) {
        queue.Push(Work{sequence++, std::move(frame)});
        frame = VideoFrame();
      }
    } catch (...) {
      std::lock_guard lock(done_mutex);
      if (!failure) failure = std::current_exception();
    }
    queue.Close();
    std::lock_guard lock(done_mutex);
    produced = sequence;
    done_changed.notify_all();
  });
  std::vector<std::thread> pool;
  for (int w = 0; w < workers; ++w) {
    pool.emplace_back([&] {
      Work work;
      while (queue.Pop(work)) {
        FrameOutput output;
        try {
          output = tracker.Track(work.frame, work.frame.index / fps, marks_of(work.frame.index), keep_images);
        } catch (...) {
          std::lock_guard lock(done_mutex);
          if (!failure) failure = std::current_exception();
          output.frame.index = work.frame.index;
          output.frame.reason = "tracking failed";
        }
        std::unique_lock lock(done_mutex);
        // Bounded reorder buffer: wait while far ahead of the writer.
        done_changed.wait(lock, [&] { return work.sequence < next_emit + options.queue_frames; });
        done.emplace(work.sequence, std::move(output));
        done_changed.notify_all();
      }
    });
  }

  ProgressLine progress(options.progress);
  const int expected = info.last >= 0 ? info.last - info.first + 1 : -1;
  double threshold_sum = 0;
  int threshold_count = 0;
  // In order: a frame waits for the TipFilter's look-ahead, then is final
  // (its tip possibly cut back) and goes to the overlay and the track.
  TipFilter tip_filter(options.tip_filter);
  std::deque<std::pair<FrameOutput, double>> pending;  // with its tracked length (NaN: not ok).
  auto finish = [&](FrameOutput& output, double tracked_px, double length_px) {
    if (output.frame.ok && length_px < tracked_px) {
      output.frame.centerline_px = CutPolyline(output.frame.centerline_px, length_px);
      output.frame.tip_cut_px = tracked_px - length_px;
    }
    if (overlay) overlay->Write(output.image, output.frame, output.outline);
    if (output.threshold > 0) {
      threshold_sum += output.threshold;
      ++threshold_count;
    }
    if (!output.frame.ok && output.frame.reason.rfind("frame failed to decode", 0) == 0) ++summary.decode_errors;
    result.track.frames.push_back(std::move(output.frame));
  };
  while (true) {
    FrameOutput output;
    {
      std::unique_lock lock(done_mutex);
      done_changed.wait(lock, [&] { return done.count(next_emit) || (produced >= 0 && next_emit >= produced); });
      if (!done.count(next_emit)) break;
      output = std::move(done[next_emit]);
      done.erase(next_emit);
      ++next_emit;
      done_changed.notify_all();
    }
    const double tracked_px =
        output.frame.ok ? PolylineLength(output.frame.centerline_px) : std::numeric_limits<double>::quiet_NaN();
    tip_filter.Add(tracked_px);
    pending.emplace_back(std::move(output), tracked_px);
    while (const std::optional<double> length = tip_filter.Decide(false)) {
      finish(pending.front().first, pending.front().second, *length);
      pending.pop_front();
    }
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    progress.Update(expected > 0 ? fmt::format("tracking frame {} / {}, {:.0f} frames/s", next_emit, expected,
                                               next_emit / std::max(1e-9, elapsed))
                                 : fmt::format("tracking frame {}, {:.0f} frames/s", next_emit,
                                               next_emit / std::max(1e-9, elapsed)));
  }
  while (const std::optional<double> length = tip_filter.Decide(true)) {
    finish(pending.front().first, pending.front().second, *length);
    pending.pop_front();
  }
  summary.tips_cut = tip_filter.trimmed();
  decoder.join();
  for (std::thread& thread : pool) thread.join();
  progress.Finish();
  if (failure) std::rethrow_exception(failure);
  if (result.track.frames.empty()) throw InputError(session.video, "no frame in the range could be read");

  // Lab metres: the session's base direction, or one fitted from the data.
  Eigen::Vector2d direction(1, 0);
  if (session.base_direction_px) {
    direction = *session.base_direction_px;
  } else if (auto fitted = FitBaseDirection(result.track, base_px, options.base_direction_frames,
                                            options.base_direction_arc_fraction)) {
    direction = *fitted;
    summary.base_direction_fitted = true;
  } else {
    log::Warning("{}: no frame was tracked to fit the base direction; using +x of the image", session.video);
  }
  summary.base_direction_px = direction;
  const Camera camera(session.meters_per_pixel, base_px, direction);
  for (TrackedFrame& frame : result.track.frames) {
    frame.centerline_m.clear();
    for (const Eigen::Vector2d& p : frame.centerline_px) frame.centerline_m.push_back(camera.LabFromPixel(p));
    for (FrameMark& mark : frame.marks) mark.position_m = camera.LabFromPixel(mark.position_px);
    if (frame.ok) {
      ++summary.ok_frames;
    } else {
      ++summary.reasons[ReasonKey(frame.reason)];
    }
  }
  summary.frames = static_cast<int>(result.track.frames.size());
  summary.mean_threshold = threshold_count ? threshold_sum / threshold_count : 0.0;
  summary.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  summary.frames_per_second = summary.frames / std::max(1e-9, summary.wall_seconds);
  log::Info("{}", summary.BriefReport());
  return result;
}

}  // namespace octoarm::tracking
