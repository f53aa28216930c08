#pragma once
// The mark term of the planar smoothing cost (Kim et al. 2022):
// 1/2 chi_r |x(s_i) - x_hat_i|^2 for a mark seen at x_hat_i whose arc length
// along the arm is s_i. x(s) is the rod's position at s, interpolated along
// the element that holds s:
//   x(s) = sum_{j<k} h t_j + (s - k h) t_k,   t_j = (cos theta_j, sin theta_j),
// so the residual depends on the angles theta_0..theta_k only. The angles
// are one parameter block of size N (one block keeps Ceres' per-block
// bookkeeping small: the problem is small and dense). Evaluate is analytic:
//   d x(s) / d theta_j = h n_j (j < k),  (s - k h) n_k (j = k),
// with n_j = (-sin theta_j, cos theta_j). The templated operator() is the
// same residual for ceres::DynamicAutoDiffCostFunction (used by the tests to
// cross-check the Jacobian).

#include <ceres/cost_function.h>

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "reconstruction/cost_functions/planar_rod.h"

namespace octoarm::reconstruction {

class MarkPositionCost : public ceres::CostFunction {
 public:
  // observed_m: the mark in the lab frame (base at the origin); arclength_m:
  // its arc length s_i; sqrt_chi_r: sqrt of the mark weight chi_r [N/m].
  MarkPositionCost(const Eigen::Vector2d& observed_m, double arclength_m, double element_length_m, int elements,
                   double sqrt_chi_r)
      : observed_m_(observed_m),
        arclength_m_(arclength_m),
        element_length_m_(element_length_m),
        elements_(elements),
        element_(ElementAt(arclength_m, element_length_m, elements)),
        sqrt_chi_r_(sqrt_chi_r) {
    set_num_residuals(2);
    mutable_parameter_block_sizes()->push_back(elements);
  }

  // The last angle this residual depends on: theta_0 .. theta_{element()}.
  int element() const { return element_; }

  template <typename T>
  bool operator()(T const* const* theta_rad, T* residual) const {
    T x(0.0), y(0.0);
    for (int j = 0; j < element_; ++j) {
      x += T(element_length_m_) * cos(theta_rad[0][j]);
      y += T(element_length_m_) * sin(theta_rad[0][j]);
    }
    const double rest_m = arclength_m_ - element_ * element_length_m_;
    x += T(rest_m) * cos(theta_rad[0][element_]);
    y += T(rest_m) * sin(theta_rad[0][element_]);
    residual[0] = T(sqrt_chi_r_) * (x - T(observed_m_.x()));
    residual[1] = T(sqrt_chi_r_) * (y - T(observed_m_.y()));
    return true;
  }

  bool Evaluate(double const* const* theta_rad, double* residuals, double** jacobians) const override {
    double x = 0.0, y = 0.0;
    const double rest_m = arclength_m_ - element_ * element_length_m_;
    double* jacobian = jacobians != nullptr ? jacobians[0] : nullptr;  // 2 x N, row-major
    for (int j = 0; j < elements_; ++j) {
      if (j > element_) {
        if (jacobian != nullptr) jacobian[j] = jacobian[elements_ + j] = 0.0;
        continue;
      }
      const double length_m = j < element_ ? element_length_m_ : rest_m;
      const double c = std::cos(theta_rad[0][j]), s = std::sin(theta_rad[0][j]);
      x += length_m * c;
      y += length_m * s;
      if (jacobian != nullptr) {
        jacobian[j] = -sqrt_chi_r_ * length_m * s;             // d r_x / d theta_j
        jacobian[elements_ + j] = sqrt_chi_r_ * length_m * c;  // d r_y / d theta_j
      }
    }
    residuals[0] = sqrt_chi_r_ * (x - observed_m_.x());
    residuals[1] = sqrt_chi_r_ * (y - observed_m_.y());
    return true;
  }

  static MarkPositionCost* Create(const Eigen::Vector2d& observed_m, double arclength_m, double element_length_m,
                                  int elements, double sqrt_chi_r) {
    return new MarkPositionCost(observed_m, arclength_m, element_length_m, elements, sqrt_chi_r);
  }

 private:
  const Eigen::Vector2d observed_m_;
  const double arclength_m_;
  const double element_length_m_;
  const int elements_;
  const int element_;
  const double sqrt_chi_r_;
};

}  // namespace octoarm::reconstruction
