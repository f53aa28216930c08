#pragma once
// A session's ground truth (truth.json, as synth writes it) and a tracked
// centerline track measured against it, in pixels: the one measurement of
// the tests that hold tracking to the truth.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/centerline.h"
#include "core/polyline.h"

namespace octoarm::testing {

// The truth.json of a session folder.
inline nlohmann::json LoadTruth(const std::string& folder) {
  std::ifstream in(std::filesystem::path(folder) / "truth.json");
  nlohmann::json truth = nlohmann::json::parse(in);
  EXPECT_EQ(truth.at("schema"), "octoarm.truth/1");
  return truth;
}

// A truth frame's centerline_px, base to tip.
inline std::vector<Eigen::Vector2d> TrueCenterlinePx(const nlohmann::json& frame) {
  std::vector<Eigen::Vector2d> points;
  for (const auto& p : frame.at("centerline_px")) points.emplace_back(p[0], p[1]);
  return points;
}

// One frame's tracked centerline against the true one.
struct CenterlineError {
  double distance_sum_px = 0;  // over the tracked points, each to the true polyline.
  int points = 0;
  double coverage_px = 0;  // the worst distance from a true point to the tracked polyline (catches short tracks).
  double tip_px = 0, base_px = 0;  // from the tracked end to the true one.
  double tip_along_px = 0;         // the tip error along the true last segment (+: beyond the true tip).

  double MeanPx() const { return distance_sum_px / points; }
};

inline CenterlineError CompareCenterline(const std::vector<Eigen::Vector2d>& tracked_px,
                                         const std::vector<Eigen::Vector2d>& true_px) {
  CenterlineError e;
  for (const Eigen::Vector2d& p : tracked_px) e.distance_sum_px += ProjectOntoPolyline(p, true_px).distance;
  e.points = static_cast<int>(tracked_px.size());
  for (const Eigen::Vector2d& p : true_px)
    e.coverage_px = std::max(e.coverage_px, ProjectOntoPolyline(p, tracked_px).distance);
  e.tip_px = (tracked_px.back() - true_px.back()).norm();
  e.base_px = (tracked_px.front() - true_px.front()).norm();
  const Eigen::Vector2d tangent = (true_px.back() - true_px[true_px.size() - 2]).normalized();
  e.tip_along_px = (tracked_px.back() - true_px.back()).dot(tangent);
  return e;
}

// A whole track against the truth, over its ok frames.
struct TrackError {
  int frames = 0, ok_frames = 0;
  double mean_px = 0;              // over every tracked point of the ok frames.
  double worst_frame_mean_px = 0;  // the worst frame's mean.
  double mean_tip_px = 0, max_tip_px = 0;
  double mean_base_px = 0, max_base_px = 0;
  double max_coverage_px = 0;
  double tip_along_px = 0;  // mean over the ok frames.
};

// Sees each ok frame with its true centerline and error, in frame order (a
// test's own report of outliers).
using FrameVisitor =
    std::function<void(const TrackedFrame&, const std::vector<Eigen::Vector2d>& true_px, const CenterlineError&)>;

// Every ok frame against the truth frame of its index; a frame that is not
// ok is printed under `label` with its reason.
inline TrackError CompareTrack(const CenterlineTrack& track, const nlohmann::json& truth, const std::string& label,
                               const FrameVisitor& visit = {}) {
  const nlohmann::json& true_frames = truth.at("frames");
  TrackError a;
  double sum = 0;
  int count = 0;
  for (const TrackedFrame& frame : track.frames) {
    ++a.frames;
    if (!frame.ok) {
      std::printf("[%s] frame %d not ok: %s\n", label.c_str(), frame.index, frame.reason.c_str());
      continue;
    }
    ++a.ok_frames;
    const std::vector<Eigen::Vector2d> true_px = TrueCenterlinePx(true_frames.at(frame.index));
    const CenterlineError e = CompareCenterline(frame.centerline_px, true_px);
    sum += e.distance_sum_px;
    count += e.points;
    a.worst_frame_mean_px = std::max(a.worst_frame_mean_px, e.MeanPx());
    a.max_coverage_px = std::max(a.max_coverage_px, e.coverage_px);
    a.mean_tip_px += e.tip_px;
    a.max_tip_px = std::max(a.max_tip_px, e.tip_px);
    a.mean_base_px += e.base_px;
    a.max_base_px = std::max(a.max_base_px, e.base_px);
    a.tip_along_px += e.tip_along_px;
    if (visit) visit(frame, true_px, e);
  }
  if (a.ok_frames > 0) {
    a.mean_tip_px /= a.ok_frames;
    a.mean_base_px /= a.ok_frames;
    a.tip_along_px /= a.ok_frames;
  }
  if (count > 0) a.mean_px = sum / count;
  return a;
}

}  // namespace octoarm::testing
