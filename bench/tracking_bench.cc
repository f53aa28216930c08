// Tracking speed end to end: decode + segment + skeleton +
// centerline (+ overlay), frames/s on a rendered 640x480 mp4 session.
// Usage: tracking_bench [frames=300] [threads...]; prints one line per run.
//        tracking_bench SESSION_DIR [threads...]: an existing session
//        (e.g. data/sessions/clean), 3 runs per thread count, no overlay.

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
#include "tracking/tracking.h"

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

}  // namespace

int main(int argc, char** argv) {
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
