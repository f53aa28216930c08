// Which bend quantity is bell-shaped in which case
// (docs/simulation.md). The bend quantities are core/analysis/bend.h's (the same code
// `octoarm simulate` writes into simulation.json): the curvature-peak track
// (lab speed, 1 Hz zero-phase low-pass) and the material speed at s_bar (the
// authors' "bend velocity"). "Bell" here: one maximum with a prominence above
// 10 % of the peak, and both ends of the series below half the peak.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "core/analysis/bend.h"
#include "simulation/simulation.h"
#include "simulation/testing_cases.h"

namespace octoarm::simulation {
namespace {

struct Shape {
  double peak = 0.0, peak_t_s = 0.0, first = 0.0, last = 0.0;
  int prominent_maxima = 0;
  bool Bell() const { return prominent_maxima == 1 && first < 0.5 * peak && last < 0.5 * peak; }
};

Shape Analyse(const char* label, const std::vector<double>& t, const std::vector<double>& v) {
  Shape s;
  if (v.empty()) return s;
  const size_t imax = std::max_element(v.begin(), v.end()) - v.begin();
  s.peak = v[imax];
  s.peak_t_s = t[imax];
  s.first = v.front();
  s.last = v.back();
  for (size_t i = 1; i + 1 < v.size(); ++i) {
    if (!(v[i] >= v[i - 1] && v[i] > v[i + 1])) continue;
    // Prominence: the drop to the lowest value before a higher one, each side.
    double left = v[i], right = v[i];
    for (size_t j = i; j > 0 && v[j - 1] <= v[i]; --j) left = std::min(left, v[j - 1]);
    for (size_t j = i; j + 1 < v.size() && v[j + 1] <= v[i]; ++j) right = std::min(right, v[j + 1]);
    if (v[i] - std::max(left, right) > 0.1 * s.peak) ++s.prominent_maxima;
  }
  std::printf("%-58s peak %.3f m/s at t = %.2f s, first %.3f, last %.3f (t %.2f..%.2f s), %d prominent maxima: %s\n",
              label, s.peak, s.peak_t_s, s.first, s.last, t.front(), t.back(), s.prominent_maxima,
              s.Bell() ? "bell" : "not a bell");
  return s;
}

// The main segment of the curvature-peak track: its filtered lab speed.
Shape PeakLabSpeed(const char* label, const BendTrack& b) {
  std::vector<double> t, v;
  for (size_t k = 0; k < b.t_s.size(); ++k)
    if (b.segment[k] == b.main_segment) {
      t.push_back(b.t_s[k]);
      v.push_back(b.speed_filtered_m_per_s[k]);
    }
  return Analyse(label, t, v);
}

Shape SBarSpeed(const char* label, const ArmTrajectory& trajectory) {
  std::vector<double> s_bar;
  for (const ArmFrame& f : trajectory.frames) s_bar.push_back(f.s_bar_m);
  const PointSpeedSeries p = MaterialSpeedAt(trajectory, s_bar);
  return Analyse(label, p.t_s, p.speed_filtered_m_per_s);
}

// Bend propagation and bend formation: the material speed at s_bar rises
// from rest and falls once (bell); the curvature peak's lab speed does not:
// it is largest in the first frames (the initial hairpin relaxes / the peak
// appears and slides quickly) and decays.
TEST(BendShape, SBarSpeedIsBellShapedPeakSpeedIsNot) {
  for (const Scenario& s : {testing::BendPropagation(), testing::BendFormation()}) {
    const SimulationResult r = Simulate(s);
    ASSERT_FALSE(r.summary.diverged);
    const BendTrack b = TrackBend(r.trajectory);
    ASSERT_GE(b.main_segment, 0);
    const std::string name = s.name;
    const Shape sbar = SBarSpeed((name + ": material speed at s_bar (filtered)").c_str(), r.trajectory);
    const Shape lab = PeakLabSpeed((name + ": curvature-peak lab speed (filtered, main seg.)").c_str(), b);
    EXPECT_TRUE(sbar.Bell()) << name;
    EXPECT_GT(sbar.peak_t_s, 0.2) << name;
    EXPECT_LT(sbar.peak_t_s, 1.0) << name;
    EXPECT_FALSE(lab.Bell()) << name;
    EXPECT_GT(lab.first, 0.9 * lab.peak) << name;  // largest at the start
  }
}

}  // namespace
}  // namespace octoarm::simulation
