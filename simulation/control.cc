#include "simulation/control.h"

#include <algorithm>
#include <cmath>

#include "core/polyline.h"

namespace octoarm::simulation {

double SmoothIndicator(double s_m, double s_bar_m, double width_m) {
  if (width_m <= 0.0) {
    if (s_m < s_bar_m) return 1.0;
    return s_m > s_bar_m ? 0.0 : 0.5;
  }
  // x runs from 0 at s_bar - w/2 to 1 at s_bar + w/2.
  const double x = std::clamp((s_m - s_bar_m) / width_m + 0.5, 0.0, 1.0);
  const double smootherstep = x * x * x * (x * (6.0 * x - 15.0) + 10.0);
  // Rounding can put S(x) a few ulp above 1 just below x = 1; chi stays in [0, 1].
  return std::clamp(1.0 - smootherstep, 0.0, 1.0);
}

namespace {

// An antiderivative F of the indicator (F' = chi). With x = (s - a)/w,
// a = s_bar - w/2, chi = 1 - S(x), S(x) = 10 x^3 - 15 x^4 + 6 x^5 and
// integral_0^x S = 5/2 x^4 - 3 x^5 + x^6; chi = 0 beyond x = 1.
double IndicatorAntiderivative(double s_m, double s_bar_m, double width_m) {
  if (width_m <= 0.0) return std::min(s_m, s_bar_m);
  const double a = s_bar_m - 0.5 * width_m;
  if (s_m <= a) return s_m;
  const double x = std::min((s_m - a) / width_m, 1.0);
  const double x4 = x * x * x * x;
  return a + width_m * (x - (2.5 * x4 - 3.0 * x4 * x + x4 * x * x));
}

}  // namespace

double SmoothIndicatorIntegral(double s_m, double s_bar_m, double width_m) {
  return IndicatorAntiderivative(s_m, s_bar_m, width_m) - IndicatorAntiderivative(0.0, s_bar_m, width_m);
}

double ClosestArcLength(const Eigen::Matrix2Xd& position_m, double h_m, const Eigen::Vector2d& target_m,
                        double* distance_m) {
  // Every segment is projected on; on a tie the proximal point wins.
  const PolylineProjection nearest = ProjectOntoPolyline(target_m, position_m);
  if (distance_m != nullptr) *distance_m = nearest.distance;
  return (nearest.segment + nearest.fraction) * h_m;
}

Bearing BearingTo(const Eigen::Vector2d& tangent, const Eigen::Vector2d& point_m, const Eigen::Vector2d& target_m) {
  const Eigen::Vector2d rho = target_m - point_m;  // eq. (4)
  const double d = rho.norm();
  if (!(d > 0.0)) return {};
  // eq. (5): alpha is the counter-clockwise angle from t to rho_hat.
  return {(tangent.x() * rho.y() - tangent.y() * rho.x()) / d, tangent.dot(rho) / d};
}

Bearing BearingToInfinity(const Eigen::Vector2d& tangent, double slope) {
  const double norm = std::sqrt(1.0 + slope * slope);
  const Eigen::Vector2d dir(1.0 / norm, slope / norm);
  // eq. (13): sin(alpha) = (m cos(theta) - sin(theta)) / sqrt(1 + m^2).
  return {tangent.x() * dir.y() - tangent.y() * dir.x(), tangent.dot(dir)};
}

}  // namespace octoarm::simulation
