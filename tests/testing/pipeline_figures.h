#pragma once
// The whole video side measured against a session's synthetic truth
// (truth.json): the real tracker (tracking::TrackArm) and the reconstruction
// with default options, as the pipeline tests and the base-end tests hold them.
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
// DIR/<session>.tracking.json between runs (reconstruction work only),
// OCTOARM_PIPELINE_VERBOSE=1 for per-frame tip errors, the mean curvature
// error of the first nodes and both bend tracks,
// and OCTOARM_PIPELINE_CHI_C=X to reconstruct at chi_c = X N/m instead of
// choosing it (a sweep of the figures by hand; the goldens are then not
// compared).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/analysis/bend.h"
#include "core/camera.h"
#include "core/io/session_io.h"
#include "core/io/tracking_io.h"
#include "core/scenario.h"
#include "core/session.h"
#include "core/statistics.h"
#include "reconstruction/reconstruction.h"
#include "tests/testing/truth.h"
#include "tracking/tracking.h"

namespace octoarm::testing {

namespace fs = std::filesystem;

struct Figures {
  int frames = 0, ok_frames = 0;
  double peak_abs_kappa = 0, kappa_rmse = 0;
  double bend_point_max_error_m = 0, bend_point_rms_error_m = 0, bend_point_mean_error_m = 0;
  double bend_point_median_error_m = 0;  // of |s - s_true|.
  int bend_point_frames = 0, bend_point_missing = 0;
  double centerline_max_m = 0, centerline_rms_m = 0, centerline_mean_m = 0;
  int centerline_worst_node = 0, centerline_worst_frame = 0;
  double speed_r = 0;
  int speed_pairs = 0;
  double peak_speed = 0, true_peak_speed = 0, peak_speed_error = 0;
  double tracked_mean_px = 0;  // tracked centerline points to the true polyline (tracking's share).
  // Per node, reconstructed minus true curvature over the frames during the
  // motion: the sign and reach of a bias at the base (OCTOARM_PIPELINE_VERBOSE).
  std::vector<double> kappa_mean_error_per_m;
};

inline CenterlineTrack Track(const std::string& name, const Session& session) {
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
inline CenterlineTrack TrueTrack(const nlohmann::json& truth, const Session& session, double noise_m) {
  cv::RNG rng(1);
  auto noise = [&] { return rng.gaussian(noise_m); };
  const Camera camera(session.meters_per_pixel, session.base_px,
                      session.base_direction_px.value_or(Eigen::Vector2d(1, 0)));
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

// The frame a time falls on: t * fps rounded (no time shift, no resampling).
inline long FrameOf(double t_s, double fps) { return static_cast<long>(std::lround(t_s * fps)); }

// truth.json's bend track (the true one).
struct TrueBend {
  std::vector<double> t_s, s_m, speed_filtered;
  std::vector<int> segment;
  int main_segment = 0;
  double onset_s = 0, end_s = 0, peak_speed = 0;
};
// Which filtered bend-point speed the figures pair: in the lab (the
// clamped samples), or relative to the base, its translation removed (the
// samples whose base moves).
enum class MeasuredSpeed { kBendPointLab, kBendPointBaseRelative };
inline const char* TruthKey(MeasuredSpeed speed) {
  return speed == MeasuredSpeed::kBendPointLab ? "speed_filtered" : "speed_base_relative_filtered";
}
inline const std::vector<double>& Filtered(const BendTrack& track, MeasuredSpeed speed) {
  return speed == MeasuredSpeed::kBendPointLab ? track.speed_filtered_m_per_s
                                               : track.base_relative_speed_filtered_m_per_s;
}

inline TrueBend LoadTrueBend(const nlohmann::json& truth, MeasuredSpeed speed) {
  const nlohmann::json& bend = truth.at("bend");
  TrueBend b;
  b.t_s = bend.at("t").get<std::vector<double>>();
  b.s_m = bend.at("s").get<std::vector<double>>();
  b.speed_filtered = bend.at(TruthKey(speed)).get<std::vector<double>>();
  b.segment = bend.at("segment").get<std::vector<int>>();
  b.main_segment = bend.at("main_segment").get<int>();
  b.onset_s = bend.at("onset_time").get<double>();
  b.end_s = bend.at("end_time").get<double>();
  b.peak_speed = 0;
  for (std::size_t j = 0; j < b.t_s.size(); ++j) {
    if (b.segment[j] == b.main_segment) b.peak_speed = std::max(b.peak_speed, b.speed_filtered[j]);
  }
  return b;
}

// truth.json's frames by their index.
inline std::map<long, const nlohmann::json*> TruthByIndex(const nlohmann::json& truth) {
  std::map<long, const nlohmann::json*> by_index;
  for (const auto& f : truth.at("frames")) by_index[f.at("index").get<long>()] = &f;
  return by_index;
}

// A bend track's entries by frame.
inline std::map<long, std::size_t> ByFrame(const BendTrack& track, double fps) {
  std::map<long, std::size_t> at;
  for (std::size_t j = 0; j < track.t_s.size(); ++j) at[FrameOf(track.t_s[j], fps)] = j;
  return at;
}

inline bool Verbose() { return std::getenv("OCTOARM_PIPELINE_VERBOSE") != nullptr; }

// OCTOARM_PIPELINE_CHI_C, when set.
inline std::optional<double> GivenChiC() {
  const char* chi_c = std::getenv("OCTOARM_PIPELINE_CHI_C");
  if (chi_c == nullptr) return std::nullopt;
  return std::stod(chi_c);
}

inline reconstruction::ReconstructionResult ReconstructTrack(const std::string& name, const Session& session,
                                                             const CenterlineTrack& track) {
  RodParameters rod;  // Table I, the sample scenario's rod.
  rod.length_m = session.arm_length_m;
  // As `octoarm reconstruct`: the base angle is fitted in every frame.
  reconstruction::ReconstructionOptions options;
  options.chi_c_n_per_m = GivenChiC();
  reconstruction::ReconstructionResult result =
      reconstruction::Reconstruct(track, rod, session.marker_arclengths_m, std::nullopt, options);
  std::printf("[%s] %s\n", name.c_str(), result.summary.BriefReport().c_str());
  return result;
}

// Node by node against the truth frame of the same index: the centerline
// over every frame, the curvature over the frames during the motion.
// `arm` is result.arm in memory.
inline void MeasureCenterlineAndCurvature(const std::string& name, const nlohmann::json& truth,
                                          const TrueBend& true_bend, const reconstruction::ReconstructionResult& result,
                                          const ArmTrajectory& arm, Figures& a) {
  const std::map<long, const nlohmann::json*> truth_by_index = TruthByIndex(truth);
  double sum_k = 0, sum_p = 0;
  long n_k = 0, n_p = 0, moving_frames = 0;
  for (std::size_t i = 0; i < arm.frames.size(); ++i) {
    const ArmFrame& r = arm.frames[i];
    const auto it = truth_by_index.find(result.frame_index[i]);
    if (it == truth_by_index.end()) {
      ADD_FAILURE() << name << ": no truth for frame " << result.frame_index[i];
      continue;
    }
    const nlohmann::json& t = *it->second;
    const std::vector<double> tx = t.at("x"), ty = t.at("y"), tk = t.at("kappa");
    const double t_s = t.at("t").get<double>();
    const bool moving = t_s >= true_bend.onset_s - 1e-9 && t_s <= true_bend.end_s + 1e-9;
    if (moving) ++moving_frames;
    if (moving && a.kappa_mean_error_per_m.size() < tx.size()) a.kappa_mean_error_per_m.resize(tx.size(), 0.0);
    for (std::size_t k = 0; k < tx.size() && k < r.x_m.size(); ++k) {
      const double d = std::hypot(tx[k] - r.x_m[k], ty[k] - r.y_m[k]);
      if (d > a.centerline_max_m) {
        a.centerline_max_m = d;
        a.centerline_worst_node = static_cast<int>(k);
        a.centerline_worst_frame = result.frame_index[i];
      }
      sum_p += d * d;
      a.centerline_mean_m += d;
      ++n_p;
      if (moving) {
        a.peak_abs_kappa = std::max(a.peak_abs_kappa, std::abs(tk[k]));
        sum_k += std::pow(tk[k] - r.kappa_per_m[k], 2);
        a.kappa_mean_error_per_m[k] += r.kappa_per_m[k] - tk[k];
        ++n_k;
      }
    }
  }
  a.kappa_rmse = n_k ? std::sqrt(sum_k / n_k) : NAN;
  for (double& e : a.kappa_mean_error_per_m) e /= static_cast<double>(moving_frames);
  a.centerline_rms_m = n_p ? std::sqrt(sum_p / n_p) : NAN;
  a.centerline_mean_m = n_p ? a.centerline_mean_m / n_p : NAN;
}

// OCTOARM_PIPELINE_VERBOSE: per frame, the reconstruction's error near the
// tip, and the tracked and reconstructed tips along and across the true tangent.
inline void PrintTipErrors(const nlohmann::json& truth, const CenterlineTrack& track,
                           const reconstruction::ReconstructionResult& result, const ArmTrajectory& arm) {
  const std::map<long, const nlohmann::json*> truth_by_index = TruthByIndex(truth);
  for (std::size_t i = 0; i < arm.frames.size(); ++i) {
    const ArmFrame& r = arm.frames[i];
    const nlohmann::json& t = *truth_by_index.at(result.frame_index[i]);
    const std::vector<double> tx = t.at("x"), ty = t.at("y");
    std::printf("  frame %d tip err (mm):", result.frame_index[i]);
    for (std::size_t k = 80; k <= 100; k += 2)
      std::printf(" %.2f", 1e3 * std::hypot(tx[k] - r.x_m[k], ty[k] - r.y_m[k]));
    const TrackedFrame& f = track.frames[i];
    const Eigen::Vector2d e = f.centerline_m.back() - Eigen::Vector2d(tx.back(), ty.back());
    const Eigen::Vector2d tan = Eigen::Vector2d(tx[100] - tx[99], ty[100] - ty[99]).normalized();
    const Eigen::Vector2d re = Eigen::Vector2d(r.x_m[100] - tx[100], r.y_m[100] - ty[100]);
    std::printf(" | tracked end along %.2f across %.2f | rec tip along %.2f across %.2f\n", 1e3 * e.dot(tan),
                1e3 * (e.y() * tan.x() - e.x() * tan.y()), 1e3 * re.dot(tan),
                1e3 * (re.y() * tan.x() - re.x() * tan.y()));
  }
}

// The reconstructed bend track's s at every frame of the true main segment.
inline void MeasureBendPoint(const TrueBend& true_bend, const BendTrack& rb, double fps, Figures& a) {
  const std::map<long, std::size_t> rec_at = ByFrame(rb, fps);
  const bool verbose = Verbose();
  if (verbose) {
    for (std::size_t j = 0; j < rb.t_s.size(); ++j) {
      std::printf("  rec t %.3f s %.4f kappa %.2f seg %d v %.4f vf %.4f\n", rb.t_s[j], rb.s_m[j], rb.kappa_per_m[j],
                  rb.segment[j], rb.speed_m_per_s[j], rb.speed_filtered_m_per_s[j]);
    }
  }
  std::vector<double> errors;
  for (std::size_t j = 0; j < true_bend.t_s.size(); ++j) {
    if (verbose) {
      std::printf("  true t %.3f s %.4f seg %d vf %.4f\n", true_bend.t_s[j], true_bend.s_m[j], true_bend.segment[j],
                  true_bend.speed_filtered[j]);
    }
    if (true_bend.segment[j] != true_bend.main_segment) continue;
    const auto it = rec_at.find(FrameOf(true_bend.t_s[j], fps));
    if (it == rec_at.end()) {
      ++a.bend_point_missing;
      continue;
    }
    ++a.bend_point_frames;
    const double error = rb.s_m[it->second] - true_bend.s_m[j];
    errors.push_back(std::abs(error));
    a.bend_point_max_error_m = std::max(a.bend_point_max_error_m, std::abs(error));
    a.bend_point_rms_error_m += error * error;
    a.bend_point_mean_error_m += error;
  }
  if (a.bend_point_frames > 0) {
    a.bend_point_rms_error_m = std::sqrt(a.bend_point_rms_error_m / a.bend_point_frames);
    a.bend_point_mean_error_m /= a.bend_point_frames;
    a.bend_point_median_error_m = Median(errors);
  }
}

// Speed: the reconstructed arm over the true main segment's frames, through
// the same core TrackBend, so that both filtered profiles cover the same
// window (the zero-phase filter's edges then match).
inline void MeasureSpeed(const TrueBend& true_bend, const ArmTrajectory& arm, double fps, MeasuredSpeed speed,
                         Figures& a) {
  std::vector<double> main_t;
  for (std::size_t j = 0; j < true_bend.t_s.size(); ++j) {
    if (true_bend.segment[j] == true_bend.main_segment) main_t.push_back(true_bend.t_s[j]);
  }
  ArmTrajectory window;
  window.s_m = arm.s_m;
  if (!main_t.empty()) {
    for (const ArmFrame& f : arm.frames) {
      if (FrameOf(f.t_s, fps) >= FrameOf(main_t.front(), fps) && FrameOf(f.t_s, fps) <= FrameOf(main_t.back(), fps)) {
        window.frames.push_back(f);
      }
    }
  }
  BendTrack wb;
  if (window.frames.size() >= 2) wb = TrackBend(window);
  std::map<long, std::size_t> window_at;
  for (std::size_t j = 0; j < wb.t_s.size(); ++j) {
    if (wb.segment[j] == wb.main_segment) window_at[FrameOf(wb.t_s[j], fps)] = j;
  }
  std::vector<double> xs, ys;
  for (std::size_t j = 0; j < true_bend.t_s.size(); ++j) {
    if (true_bend.segment[j] != true_bend.main_segment) continue;
    const auto it = window_at.find(FrameOf(true_bend.t_s[j], fps));
    if (it == window_at.end()) continue;
    xs.push_back(true_bend.speed_filtered[j]);
    ys.push_back(Filtered(wb, speed)[it->second]);
  }
  a.speed_pairs = static_cast<int>(xs.size());
  a.speed_r = PearsonCorrelation(xs, ys);
  a.true_peak_speed = true_bend.peak_speed;
  a.peak_speed = 0;
  for (std::size_t j = 0; j < wb.t_s.size(); ++j) {
    if (wb.segment[j] == wb.main_segment) a.peak_speed = std::max(a.peak_speed, Filtered(wb, speed)[j]);
  }
  a.peak_speed_error = a.true_peak_speed > 0 ? std::abs(a.peak_speed / a.true_peak_speed - 1) : NAN;
}

// For the record: the reconstruction's own bend track over the whole video.
inline void PrintWholeVideoBendTrack(const std::string& name, const TrueBend& true_bend, const BendTrack& rb,
                                     double fps) {
  const std::map<long, std::size_t> rec_at = ByFrame(rb, fps);
  std::vector<double> fx, fy;
  for (std::size_t j = 0; j < true_bend.t_s.size(); ++j) {
    const auto it = rec_at.find(FrameOf(true_bend.t_s[j], fps));
    if (true_bend.segment[j] != true_bend.main_segment || it == rec_at.end() ||
        rb.segment[it->second] != rb.main_segment) {
      continue;
    }
    fx.push_back(true_bend.speed_filtered[j]);
    fy.push_back(rb.speed_filtered_m_per_s[it->second]);
  }
  std::printf(
      "[%s] whole-video bend track: main segment %.3f..%.3f s, peak %.4f m/s at %.3f s, r %.4f over %zu "
      "frames of the true main segment\n",
      name.c_str(), rb.t_s.empty() ? 0.0 : rb.t_s.front(), rb.t_s.empty() ? 0.0 : rb.t_s.back(), rb.peak_speed_m_per_s,
      rb.peak_time_s, PearsonCorrelation(fx, fy), fx.size());
}

inline void PrintFigures(const std::string& name, const Figures& a) {
  std::printf(
      "[%s] frames ok %d/%d, tracked points %.3f px from the truth | kappa RMSE %.3f 1/m = %.2f %% of %.1f 1/m | "
      "bend point max err %.2f mm, median %.2f, rms %.2f, mean %+.2f (%d frames, %d missing) | centerline max %.3f mm "
      "(node %d, frame %d) rms %.3f mm mean %.3f mm "
      "| speed r %.4f (%d pairs), peak %.4f vs %.4f m/s (%.2f %%)\n",
      name.c_str(), a.ok_frames, a.frames, a.tracked_mean_px, a.kappa_rmse, 100 * a.kappa_rmse / a.peak_abs_kappa,
      a.peak_abs_kappa, 1e3 * a.bend_point_max_error_m, 1e3 * a.bend_point_median_error_m,
      1e3 * a.bend_point_rms_error_m, 1e3 * a.bend_point_mean_error_m, a.bend_point_frames, a.bend_point_missing,
      1e3 * a.centerline_max_m, a.centerline_worst_node, a.centerline_worst_frame, 1e3 * a.centerline_rms_m,
      1e3 * a.centerline_mean_m, a.speed_r, a.speed_pairs, a.peak_speed, a.true_peak_speed, 100 * a.peak_speed_error);
  std::fflush(stdout);
}

// The figures of `track`, a track of the session in `folder`.
inline Figures MeasureTrack(const std::string& name, const std::string& folder, const CenterlineTrack& track,
                            MeasuredSpeed speed = MeasuredSpeed::kBendPointLab) {
  const Session session = io::LoadSession(folder);
  const nlohmann::json truth = LoadTruth(folder);
  const reconstruction::ReconstructionResult result = ReconstructTrack(name, session, track);
  EXPECT_EQ(truth.at("s").size(), result.arm.s_m.size());
  const TrueBend true_bend = LoadTrueBend(truth, speed);
  const double fps = truth.at("fps").get<double>();

  Figures a;
  // Tracking's share: tracked points to the true centerline (pixels).
  const TrackError tracked = CompareTrack(track, truth, name);
  a.frames = tracked.frames;
  a.ok_frames = tracked.ok_frames;
  a.tracked_mean_px = tracked.ok_frames > 0 ? tracked.mean_px : NAN;
  const ArmTrajectory arm = result.arm.Trajectory();
  MeasureCenterlineAndCurvature(name, truth, true_bend, result, arm, a);
  if (Verbose()) {
    PrintTipErrors(truth, track, result, arm);
    std::printf("[%s] mean curvature error (1/m), nodes 0-10:", name.c_str());
    for (std::size_t k = 0; k <= 10 && k < a.kappa_mean_error_per_m.size(); ++k)
      std::printf(" %+.2f", a.kappa_mean_error_per_m[k]);
    std::printf("\n");
  }
  MeasureBendPoint(true_bend, result.bend, fps, a);
  MeasureSpeed(true_bend, arm, fps, speed, a);
  PrintWholeVideoBendTrack(name, true_bend, result.bend, fps);
  PrintFigures(name, a);
  return a;
}

// The session `name` in `folder` (with a truth.json, as synth writes it).
// `true_centerline_noise_m` >= 0: reconstruct TrueTrack(noise) instead of
// the tracked video.
inline Figures Measure(const std::string& name, const std::string& folder, double true_centerline_noise_m = -1,
                       MeasuredSpeed speed = MeasuredSpeed::kBendPointLab) {
  const Session session = io::LoadSession(folder);
  const CenterlineTrack track = true_centerline_noise_m >= 0
                                    ? TrueTrack(LoadTruth(folder), session, true_centerline_noise_m)
                                    : Track(name, session);
  return MeasureTrack(name, folder, track, speed);
}

}  // namespace octoarm::testing
