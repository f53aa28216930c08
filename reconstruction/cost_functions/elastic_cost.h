#pragma once
// The elastic term of the planar smoothing cost (Kim et al. 2022, planar
// form): 1/2 int EI kappa^2 ds, discretised at one curvature point with its
// Voronoi length. kappa is the difference of two neighbouring element
// angles over their distance, so the residual is linear in the angles:
//   r = sqrt(EI * voronoi_length) * (theta_b - theta_a) / spacing.
// At the base the "left angle" is the base tangent and the spacing h/2.

#include <ceres/autodiff_cost_function.h>

#include <cmath>

namespace octoarm::reconstruction {

class ElasticCost {
 public:
  // bending_stiffness_n_m2: EI at the curvature point; voronoi_length_m:
  // the arc length it stands for; spacing_m: distance between the points
  // where theta_a and theta_b are taken.
  ElasticCost(double bending_stiffness_n_m2, double voronoi_length_m, double spacing_m)
      : sqrt_weight_(std::sqrt(bending_stiffness_n_m2 * voronoi_length_m)), spacing_m_(spacing_m) {}

  template <typename T>
  bool operator()(const T* const theta_a_rad, const T* const theta_b_rad, T* residual) const {
    residual[0] = T(sqrt_weight_) * (theta_b_rad[0] - theta_a_rad[0]) / T(spacing_m_);
    return true;
  }

  static ceres::CostFunction* Create(double bending_stiffness_n_m2, double voronoi_length_m, double spacing_m) {
    return new ceres::AutoDiffCostFunction<ElasticCost, 1, 1, 1>(
        new ElasticCost(bending_stiffness_n_m2, voronoi_length_m, spacing_m));
  }

 private:
  const double sqrt_weight_;  // sqrt(N m^2 * m)
  const double spacing_m_;
};

}  // namespace octoarm::reconstruction
