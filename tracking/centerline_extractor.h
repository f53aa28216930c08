#pragma once
// Tracking-internal: from a frame's arm mask to its ordered, sub-pixel,
// uniformly resampled centerline.

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/session.h"
#include "tracking/segmenter.h"
#include "tracking/skeleton.h"
#include "tracking/tracking.h"

namespace octoarm::tracking {

struct CenterlineResult {
  bool ok = false;
  std::string reason;                          // when not ok.
  std::vector<Eigen::Vector2d> centerline_px;  // base to tip, options.points points (empty if not found).
  std::vector<double> radius_px;               // local half-width of the mask at each point.
};

// `marks` are the frame's marks (any likelihood; filtered here).
CenterlineResult ExtractCenterline(const Segmentation& segmentation, const Eigen::Vector2d& base_px,
                                   const std::vector<Mark>& marks, const CenterlineOptions& options);

// True when two non-adjacent segments of the polyline intersect.
bool SelfIntersects(const std::vector<Eigen::Vector2d>& polyline);

}  // namespace octoarm::tracking
