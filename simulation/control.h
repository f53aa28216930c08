#pragma once
// Sensing and the sensory feedback law (paper Sec. III, eqs. 4-7), as free
// functions so that tests and the equilibrium solver can check them alone.

#include <Eigen/Core>

namespace octoarm::simulation {

// The smooth replacement of 1{s <= s_bar} in eq. (7): 1 for
// s <= s_bar - w/2, 0 for s >= s_bar + w/2, and the quintic smootherstep
// (C2, 1/2 at s = s_bar) in between, so the indicator goes from 1 to 0 over
// exactly `width_m` (control.indicator_width). A width of 0 gives the sharp
// step, with value 1/2 at s = s_bar.
double SmoothIndicator(double s_m, double s_bar_m, double width_m);

// Exact integral_0^s SmoothIndicator(s'; s_bar, width) ds': min(s, s_bar)
// for the sharp step (width 0, s_bar >= 0), and the closed-form antiderivative
// of the smootherstep otherwise. The closed-form equilibrium at infinity
// (Sec. IV-C, J(s) = mu_tilde * this) needs it.
double SmoothIndicatorIntegral(double s_m, double s_bar_m, double width_m);

// The closest point to `target_m` on the polyline through the nodes
// `position_m` (2 x (n+1), spacing h_m): every segment is projected on
// (core/polyline.h; on a tie the proximal point wins), so s_bar is
// continuous along segments, not snapped to nodes (Sec. III-A).
// Returns s_bar; writes the distance rho(s_bar) when `distance_m` is set.
double ClosestArcLength(const Eigen::Matrix2Xd& position_m, double h_m, const Eigen::Vector2d& target_m,
                        double* distance_m = nullptr);

// Signed bearing of eq. (5): R(alpha) t = rho_vec / rho, so
// sin(alpha) = t x rho_hat and cos(alpha) = t . rho_hat. A target exactly on
// the point gives alpha = 0.
struct Bearing {
  double sin_alpha = 0.0;
  double cos_alpha = 1.0;
};
Bearing BearingTo(const Eigen::Vector2d& tangent, const Eigen::Vector2d& point_m, const Eigen::Vector2d& target_m);
// Bearing of a target at infinity along slope m (Sec. IV-C, eq. 13): every
// point sees the same direction (1, m) / sqrt(1 + m^2).
Bearing BearingToInfinity(const Eigen::Vector2d& tangent, double slope);

}  // namespace octoarm::simulation
