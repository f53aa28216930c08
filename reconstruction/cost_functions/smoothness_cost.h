#pragma once
// The smoothness term of the planar smoothing cost (Kim et al. 2022):
// 1/2 chi_u int (d kappa / ds)^2 ds, as a forward difference between two
// neighbouring curvature points. Each curvature is a difference of element
// angles, so the residual involves three consecutive angles:
//   kappa_left  = (theta_b - theta_a) / spacing_left
//   kappa_right = (theta_c - theta_b) / spacing_right
//   r = sqrt(chi_u * ds) * (kappa_right - kappa_left) / ds,
// ds the distance between the two curvature points.

#include <ceres/autodiff_cost_function.h>

#include <cmath>

namespace octoarm::reconstruction {

class SmoothnessCost {
 public:
  // chi_u_n_m4: smoothness weight; spacing_left_m / spacing_right_m: the
  // angle spacings of the two curvatures; ds_m: their distance.
  SmoothnessCost(double chi_u_n_m4, double spacing_left_m, double spacing_right_m, double ds_m)
      : sqrt_weight_(std::sqrt(chi_u_n_m4 * ds_m)),
        spacing_left_m_(spacing_left_m),
        spacing_right_m_(spacing_right_m),
        ds_m_(ds_m) {}

  template <typename T>
  bool operator()(const T* const theta_a_rad, const T* const theta_b_rad, const T* const theta_c_rad,
                  T* residual) const {
    const T kappa_left = (theta_b_rad[0] - theta_a_rad[0]) / T(spacing_left_m_);
    const T kappa_right = (theta_c_rad[0] - theta_b_rad[0]) / T(spacing_right_m_);
    residual[0] = T(sqrt_weight_) * (kappa_right - kappa_left) / T(ds_m_);
    return true;
  }

  static ceres::CostFunction* Create(double chi_u_n_m4, double spacing_left_m, double spacing_right_m, double ds_m) {
    return new ceres::AutoDiffCostFunction<SmoothnessCost, 1, 1, 1, 1>(
        new SmoothnessCost(chi_u_n_m4, spacing_left_m, spacing_right_m, ds_m));
  }

 private:
  const double sqrt_weight_;
  const double spacing_left_m_, spacing_right_m_, ds_m_;
};

}  // namespace octoarm::reconstruction
