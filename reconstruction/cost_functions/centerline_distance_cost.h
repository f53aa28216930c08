#pragma once
// The centerline term: a tracked centerline point p is pulled towards the
// nearest point of the rod, along the normal of the element nearest to it,
//   r = sqrt(w) n_k . (p - x_k),
// x_k the element's first node and n_k its normal; where p lies beyond a
// corner's convex side (its foot clamped at the node x_m between two
// elements) r = +-sqrt(w) |p - x_m|, on the side n_k gives: r is the signed
// distance to the rod and continuous as the nearest element changes
// (planar_rod.h, SignedDistance). Distance to the nearest
// point rather than "point j sits at arc length j/M * L": the tracked
// centerline can be shorter (tip lost) or longer (a blob at the tip) than
// the arm and slides along it with segmentation noise, and a fixed arc
// length assignment would then stretch or compress the arm against its
// inextensibility. Sliding along the arm is pinned by the base and the marks.
// The first and last elements extend as lines beyond the ends, so a tracked
// line longer than the arm aligns the tip's direction instead of dragging
// the tip node outwards.
//
// The nearest element is chosen anew at each evaluation (a discrete choice
// made on values); for a fixed choice the residual is smooth, with
//   d r / d theta_j = -sqrt(w) h cos(theta_k - theta_j)   (j < k),
//   d r / d theta_k = -sqrt(w) t_k . (p - x_k),           0 (j > k);
// at a node x_m, d r / d theta_j = -r / |p - x_m| h n_j . (p - x_m) / |p - x_m|
// for j < m, 0 else.
// It depends on every element angle (one parameter block of size N).

#include <ceres/cost_function.h>

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <vector>

#include "reconstruction/cost_functions/planar_rod.h"

namespace octoarm::reconstruction {

class CenterlineDistanceCost : public ceres::CostFunction {
 public:
  // point_m: tracked point in the lab frame (base at the origin);
  // sqrt_weight: sqrt of its weight [sqrt(N/m)].
  CenterlineDistanceCost(const Eigen::Vector2d& point_m, double element_length_m, int elements, double sqrt_weight)
      : point_m_(point_m), element_length_m_(element_length_m), elements_(elements), sqrt_weight_(sqrt_weight) {
    set_num_residuals(1);
    mutable_parameter_block_sizes()->push_back(elements);
  }

  // The element nearest to the point for the given angles, and its first node.
  template <typename T>
  int NearestElement(T const* const* theta_rad, T* node_x, T* node_y) const {
    double x = 0.0, y = 0.0, best = std::numeric_limits<double>::infinity();
    int nearest = 0;
    T bx(0.0), by(0.0), nx(0.0), ny(0.0);
    for (int j = 0; j < elements_; ++j) {
      const double th = ValueOf(theta_rad[0][j]);
      const double c = std::cos(th), s = std::sin(th);
      const double d2 =
          ElementDistanceSquared(point_m_.x() - x, point_m_.y() - y, c, s, element_length_m_, j, elements_);
      if (d2 < best) {
        best = d2;
        nearest = j;
        bx = nx;
        by = ny;
      }
      nx += T(element_length_m_) * cos(theta_rad[0][j]);
      ny += T(element_length_m_) * sin(theta_rad[0][j]);
      x += element_length_m_ * c;
      y += element_length_m_ * s;
    }
    *node_x = bx;
    *node_y = by;
    return nearest;
  }

  template <typename T>
  bool operator()(T const* const* theta_rad, T* residual) const {
    T xk, yk;
    const int k = NearestElement(theta_rad, &xk, &yk);
    const T& th = theta_rad[0][k];
    const T dx = T(point_m_.x()) - xk, dy = T(point_m_.y()) - yk;
    const T along_normal = -sin(th) * dx + cos(th) * dy;
    const ElementProjection p = ProjectOntoElement(ValueOf(dx), ValueOf(dy), std::cos(ValueOf(th)),
                                                   std::sin(ValueOf(th)), element_length_m_, k, elements_);
    if (p.node < 0 || p.SquaredDistance() == 0) {
      residual[0] = T(sqrt_weight_) * along_normal;
      return true;
    }
    const double foot = p.node == k ? 0.0 : element_length_m_;
    const T ex = dx - T(foot) * cos(th), ey = dy - T(foot) * sin(th);
    const T distance = sqrt(ex * ex + ey * ey);
    residual[0] = T(sqrt_weight_) * (ValueOf(along_normal) < 0 ? -distance : distance);
    return true;
  }

  bool Evaluate(double const* const* theta_rad, double* residuals, double** jacobians) const override {
    double xk = 0.0, yk = 0.0;
    const int k = NearestElement(theta_rad, &xk, &yk);
    const double th = theta_rad[0][k];
    const double c = std::cos(th), s = std::sin(th);
    const double dx = point_m_.x() - xk, dy = point_m_.y() - yk;
    const ElementProjection p = ProjectOntoElement(dx, dy, c, s, element_length_m_, k, elements_);
    const double r = SignedDistance(dx, dy, c, s, p);
    residuals[0] = sqrt_weight_ * r;
    if (jacobians == nullptr) return true;
    double* jacobian = jacobians[0];
    if (jacobian == nullptr) return true;
    if (p.node >= 0 && p.SquaredDistance() > 0) {
      // The point's distance to node m: the node moves by h n_j per theta_j, j < m.
      const double scale = -sqrt_weight_ * element_length_m_ * r / p.SquaredDistance();
      for (int j = 0; j < elements_; ++j) {
        jacobian[j] = j < p.node ? scale * (-std::sin(theta_rad[0][j]) * p.ex + std::cos(theta_rad[0][j]) * p.ey) : 0.0;
      }
      return true;
    }
    for (int j = 0; j < k; ++j) {
      // cos(theta_k - theta_j) = c cos(theta_j) + s sin(theta_j)
      jacobian[j] = -sqrt_weight_ * element_length_m_ * (c * std::cos(theta_rad[0][j]) + s * std::sin(theta_rad[0][j]));
    }
    jacobian[k] = -sqrt_weight_ * (c * dx + s * dy);
    for (int j = k + 1; j < elements_; ++j) jacobian[j] = 0.0;
    return true;
  }

  static CenterlineDistanceCost* Create(const Eigen::Vector2d& point_m, double element_length_m, int elements,
                                        double sqrt_weight) {
    return new CenterlineDistanceCost(point_m, element_length_m, elements, sqrt_weight);
  }

 private:
  const Eigen::Vector2d point_m_;
  const double element_length_m_;
  const int elements_;
  const double sqrt_weight_;
};

}  // namespace octoarm::reconstruction
