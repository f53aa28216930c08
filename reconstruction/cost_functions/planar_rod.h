#pragma once
// Forward kinematics of the discretised planar rod shared by the position
// cost functions: N elements of length h from a base at the lab origin,
// element k at angle theta_k, node k+1 = node k + h (cos theta_k, sin theta_k).
// The unknowns of the smoothing problem are the element angles (one Ceres
// parameter block of size 1 each): a node position then depends on the
// angles before it only, with d x_m / d theta_j = h n_j (n_j the element
// normal), so analytic Jacobians cost O(N) per residual.

#include <ceres/jet.h>

#include <cmath>
#include <type_traits>

namespace octoarm::reconstruction {

// The value part of a scalar or of a ceres::Jet: discrete choices inside a
// templated functor (which element a point falls on) are made on values.
inline double ValueOf(double v) { return v; }
template <typename T, int N>
double ValueOf(const ceres::Jet<T, N>& v) {
  return ValueOf(v.a);
}

// Index of the element that holds arc length `s_m` (clamped to the rod).
inline int ElementAt(double s_m, double element_length_m, int elements) {
  const int k = static_cast<int>(std::floor(s_m / element_length_m));
  return k < 0 ? 0 : (k >= elements ? elements - 1 : k);
}

// A point seen from element j (of n, direction (c, s), length h): (dx, dy)
// is the point minus the element's first node. The foot of the
// perpendicular is clamped to the element, except beyond the rod's ends:
// the first and last elements extend as lines.
struct ElementProjection {
  double foot_m = 0.0;        // along the element from its first node.
  int node = -1;              // the node the foot is clamped at (j or j + 1); -1: on the element's line.
  double ex = 0.0, ey = 0.0;  // from the foot to the point.
  double SquaredDistance() const { return ex * ex + ey * ey; }
};
inline ElementProjection ProjectOntoElement(double dx, double dy, double c, double s, double h, int j, int n) {
  ElementProjection p;
  p.foot_m = c * dx + s * dy;
  if (j > 0 && p.foot_m < 0) {
    p.foot_m = 0;
    p.node = j;
  }
  if (j + 1 < n && p.foot_m > h) {
    p.foot_m = h;
    p.node = j + 1;
  }
  p.ex = dx - p.foot_m * c;
  p.ey = dy - p.foot_m * s;
  return p;
}

// The rule by which a tracked centerline point picks the element it is
// pulled to: the nearest, by this squared distance.
inline double ElementDistanceSquared(double dx, double dy, double c, double s, double h, int j, int n) {
  return ProjectOntoElement(dx, dy, c, s, h, j, n).SquaredDistance();
}

// The signed distance of the point to the rod, seen from its nearest
// element j: along the element's normal (-s, c) where the foot lies on it,
// else the distance to the node the foot is clamped at, with the side the
// normal gives. Continuous where the nearest element changes: beyond a
// corner's convex side both neighbours clamp to the shared node, and the
// distance to either's line would jump between the two.
inline double SignedDistance(double dx, double dy, double c, double s, const ElementProjection& p) {
  const double along_normal = -s * dx + c * dy;
  if (p.node < 0) return along_normal;
  const double distance = std::sqrt(p.SquaredDistance());
  return along_normal < 0 ? -distance : distance;
}

}  // namespace octoarm::reconstruction
