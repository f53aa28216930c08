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

namespace {

// Piecewise-linear interpolation of rows (t, value...) of `table`, held
// beyond its ends; entry values are returned exactly at their times.
template <int Rows>
Eigen::Matrix<double, Rows - 1, 1> Interpolate(const std::vector<Eigen::Matrix<double, Rows, 1>>& table, double t_s) {
  using Value = Eigen::Matrix<double, Rows - 1, 1>;
  if (table.empty()) return Value::Zero();
  if (t_s <= table.front()[0]) return table.front().template tail<Rows - 1>();
  if (t_s >= table.back()[0]) return table.back().template tail<Rows - 1>();
  const auto upper = std::upper_bound(table.begin(), table.end(), t_s,
                                      [](double t, const Eigen::Matrix<double, Rows, 1>& row) { return t < row[0]; });
  const Eigen::Matrix<double, Rows, 1>& b = *upper;
  const Eigen::Matrix<double, Rows, 1>& a = *(upper - 1);
  if (t_s == a[0]) return a.template tail<Rows - 1>();
  const double f = (t_s - a[0]) / (b[0] - a[0]);
  return a.template tail<Rows - 1>() + f * (b.template tail<Rows - 1>() - a.template tail<Rows - 1>());
}

// The slope of the segment beginning at t_s (kAfter) or ending there (kBefore).
template <int Rows>
Eigen::Matrix<double, Rows - 1, 1> Slope(const std::vector<Eigen::Matrix<double, Rows, 1>>& table, double t_s,
                                         BaseMotion::Side side) {
  using Value = Eigen::Matrix<double, Rows - 1, 1>;
  const bool after = side == BaseMotion::Side::kAfter;
  for (std::size_t k = 0; k + 1 < table.size(); ++k) {
    const double t0 = table[k][0], t1 = table[k + 1][0];
    if (after ? (t_s >= t0 && t_s < t1) : (t_s > t0 && t_s <= t1)) {
      return (table[k + 1].template tail<Rows - 1>() - table[k].template tail<Rows - 1>()) / (t1 - t0);
    }
  }
  return Value::Zero();
}

}  // namespace

double BaseMotion::AngleAt(double t_s) const { return Interpolate(angle, t_s)[0]; }

Eigen::Vector2d BaseMotion::PositionAt(double t_s) const { return Interpolate(position, t_s); }

double BaseMotion::AngularVelocityAt(double t_s, Side side) const { return Slope(angle, t_s, side)[0]; }

Eigen::Vector2d BaseMotion::VelocityAt(double t_s, Side side) const { return Slope(position, t_s, side); }

std::vector<double> BaseMotion::Breakpoints() const {
  std::vector<double> times;
  for (const Eigen::Vector2d& row : angle) times.push_back(row[0]);
  for (const Eigen::Vector3d& row : position) times.push_back(row[0]);
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  return times;
}

}  // namespace octoarm
