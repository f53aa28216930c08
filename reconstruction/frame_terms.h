#pragma once
// The terms of one frame's cost J as both frame solvers build them (private
// to the stage): the rod prior's terms, the residual weights and the robust
// losses (Ceres' own loss functions, so rho is the same for both).

#include <ceres/loss_function.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>

#include "reconstruction/cost_functions/rod_prior_cost.h"
#include "reconstruction/smoother.h"

namespace octoarm::reconstruction {

// How far from a free base tangent the elastic term is left out. With the
// base angle free, 1/2 int EI kappa^2 ds makes a moment-free base the
// natural boundary condition of the fit (EI kappa(0) = chi_u kappa''(0),
// nearly kappa(0) = 0 at the weights chosen), whatever the data say: a
// clamped arm's base curvature is pulled to zero over the smoother's kernel
// length. The fit is a beam on the data's elastic foundation, of stiffness
// k = chi_c rho (rho tracked points per metre), whose kernel decays as
// exp(-u / (sqrt 2 l)) sin(u / (sqrt 2 l) + pi / 4), l = (EI(0) / k)^(1/4):
// the layer reaches its first zero, u = 3 pi / (2 sqrt 2) l. The
// smoothness term alone holds the curvature there (natural condition
// kappa' = 0: the curvature carried to the base), so the layer reaches no
// further than its length sqrt(chi_u / mean EI), and is none without it or
// without centerline data.
inline double FreeBaseLayerLength(const RodGrid& grid, const FrameWeights& weights) {
  const double foundation_n_per_m2 = weights.chi_c_n_per_m * weights.centerline_points_per_m;
  if (!(foundation_n_per_m2 > 0) || grid.bending_stiffness_n_m2.empty()) return 0.0;
  const double kernel_m = std::pow(grid.bending_stiffness_n_m2[0] / foundation_n_per_m2, 0.25);
  const double smoothness_length_m = std::sqrt(weights.chi_u_n_m4 / grid.mean_bending_stiffness_n_m2);
  return std::min(3.0 * std::numbers::pi / (2.0 * std::numbers::sqrt2) * kernel_m, smoothness_length_m);
}

// The elastic term at the N curvature points (the base one from the base
// tangent to the first element: distance h/2, Voronoi length h/2; with the
// base angle fitted, none within FreeBaseLayerLength of the base) and the
// smoothness term between consecutive curvature points; not finalised.
inline void AddRodPriorTerms(const RodGrid& grid, const FrameWeights& weights, bool fit_base_angle,
                             RodPriorCost& prior) {
  const int n = grid.elements;
  const double h = grid.element_length_m;
  const double layer_m = fit_base_angle ? FreeBaseLayerLength(grid, weights) : 0.0;
  if (layer_m <= 0.0) prior.AddElastic(ElasticCost(grid.bending_stiffness_n_m2[0], 0.5 * h, 0.5 * h), -1, 0);
  for (int k = 1; k < n; ++k) {
    if (k * h >= layer_m) prior.AddElastic(ElasticCost(grid.bending_stiffness_n_m2[k], h, h), k - 1, k);
  }
  if (weights.chi_u_n_m4 > 0 && n >= 2) {
    prior.AddSmoothness(SmoothnessCost(weights.chi_u_n_m4, 0.5 * h, h, h), -1, 0, 1);
    for (int k = 1; k + 1 < n; ++k) prior.AddSmoothness(SmoothnessCost(weights.chi_u_n_m4, h, h, h), k - 1, k, k + 1);
    // kappa at the tip is zero: the "right" curvature (theta_c - theta_b)
    // vanishes with c = b, and the residual is (0 - kappa_{N-1}) / h.
    if (weights.free_tip) prior.AddSmoothness(SmoothnessCost(weights.chi_u_n_m4, h, h, h), n - 2, n - 1, n - 1);
  }
}

// An average of m tracked points has noise sigma / sqrt(m): weight m chi_c.
inline double CenterlineSqrtWeight(const FrameWeights& weights, int point_count) {
  return std::sqrt(weights.chi_c_n_per_m * point_count);
}
inline double MarkSqrtWeight(const FrameWeights& weights) { return std::sqrt(weights.chi_r_n_per_m); }

// The loss of a residual kind with its scale in residual units (the same
// for every centerline average as for one point); null: none.
inline std::unique_ptr<ceres::LossFunction> MakeLoss(RobustLoss kind, double sqrt_weight, double scale_m) {
  const double scale = sqrt_weight * scale_m;
  if (!(scale > 0)) return nullptr;
  switch (kind) {
    case RobustLoss::kHuber:
      return std::make_unique<ceres::HuberLoss>(scale);
    case RobustLoss::kCauchy:
      return std::make_unique<ceres::CauchyLoss>(scale);
    case RobustLoss::kNone:
      break;
  }
  return nullptr;
}
inline std::unique_ptr<ceres::LossFunction> CenterlineLoss(const FrameWeights& weights) {
  return MakeLoss(weights.centerline_loss, std::sqrt(weights.chi_c_n_per_m), weights.centerline_loss_m);
}
inline std::unique_ptr<ceres::LossFunction> MarkLoss(const FrameWeights& weights) {
  return MakeLoss(weights.mark_loss, std::sqrt(weights.chi_r_n_per_m), weights.mark_loss_m);
}

}  // namespace octoarm::reconstruction
