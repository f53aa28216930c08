#include "core/scenario.h"

#include <algorithm>

#include "core/units.h"

namespace octoarm {

double RodParameters::AreaAt(double s_m) const {
  const double r = RadiusAt(s_m);
  return kPi * r * r;
}

double RodParameters::SecondMomentAt(double s_m) const {
  const double a = AreaAt(s_m);
  return a * a / (4.0 * kPi);
}

double InitialState::CurvatureAt(double s_m) const {
  if (curvature.empty()) return 0.0;
  if (s_m <= curvature.front().x()) return curvature.front().y();
  if (s_m >= curvature.back().x()) return curvature.back().y();
  const auto upper = std::upper_bound(curvature.begin(), curvature.end(), s_m,
                                      [](double s, const Eigen::Vector2d& p) { return s < p.x(); });
  const Eigen::Vector2d& b = *upper;
  const Eigen::Vector2d& a = *(upper - 1);
  const double f = (s_m - a.x()) / (b.x() - a.x());
  return a.y() + f * (b.y() - a.y());
}

}  // namespace octoarm
