#pragma once
// Tracking-internal: from a frame's arm mask to its ordered, sub-pixel,
// uniformly resampled centerline.

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/session.h"
#include "tracking/segmenter.h"
#include "tracking/skeleton.h"
#include "tracking/tracking.h"

namespace octoarm::tracking {

struct CenterlineResult {
  bool ok = false;
  std::string reason;                                 // when not ok.
  std::vector<Eigen::Vector2d> centerline_px;         // base to tip, options.points points (empty if not found).
  std::vector<double> radius_px;                      // local half-width of the mask at each point.
  Eigen::Vector2d base_px = Eigen::Vector2d::Zero();  // where the centerline starts.
  // The tracked base end: the skeleton end nearest to the given base,
  // followed along the arm's ridge to where the arm ends (its cut, or the
  // image edge it enters from); nullopt when the mask has no skeleton.
  std::optional<Eigen::Vector2d> tracked_base_px;
  double tracked_base_radius_px = 0;  // the arm's radius there.
  // The given base's distance from the arm's proximal axis (the arm followed
  // to the mask's end near it): small for a base on the arm's root whatever
  // the end's shape; nullopt with tracked_base_px.
  std::optional<double> base_axis_offset_px;
};

// `marks` are the frame's marks (any likelihood; filtered here). The
// centerline starts at `base_px`, or with `start_at_tracked_base` at the
// tracked base end near it (at `base_px` when none is found).
CenterlineResult ExtractCenterline(const Segmentation& segmentation, const Eigen::Vector2d& base_px,
                                   const std::vector<Mark>& marks, const CenterlineOptions& options,
                                   bool start_at_tracked_base = false);

// True when two non-adjacent segments of the polyline intersect.
bool SelfIntersects(const std::vector<Eigen::Vector2d>& polyline);

}  // namespace octoarm::tracking
