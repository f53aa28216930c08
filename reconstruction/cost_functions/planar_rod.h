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

// Squared distance to element j (of n, direction (c, s), length h) of a
// point at (dx, dy) from the element's first node; the first and last
// elements extend as lines beyond the rod's ends. The rule by which a
// tracked centerline point picks the element it is pulled to (the nearest).
inline double ElementDistanceSquared(double dx, double dy, double c, double s, double h, int j, int n) {
  double u = c * dx + s * dy;  // foot along the element
  if (j > 0 && u < 0) u = 0;
  if (j + 1 < n && u > h) u = h;
  const double ex = dx - u * c, ey = dy - u * s;
  return ex * ex + ey * ey;
}

}  // namespace octoarm::reconstruction
