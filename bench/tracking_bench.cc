// Tracking speed end to end: decode + segment + skeleton +
// centerline (+ overlay), frames/s on a rendered 640x480 mp4 session.
// Usage: tracking_bench [frames=300] [threads...]; prints one line per run.
//        tracking_bench SESSION_DIR [threads...]: an existing session
//        (e.g. data/sessions/clean), 3 runs per thread count, no overlay.
//        tracking_bench --benchmark[_filter=...] [Google Benchmark flags]: the
//        background estimated from a rendered 50-frame 640x480 mp4 (sensor
//        noise 6, 15 % flicker, no background image): reading its samples,
//        the estimate, and the stage with it.

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "core/io/session_io.h"
#include "core/scenario.h"
#include "core/trajectory.h"
#include "synth/renderer.h"
#include "tracking/segmenter.h"
#include "tracking/tracking.h"
#include "tracking/video_source.h"

namespace {

using namespace octoarm;

ArmTrajectory SwingingArm(double length_m, int frames, double fps) {
  ArmTrajectory trajectory;
  const int nodes = 101;
  for (int i = 0; i < nodes; ++i) trajectory.s_m.push_back(length_m * i / (nodes - 1));
  for (int f = 0; f < frames; ++f) {
    ArmFrame frame;
    frame.t_s = f / fps;
    const double kappa = 6.0 * std::sin(2 * 3.14159265 * 0.5 * frame.t_s);
    double theta = 0, x = 0, y = 0;
    const double ds = length_m / (nodes - 1);
    for (int i = 0; i < nodes; ++i) {
      frame.x_m.push_back(x);
      frame.y_m.push_back(y);
      frame.theta_rad.push_back(theta);
      frame.kappa_per_m.push_back(kappa);
      x += ds * std::cos(theta + 0.5 * kappa * ds);
      y += ds * std::sin(theta + 0.5 * kappa * ds);
      theta += kappa * ds;
    }
    trajectory.frames.push_back(std::move(frame));
  }
  return trajectory;
}

// A 50-frame 640x480 mp4 of the swinging arm without a background image,
// rendered once per process, removed at exit.
class EstimationSession {
 public:
  static const EstimationSession& Get() {
    static const EstimationSession session;
    return session;
  }
  ~EstimationSession() { std::filesystem::remove_all(folder_); }

  const Session& session() const { return session_; }
  const MarkerTable& marks() const { return marks_; }
  // `background_samples` frames spread evenly over the clip, as the tracker picks them.
  std::vector<int> SampleIndices() const {
    const int count = tracking::SegmenterOptions().background_samples;
    std::vector<int> indices;
    for (int k = 0; k < count; ++k) indices.push_back(static_cast<int>(std::lround(k * (kFrames - 1.0) / (count - 1))));
    return indices;
  }

  static constexpr int kFrames = 50;

 private:
  EstimationSession()
      : folder_(std::filesystem::temp_directory_path() / ("octoarm_background_bench_" + std::to_string(::getpid()))) {
    RodParameters rod;
    synth::RenderParameters render;  // 640x480 mp4
    render.sensor_noise_sigma = 6;
    render.flicker_amplitude = 0.15;
    render.flicker_frequency_hz = 2;
    render.write_background = false;
    synth::RenderSession(SwingingArm(rod.length_m, kFrames, render.fps), rod, render, folder_.string());
    session_ = io::LoadSession(folder_.string());
    marks_ = io::LoadMarkers(*session_.markers);
  }

  std::filesystem::path folder_;
  Session session_;
  MarkerTable marks_;
};

std::vector<cv::Mat> ReadSamples(const EstimationSession& input) {
  const auto source = tracking::VideoSource::Open(input.session().video, input.session().frames);
  std::vector<cv::Mat> images;
  for (tracking::VideoFrame& frame : source->ReadSample(input.SampleIndices())) images.push_back(frame.image);
  return images;
}

// Decoding the clip's samples (an independent capture, sequential grab()).
void BM_ReadBackgroundSamples(benchmark::State& state) {
  const EstimationSession& input = EstimationSession::Get();
  for (auto _ : state) benchmark::DoNotOptimize(ReadSamples(input));
}
BENCHMARK(BM_ReadBackgroundSamples)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

// The estimate from the decoded samples (tracking/segmenter.h).
void BM_EstimateBackground(benchmark::State& state) {
  const EstimationSession& input = EstimationSession::Get();
  const std::vector<cv::Mat> samples = ReadSamples(input);
  const tracking::SegmenterOptions options;
  for (auto _ : state) {
    const cv::Mat background = tracking::EstimateBackground(samples, input.session().base_px, options);
    if (background.empty()) state.SkipWithError("the estimate was refused");
    benchmark::DoNotOptimize(background.data);
  }
}
BENCHMARK(BM_EstimateBackground)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

// The whole stage with the estimated background, 2 workers; arg: overlay.
// items_per_second: frames/s of the run (the summary's own clock says the same).
void BM_TrackEstimatedBackground(benchmark::State& state) {
  const EstimationSession& input = EstimationSession::Get();
  tracking::TrackingOptions options;
  options.threads = 2;
  const std::string overlay = state.range(0)
                                  ? (std::filesystem::temp_directory_path() /
                                     ("octoarm_background_bench_overlay_" + std::to_string(::getpid()) + ".mp4"))
                                        .string()
                                  : "";
  double summary_fps = 0;
  for (auto _ : state) {
    const tracking::TrackingResult result = tracking::TrackArm(input.session(), &input.marks(), options, overlay);
    if (result.summary.background.rfind("estimated", 0) != 0) state.SkipWithError("the estimate was refused");
    summary_fps = result.summary.frames_per_second;
  }
  if (!overlay.empty()) std::filesystem::remove(overlay);
  state.SetItemsProcessed(state.iterations() * EstimationSession::kFrames);
  state.counters["summary_fps"] = summary_fps;
}
BENCHMARK(BM_TrackEstimatedBackground)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]).rfind("--benchmark", 0) == 0) {
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
  }
  if (argc > 1 && std::filesystem::is_directory(argv[1])) {
    const Session session = io::LoadSession(argv[1]);
    MarkerTable marks;
    if (session.markers) marks = io::LoadMarkers(*session.markers);
    std::vector<int> counts;
    for (int i = 2; i < argc; ++i) counts.push_back(std::atoi(argv[i]));
    if (counts.empty()) counts = {1, 2};
    for (int threads : counts) {
      for (int run = 0; run < 3; ++run) {
        tracking::TrackingOptions options;
        options.threads = threads;
        const tracking::TrackingResult result =
            tracking::TrackArm(session, session.markers ? &marks : nullptr, options, "");
        std::printf("%s, %d frames, background %s, %d worker thread(s) + decoder: %6.1f frames/s (%d ok)\n", argv[1],
                    result.summary.frames, result.summary.background.c_str(), threads, result.summary.frames_per_second,
                    result.summary.ok_frames);
      }
    }
    return 0;
  }
  const int frames = argc > 1 ? std::atoi(argv[1]) : 300;
  const std::filesystem::path folder =
      std::filesystem::temp_directory_path() / ("octoarm_tracking_bench_" + std::to_string(::getpid()));
  RodParameters rod;
  synth::RenderParameters render;  // 640x480 mp4
  render.fps = 30;
  synth::RenderSession(SwingingArm(rod.length_m, frames, render.fps), rod, render, folder.string());
  const Session session = io::LoadSession(folder.string());
  const MarkerTable marks = io::LoadMarkers(*session.markers);
  std::vector<int> thread_counts;
  for (int i = 2; i < argc; ++i) thread_counts.push_back(std::atoi(argv[i]));
  if (thread_counts.empty()) thread_counts = {1, 2};
  for (bool with_background : {true, false}) {
    Session s = session;
    if (!with_background) s.background.reset();
    for (int threads : thread_counts) {
      for (bool overlay : {false, true}) {
        tracking::TrackingOptions options;
        options.threads = threads;
        const std::string overlay_path = overlay ? (folder / "overlay.mp4").string() : "";
        const tracking::TrackingResult result = tracking::TrackArm(s, &marks, options, overlay_path);
        std::printf(
            "640x480 mp4, %d frames, background %-22s, %d worker thread(s) + decoder, overlay %-3s: %6.1f frames/s (%d "
            "ok)\n",
            result.summary.frames, result.summary.background.c_str(), threads, overlay ? "yes" : "no",
            result.summary.frames_per_second, result.summary.ok_frames);
      }
    }
  }
  std::filesystem::remove_all(folder);
  return 0;
}
