#pragma once
// Plane polylines (ordered points): the nearest point of a segment or a
// polyline, length, resampling and cutting in arc length. One implementation
// for the renderer, the tracker, the controller's closest point s_bar, the
// contact model and the reconstruction.

#include <Eigen/Core>
#include <vector>

namespace octoarm {

// The point of segment [a, b] nearest to `point`: a + fraction (b - a).
struct SegmentProjection {
  double fraction = 0.0;  // in [0, 1]; 0 for a segment of zero length.
  Eigen::Vector2d nearest = Eigen::Vector2d::Zero();
  double squared_distance = 0.0;
};
SegmentProjection ProjectOntoSegment(const Eigen::Vector2d& point, const Eigen::Vector2d& a, const Eigen::Vector2d& b);

// The point of a polyline nearest to `point`, found segment by segment; on a
// tie the segment nearer the start wins.
struct PolylineProjection {
  int segment = -1;  // index i of segment [p_i, p_i+1]; -1 for an empty polyline, 0 for a single point.
  double fraction = 0.0;
  Eigen::Vector2d nearest = Eigen::Vector2d::Zero();
  double distance = 0.0;  // infinity for an empty polyline.
};
PolylineProjection ProjectOntoPolyline(const Eigen::Vector2d& point, const std::vector<Eigen::Vector2d>& polyline);
// The same for the columns of a 2 x n matrix (the rod's node positions).
PolylineProjection ProjectOntoPolyline(const Eigen::Vector2d& point, const Eigen::Matrix2Xd& polyline);

// Sum of the segment lengths.
double PolylineLength(const std::vector<Eigen::Vector2d>& polyline);

// `count` points at uniform arc length along the polyline, first and last kept.
std::vector<Eigen::Vector2d> ResampleUniform(const std::vector<Eigen::Vector2d>& polyline, int count);

// The polyline up to arc length `length` from its start (all of it when it
// is shorter), resampled uniformly to its own point count.
std::vector<Eigen::Vector2d> CutPolyline(const std::vector<Eigen::Vector2d>& polyline, double length);

// y(at) for samples y at increasing x: linear between samples, held at the
// end values outside them. x and y are non-empty and of equal size.
double InterpolateLinear(const std::vector<double>& x, const std::vector<double>& y, double at);

}  // namespace octoarm
