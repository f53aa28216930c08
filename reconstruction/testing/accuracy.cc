#include "reconstruction/testing/accuracy.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include "core/error.h"
#include "core/statistics.h"

namespace octoarm::reconstruction::testing {

Accuracy CompareToTruth(const ArmTrajectory& truth, const ArmTrajectory& reconstructed, double motion_begin_s,
                        double motion_end_s, const BendOptions& bend) {
  if (truth.frames.size() != reconstructed.frames.size() || truth.s_m.size() != reconstructed.s_m.size()) {
    throw InputError("CompareToTruth", "the trajectories differ in frames or s grid");
  }
  Accuracy a;
  double sum_kappa = 0.0, sum_pos = 0.0;
  std::size_t count_kappa = 0, count_pos = 0;
  for (std::size_t f = 0; f < truth.frames.size(); ++f) {
    const ArmFrame& t = truth.frames[f];
    const ArmFrame& r = reconstructed.frames[f];
    const bool moving = t.t_s >= motion_begin_s - 1e-9 && t.t_s <= motion_end_s + 1e-9;
    for (std::size_t k = 0; k < truth.s_m.size(); ++k) {
      const double d = std::hypot(t.x_m[k] - r.x_m[k], t.y_m[k] - r.y_m[k]);
      a.centerline_max_error_m = std::max(a.centerline_max_error_m, d);
      sum_pos += d * d;
      ++count_pos;
      if (moving) {
        a.peak_abs_kappa_per_m = std::max(a.peak_abs_kappa_per_m, std::abs(t.kappa_per_m[k]));
        sum_kappa += std::pow(t.kappa_per_m[k] - r.kappa_per_m[k], 2);
        ++count_kappa;
      }
    }
    if (moving) {
      const std::optional<CurvaturePeak> st = InteriorCurvaturePeak(truth.s_m, t.kappa_per_m, bend);
      const std::optional<CurvaturePeak> sr = InteriorCurvaturePeak(reconstructed.s_m, r.kappa_per_m, bend);
      if (st && sr) {
        a.bend_point_max_error_m = std::max(a.bend_point_max_error_m, std::abs(st->s_m - sr->s_m));
        ++a.bend_point_frames;
      }
    }
  }
  a.curvature_rmse_per_m = count_kappa ? std::sqrt(sum_kappa / count_kappa) : 0.0;
  a.centerline_rms_error_m = count_pos ? std::sqrt(sum_pos / count_pos) : 0.0;

  const BendTrack bt = TrackBend(truth, bend), br = TrackBend(reconstructed, bend);
  a.true_peak_speed_m_per_s = bt.peak_speed_m_per_s;
  a.peak_speed_m_per_s = br.peak_speed_m_per_s;
  a.peak_speed_relative_error =
      bt.peak_speed_m_per_s > 0 ? std::abs(br.peak_speed_m_per_s / bt.peak_speed_m_per_s - 1) : 0.0;
  // Pair the two filtered profiles by time over the main segments.
  std::map<long, double> truth_speed;
  for (std::size_t j = 0; j < bt.t_s.size(); ++j) {
    if (bt.segment[j] == bt.main_segment) truth_speed[std::lround(bt.t_s[j] * 1e6)] = bt.speed_filtered_m_per_s[j];
  }
  std::vector<double> x, y;
  for (std::size_t j = 0; j < br.t_s.size(); ++j) {
    if (br.segment[j] != br.main_segment) continue;
    const auto it = truth_speed.find(std::lround(br.t_s[j] * 1e6));
    if (it == truth_speed.end()) continue;
    x.push_back(it->second);
    y.push_back(br.speed_filtered_m_per_s[j]);
  }
  a.speed_correlation = PearsonCorrelation(x, y);
  return a;
}

}  // namespace octoarm::reconstruction::testing
