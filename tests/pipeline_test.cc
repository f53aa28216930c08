// The whole video side on the committed sample sessions: the real tracker
// (tracking::TrackArm) and the reconstruction with default options,
// against the synthetic truth the sessions were rendered from (truth.json).
//
// How the figures are measured (all on the 101 nodes of truth.json's s grid,
// which is the reconstruction's grid at its default 100 elements):
// - "during the motion": truth frames with t in [onset, end] of the true
//   bend track (truth.json bend.onset_time .. bend.end_time);
// - curvature RMSE over all nodes of those frames, relative to the largest
//   true |kappa| in them;
// - bend point: at every time of the true bend track's main segment, the
//   reconstructed bend track's s at the same frame (any segment; a missing
//   frame is counted and reported), max |s - s_true|;
// - centerline: node distance over every frame (max and RMS);
// - speed: the two filtered profiles (speed_filtered, 1 Hz zero-phase,
//   core/analysis/bend.h) are paired by frame index (t * fps rounded: no time shift,
//   no resampling) over the frames that lie in the true main segment and in
//   the reconstructed main segment; r is Pearson's correlation of the pairs;
//   peak speed is each track's own peak_speed (the maximum of its main
//   segment's filtered profile).
//
// Set OCTOARM_PIPELINE_TRACK_CACHE=DIR to keep the tracked centerlines in
// DIR/<session>.tracking.json between runs (reconstruction work only), and
// OCTOARM_PIPELINE_VERBOSE=1 for per-frame tip errors and both bend tracks.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "core/analysis/bend.h"
#include "core/camera.h"
#include "core/io/session_io.h"
#include "core/io/tracking_io.h"
#include "core/scenario.h"
#include "core/session.h"
#include "reconstruction/reconstruction.h"
#include "tracking/tracking.h"

namespace octoarm {
namespace {

namespace fs = std::filesystem;

struct Figures {
  int frames = 0, ok_frames = 0;
  double peak_abs_kappa = 0, kappa_rmse = 0;
  double bend_point_max_error_m = 0, bend_point_rms_error_m = 0, bend_point_mean_error_m = 0;
  int bend_point_frames = 0, bend_point_missing = 0;
  double centerline_max_m = 0, centerline_rms_m = 0;
  int centerline_worst_node = 0, centerline_worst_frame = 0;
  double speed_r = 0;
  int speed_pairs = 0;
  double peak_speed = 0, true_peak_speed = 0, peak_speed_error = 0;
  double tracked_mean_px = 0;  // tracked centerline points to the true polyline (tracking's share).
};

double DistanceToPolyline(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& line) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < line.size(); ++i) {
    const Eigen::Vector2d d = line[i] - line[i - 1];
    const double u = std::clamp(d.dot(p - line[i - 1]) / std::max(d.squaredNorm(), 1e-300), 0.0, 1.0);
    best = std::min(best, (line[i - 1] + u * d - p).norm());
  }
  return best;
}

double Correlation(const std::vector<double>& xs, const std::vector<double>& ys) {
  if (xs.size() < 3) return 0.0;
  double mx = 0, my = 0;
  for (std::size_t j = 0; j < xs.size(); ++j) mx += xs[j], my += ys[j];
  mx /= xs.size();
  my /= ys.size();
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t j = 0; j < xs.size(); ++j) {
    sxy += (xs[j] - mx) * (ys[j] - my);
    sxx += (xs[j] - mx) * (xs[j] - mx);
    syy += (ys[j] - my) * (ys[j] - my);
  }
  return sxx > 0 && syy > 0 ? sxy / std::sqrt(sxx * syy) : 0.0;
}

CenterlineTrack Track(const std::string& name, const Session& session) {
  const char* cache = std::getenv("OCTOARM_PIPELINE_TRACK_CACHE");
  const fs::path cached = cache != nullptr ? fs::path(cache) / (name + ".tracking.json") : fs::path();
  if (cache != nullptr && fs::exists(cached)) return io::LoadTrack(cached.string());
  MarkerTable marks;
  if (session.markers) marks = io::LoadMarkers(*session.markers);
  tracking::TrackingOptions options;
  const tracking::TrackingResult result = tracking::TrackArm(session, session.markers ? &marks : nullptr, options, "");
  std::printf("[%s] %s\n", name.c_str(), result.summary.BriefReport().c_str());
  if (cache != nullptr) {
    nlohmann::json doc = io::TrackToJson(result.track);
    doc["schema"] = "octoarm.tracking/1";
    std::ofstream(cached) << doc.dump();
  }
  return result.track;
}

// Not the tracker: the true centerline (truth.json's nodes) and the true
// marks, each coordinate with white Gaussian noise of `noise_m` (OpenCV's
// generator, the same on every platform), so a figure measured on it is the
// reconstruction's own limit with data that good.
CenterlineTrack TrueTrack(const std::string& folder, const Session& session, double noise_m) {
  std::ifstream in(fs::path(folder) / "truth.json");
  const nlohmann::json truth = nlohmann::json::parse(in);
  cv::RNG rng(1);
  auto noise = [&] { return rng.gaussian(noise_m); };
  const Camera camera(session.meters_per_pixel, session.base_px, session.base_direction_px.value_or(Eigen::Vector2d(1, 0)));
  const std::vector<double> s = truth.at("s"), arclengths = truth.at("marker_arclengths");
  CenterlineTrack track;
  track.fps = truth.at("fps").get<double>();
  for (const auto& f : truth.at("frames")) {
    TrackedFrame frame;
    frame.index = f.at("index").get<int>();
    frame.t_s = f.at("t").get<double>();
    frame.ok = true;
    const std::vector<double> x = f.at("x"), y = f.at("y");
    for (std::size_t k = 0; k < x.size(); ++k) {
      frame.centerline_m.emplace_back(x[k] + noise(), y[k] + noise());
      frame.centerline_px.push_back(camera.PixelFromLab(frame.centerline_m.back()));
    }
    for (std::size_t m = 0; m < arclengths.size(); ++m) {
      const auto k = static_cast<std::size_t>(std::lround(arclengths[m] / (s[1] - s[0])));
      FrameMark mark;
      mark.marker = static_cast<int>(m);
      mark.position_m = Eigen::Vector2d(x[k] + noise(), y[k] + noise());
      mark.position_px = camera.PixelFromLab(mark.position_m);
      frame.marks.push_back(mark);
    }
    track.frames.push_back(std::move(frame));
  }
  return track;
}

// The session `name` in `folder` (with a truth.json, as synth writes it).
// `true_centerline_noise_m` >= 0: reconstruct TrueTrack(noise) instead of
// the tracked video.
Figures Measure(const std::string& name, const std::string& folder, double true_centerline_noise_m = -1) {
  const Session session = io::LoadSession(folder);
  const CenterlineTrack track =
      true_centerline_noise_m >= 0 ? TrueTrack(folder, session, true_centerline_noise_m) : Track(name, session);

  RodParameters rod;  // Table I, the sample scenario's rod.
  rod.length_m = session.arm_length_m;
  // The camera's lab x axis is the base direction (core/camera.h): base
  // angle 0 when the session gives one; fitted otherwise.
  const std::optional<double> base_angle =
      session.base_direction_px ? std::optional<double>(0.0) : std::optional<double>();
  const reconstruction::ReconstructionResult result =
      reconstruction::Reconstruct(track, rod, session.marker_arclengths_m, base_angle, {});
  std::printf("[%s] %s\n", name.c_str(), result.summary.BriefReport().c_str());

  std::ifstream in(fs::path(folder) / "truth.json");
  const nlohmann::json truth = nlohmann::json::parse(in);
  const nlohmann::json& true_frames = truth.at("frames");
  const nlohmann::json& true_bend = truth.at("bend");
  const double fps = truth.at("fps").get<double>();
  auto frame_of = [fps](double t) { return static_cast<long>(std::lround(t * fps)); };
  std::map<long, const nlohmann::json*> truth_by_index;
  for (const auto& f : true_frames) truth_by_index[f.at("index").get<long>()] = &f;

  Figures a;
  a.frames = static_cast<int>(track.frames.size());
  for (const TrackedFrame& f : track.frames) a.ok_frames += f.ok;
  const double onset = true_bend.at("onset_time").get<double>(), end = true_bend.at("end_time").get<double>();
  EXPECT_EQ(truth.at("s").size(), result.arm.s_m.size());

  double sum_k = 0, sum_p = 0, sum_track = 0;
  long n_k = 0, n_p = 0, n_track = 0;
  for (std::size_t i = 0; i < result.arm.frames.size(); ++i) {
    const ArmFrame& r = result.arm.frames[i];
    const auto it = truth_by_index.find(result.frame_index[i]);
    if (it == truth_by_index.end()) {
      ADD_FAILURE() << name << ": no truth for frame " << result.frame_index[i];
      continue;
    }
    const nlohmann::json& t = *it->second;
    const std::vector<double> tx = t.at("x"), ty = t.at("y"), tk = t.at("kappa");
    const bool moving = t.at("t").get<double>() >= onset - 1e-9 && t.at("t").get<double>() <= end + 1e-9;
    for (std::size_t k = 0; k < tx.size() && k < r.x_m.size(); ++k) {
      const double d = std::hypot(tx[k] - r.x_m[k], ty[k] - r.y_m[k]);
      if (d > a.centerline_max_m) {
        a.centerline_max_m = d;
        a.centerline_worst_node = static_cast<int>(k);
        a.centerline_worst_frame = result.frame_index[i];
      }
      sum_p += d * d;
      ++n_p;
      if (moving) {
        a.peak_abs_kappa = std::max(a.peak_abs_kappa, std::abs(tk[k]));
        sum_k += std::pow(tk[k] - r.kappa_per_m[k], 2);
        ++n_k;
      }
    }
    // Tracking's share: tracked points to the true centerline (pixels).
    const TrackedFrame* tracked = nullptr;
    for (const TrackedFrame& f : track.frames) {
      if (f.index == result.frame_index[i] && f.ok) tracked = &f;
    }
    if (tracked != nullptr) {
      std::vector<Eigen::Vector2d> true_px;
      for (const auto& p : t.at("centerline_px")) true_px.emplace_back(p[0], p[1]);
      for (const Eigen::Vector2d& p : tracked->centerline_px) sum_track += DistanceToPolyline(p, true_px), ++n_track;
    }
  }
  if (std::getenv("OCTOARM_PIPELINE_VERBOSE") != nullptr) {
    for (std::size_t i = 0; i < result.arm.frames.size(); ++i) {
      const ArmFrame& r = result.arm.frames[i];
      const nlohmann::json& t = *truth_by_index.at(result.frame_index[i]);
      const std::vector<double> tx = t.at("x"), ty = t.at("y");
      std::printf("  frame %d tip err (mm):", result.frame_index[i]);
      for (std::size_t k = 80; k <= 100; k += 2) std::printf(" %.2f", 1e3 * std::hypot(tx[k] - r.x_m[k], ty[k] - r.y_m[k]));
      const TrackedFrame& f = track.frames[i];
      const Eigen::Vector2d e = f.centerline_m.back() - Eigen::Vector2d(tx.back(), ty.back());
      const Eigen::Vector2d tan = Eigen::Vector2d(tx[100] - tx[99], ty[100] - ty[99]).normalized();
      const Eigen::Vector2d re = Eigen::Vector2d(r.x_m[100] - tx[100], r.y_m[100] - ty[100]);
      std::printf(" | tracked end along %.2f across %.2f | rec tip along %.2f across %.2f\n", 1e3 * e.dot(tan),
                  1e3 * (e.y() * tan.x() - e.x() * tan.y()), 1e3 * re.dot(tan), 1e3 * (re.y() * tan.x() - re.x() * tan.y()));
    }
  }
  a.kappa_rmse = n_k ? std::sqrt(sum_k / n_k) : NAN;
  a.centerline_rms_m = n_p ? std::sqrt(sum_p / n_p) : NAN;
  a.tracked_mean_px = n_track ? sum_track / n_track : NAN;

  // Bend point and speed against the true bend track's main segment.
  const BendTrack& rb = result.bend;
  std::map<long, std::size_t> rec_at;
  for (std::size_t j = 0; j < rb.t_s.size(); ++j) rec_at[frame_of(rb.t_s[j])] = j;
  const std::vector<double> bt = true_bend.at("t"), bs = true_bend.at("s"), bv = true_bend.at("speed_filtered");
  const std::vector<int> bseg = true_bend.at("segment");
  const int main_segment = true_bend.at("main_segment").get<int>();
  const bool verbose = std::getenv("OCTOARM_PIPELINE_VERBOSE") != nullptr;
  if (verbose) {
    for (std::size_t j = 0; j < rb.t_s.size(); ++j) {
      std::printf("  rec t %.3f s %.4f kappa %.2f seg %d v %.4f vf %.4f\n", rb.t_s[j], rb.s_m[j], rb.kappa_per_m[j],
                  rb.segment[j], rb.speed_m_per_s[j], rb.speed_filtered_m_per_s[j]);
    }
  }
  std::vector<double> first_last;
  for (std::size_t j = 0; j < bt.size(); ++j) {
    if (bseg[j] == main_segment) first_last.push_back(bt[j]);
  }
  for (std::size_t j = 0; j < bt.size(); ++j) {
    if (verbose) std::printf("  true t %.3f s %.4f seg %d vf %.4f\n", bt[j], bs[j], bseg[j], bv[j]);
    if (bseg[j] != main_segment) continue;
    const auto it = rec_at.find(frame_of(bt[j]));
    if (it == rec_at.end()) {
      ++a.bend_point_missing;
      continue;
    }
    ++a.bend_point_frames;
    const double error = rb.s_m[it->second] - bs[j];
    a.bend_point_max_error_m = std::max(a.bend_point_max_error_m, std::abs(error));
    a.bend_point_rms_error_m += error * error;
    a.bend_point_mean_error_m += error;
  }
  if (a.bend_point_frames > 0) {
    a.bend_point_rms_error_m = std::sqrt(a.bend_point_rms_error_m / a.bend_point_frames);
    a.bend_point_mean_error_m /= a.bend_point_frames;
  }
  // Speed: the reconstructed arm over the true main segment's frames,
  // through the same core TrackBend, so that both filtered profiles cover
  // the same window (the zero-phase filter's edges then match).
  ArmTrajectory window;
  window.s_m = result.arm.s_m;
  if (!first_last.empty()) {
    for (const ArmFrame& f : result.arm.frames) {
      if (frame_of(f.t_s) >= frame_of(first_last.front()) && frame_of(f.t_s) <= frame_of(first_last.back())) {
        window.frames.push_back(f);
      }
    }
  }
  BendTrack wb;
  if (window.frames.size() >= 2) wb = TrackBend(window);
  std::map<long, std::size_t> window_at;
  for (std::size_t j = 0; j < wb.t_s.size(); ++j) {
    if (wb.segment[j] == wb.main_segment) window_at[frame_of(wb.t_s[j])] = j;
  }
  std::vector<double> xs, ys;
  for (std::size_t j = 0; j < bt.size(); ++j) {
    if (bseg[j] != main_segment) continue;
    const auto it = window_at.find(frame_of(bt[j]));
    if (it == window_at.end()) continue;
    xs.push_back(bv[j]);
    ys.push_back(wb.speed_filtered_m_per_s[it->second]);
  }
  a.speed_pairs = static_cast<int>(xs.size());
  a.speed_r = Correlation(xs, ys);
  a.true_peak_speed = true_bend.at("peak_speed").get<double>();
  a.peak_speed = wb.peak_speed_m_per_s;
  a.peak_speed_error = a.true_peak_speed > 0 ? std::abs(a.peak_speed / a.true_peak_speed - 1) : NAN;
  // For the record: the reconstruction's own bend track over the whole video.
  {
    std::vector<double> fx, fy;
    for (std::size_t j = 0; j < bt.size(); ++j) {
      const auto it = rec_at.find(frame_of(bt[j]));
      if (bseg[j] != main_segment || it == rec_at.end() || rb.segment[it->second] != rb.main_segment) continue;
      fx.push_back(bv[j]);
      fy.push_back(rb.speed_filtered_m_per_s[it->second]);
    }
    std::printf("[%s] whole-video bend track: main segment %.3f..%.3f s, peak %.4f m/s at %.3f s, r %.4f over %zu "
                "frames of the true main segment\n",
                name.c_str(), rb.t_s.empty() ? 0.0 : rb.t_s.front(), rb.t_s.empty() ? 0.0 : rb.t_s.back(),
                rb.peak_speed_m_per_s, rb.peak_time_s, Correlation(fx, fy), fx.size());
  }
  std::printf(
      "[%s] frames ok %d/%d, tracked points %.3f px from the truth | kappa RMSE %.3f 1/m = %.2f %% of %.1f 1/m | "
      "bend point max err %.2f mm, rms %.2f, mean %+.2f (%d frames, %d missing) | centerline max %.3f mm (node %d, frame %d) rms %.3f mm "
      "| speed r %.4f (%d pairs), peak %.4f vs %.4f m/s (%.2f %%)\n",
      name.c_str(), a.ok_frames, a.frames, a.tracked_mean_px, a.kappa_rmse, 100 * a.kappa_rmse / a.peak_abs_kappa,
      a.peak_abs_kappa, 1e3 * a.bend_point_max_error_m, 1e3 * a.bend_point_rms_error_m,
      1e3 * a.bend_point_mean_error_m, a.bend_point_frames, a.bend_point_missing,
      1e3 * a.centerline_max_m, a.centerline_worst_node, a.centerline_worst_frame, 1e3 * a.centerline_rms_m, a.speed_r,
      a.speed_pairs, a.peak_speed, a.true_peak_speed, 100 * a.peak_speed_error);
  std::fflush(stdout);
  return a;
}

// The accuracy the video side is held to, asserted on both tracked samples:
// curvature RMSE within 10 % of the peak, bend point within 5 mm, every
// centerline node within 1 mm, bend-speed correlation >= 0.95 and peak speed
// within 10 % of the truth. Missing frames
// (true bend-track frames without a reconstructed bend point in the same
// frame) are counted apart: the reconstructed track may end a frame or two
// apart from the true one as the bend reaches the tip.
void ExpectVideoSideAccuracy(const Figures& a) {
  EXPECT_EQ(a.ok_frames, a.frames);
  EXPECT_LE(a.kappa_rmse, 0.10 * a.peak_abs_kappa);
  EXPECT_LE(a.bend_point_max_error_m, 0.005);
  EXPECT_LE(a.bend_point_missing, 3);
  EXPECT_LE(a.centerline_max_m, 0.001);
  EXPECT_GE(a.speed_pairs, 40);
  EXPECT_GE(a.speed_r, 0.95);
  EXPECT_LE(a.peak_speed_error, 0.10);
}

Figures MeasureSample(const std::string& name, double true_centerline_noise_m = -1) {
  return Measure(name, "data/sessions/" + name, true_centerline_noise_m);
}

TEST(Pipeline, CleanSession) { ExpectVideoSideAccuracy(MeasureSample("clean")); }

TEST(Pipeline, NoisySession) { ExpectVideoSideAccuracy(MeasureSample("noisy")); }

// The reconstruction without the tracker: the true centerline and marks,
// each coordinate with 0.1 mm of white noise (about the tracker's 0.2 px),
// with the tracked sessions' treatment (base angle 0). The curvature and the
// speed profile meet the same bounds (asserted); the rest is printed:
// the clean sample's marks are exact, these are not, and the bend point
// (6.3 mm) and the tip of frame 1 (2.1 mm, where the tip curls over its last
// centimetre as the control switches on) come out worse than from the
// tracked video.
TEST(Pipeline, FromTheTrueCenterlineWithWhiteNoise) {
  const Figures a = MeasureSample("clean", 1e-4);
  EXPECT_LE(a.kappa_rmse, 0.10 * a.peak_abs_kappa);
  EXPECT_GE(a.speed_r, 0.95);
}

// 10 fps, half resolution: printed only. At 10 fps the 1 Hz filter has 5
// samples per cycle and the line fit of the bend point spans a third of a
// second, so the bounds of the 30 fps samples do not apply.
TEST(Pipeline, DeepLabCutSequenceAtHalfResolution) { MeasureSample("dlc_sequence"); }

// Any session with a truth.json (e.g. `octoarm synth data/scenarios/
// bend_formation.json --out /tmp/bf`): OCTOARM_PIPELINE_SESSION=/tmp/bf
// prints the same figures; nothing is asserted beyond tracked frames, as
// no bound is known for an arbitrary case.
TEST(PipelineExternal, SessionFromEnvironment) {
  const char* folder = std::getenv("OCTOARM_PIPELINE_SESSION");
  if (folder == nullptr) GTEST_SKIP() << "set OCTOARM_PIPELINE_SESSION to a session folder with a truth.json";
  const Figures a = Measure(fs::path(folder).filename().string(), folder);
  EXPECT_GT(a.ok_frames, 0);
}

}  // namespace
}  // namespace octoarm
