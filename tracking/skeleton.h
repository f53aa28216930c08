#pragma once
// Tracking-internal: the skeleton of a binary mask as a pixel graph:
// thinning (ximgproc's rules), then every skeleton pixel a vertex
// linked to its 8-neighbours. A diagonal link is dropped where the two
// pixels are also joined through a shared 4-neighbour, so thinning's
// staircase corners do not form three-pixel loops.

#include <functional>
#include <opencv2/core.hpp>
#include <vector>

#include "tracking/tracking.h"

namespace octoarm::tracking {

// Zhang-Suen or Guo-Hall thinning of `mask` (CV_8U, nonzero: foreground),
// 0/255: the same pixels as cv::ximgproc::thinning on the mask padded by one
// pixel of background, but each pass visits the current contour only.
cv::Mat Thin(const cv::Mat& mask, ThinningMethod method);

class SkeletonGraph {
 public:
  // Thins `mask` (CV_8U, 0/255: OpenCV's thinning needs 255, not 1) and builds the graph.
  static SkeletonGraph FromMask(const cv::Mat& mask, ThinningMethod method);

  int size() const { return static_cast<int>(pixels_.size()); }
  bool removed(int v) const { return removed_[v]; }
  const cv::Point& pixel(int v) const { return pixels_[v]; }
  // Live neighbours of `v` (removed vertices skipped).
  std::vector<int> Neighbors(int v) const;
  int Degree(int v) const;
  // Live vertices with one neighbour.
  std::vector<int> Endpoints() const;
  // The live vertex nearest to `point`; -1 when the graph is empty.
  int Nearest(const cv::Point2d& point) const;

  // Removes every end branch (endpoint up to, not including, a junction of
  // degree >= 3) shorter than `min_length_px(junction pixel)`, all at once,
  // `passes` times or until nothing changes. Returns the branches removed.
  int PruneSpurs(const std::function<double(const cv::Point&)>& min_length_px, int passes);

  // Dijkstra from `source` with edge lengths 1 and sqrt(2); unreachable: +inf / -1.
  void ShortestPaths(int source, std::vector<double>& distance_px, std::vector<int>& previous) const;
  // The vertices from the source to `target` along `previous`.
  static std::vector<int> PathTo(int target, const std::vector<int>& previous);

 private:
  std::vector<cv::Point> pixels_;
  std::vector<std::vector<int>> adjacency_;
  std::vector<bool> removed_;
};

}  // namespace octoarm::tracking
