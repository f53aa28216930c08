// The stability study of docs/simulation.md as a test:
// bend formation, target (0.1, 0.1), 20 s. Prints the late-time metrics of
// every run and asserts that (a) a moderate gain settles, (b) the limit
// cycle at mu_tilde = 40 is a property of the closed loop: its amplitude and
// frequency do not change with the time step, the resolution or the
// indicator width.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "simulation/simulation.h"
#include "simulation/testing_cases.h"

namespace octoarm::simulation {
namespace {

struct LateMetrics {
  double max_speed_m_per_s = 0.0;  // over all nodes, t in [15, 20] s.
  double tip_amplitude_m = 0.0;    // half the range of the tip's y.
  double frequency_hz = 0.0;       // from upward crossings of the tip's mean y.
};

LateMetrics RunLate(const char* label, Scenario s) {
  s.time.duration_s = 20.0;
  s.time.output_interval_s = 0.01;
  const SimulationResult r = Simulate(s);
  EXPECT_FALSE(r.summary.diverged);
  const auto& frames = r.trajectory.frames;
  const int n = s.rod.elements;
  LateMetrics m;
  double y_min = 1.0, y_max = -1.0, mean = 0.0;
  int count = 0;
  for (const ArmFrame& f : frames) {
    if (f.t_s < 15.0) continue;
    for (int i = 0; i <= n; ++i)
      m.max_speed_m_per_s = std::max(m.max_speed_m_per_s, std::hypot(f.vx_m_per_s[i], f.vy_m_per_s[i]));
    y_min = std::min(y_min, f.y_m[n]);
    y_max = std::max(y_max, f.y_m[n]);
    mean += f.y_m[n];
    ++count;
  }
  mean /= count;
  m.tip_amplitude_m = 0.5 * (y_max - y_min);
  double first = -1.0, last = 0.0;
  int crossings = 0;
  for (size_t k = 1; k < frames.size(); ++k) {
    if (frames[k].t_s > 15.0 && frames[k - 1].y_m[n] < mean && frames[k].y_m[n] >= mean) {
      if (first < 0.0) first = frames[k].t_s;
      last = frames[k].t_s;
      ++crossings;
    }
  }
  if (crossings > 1) m.frequency_hz = (crossings - 1) / (last - first);
  std::printf("%-36s late max speed %.4f m/s, tip amplitude %.3f mm, frequency %.2f Hz, %ld steps\n", label,
              m.max_speed_m_per_s, 1e3 * m.tip_amplitude_m, m.frequency_hz, r.summary.steps);
  return m;
}

TEST(LimitCycle, ModerateGainSettles) {
  EXPECT_LT(RunLate("mu_tilde 20", testing::BendFormationWithGain(20)).max_speed_m_per_s, 1e-3);
}

TEST(LimitCycle, LimitCycleAtHighGainIsPhysical) {
  const LateMetrics reference = RunLate("mu_tilde 40", testing::BendFormationWithGain(40));
  ASSERT_GT(reference.tip_amplitude_m, 1e-3) << "expected a limit cycle";
  ASSERT_GT(reference.frequency_hz, 0.5);

  Scenario fine_dt = testing::BendFormationWithGain(40);
  fine_dt.time.dt_s = 2.5e-4;
  const LateMetrics a = RunLate("mu_tilde 40, fixed dt 0.25 ms", fine_dt);
  EXPECT_NEAR(a.tip_amplitude_m, reference.tip_amplitude_m, 0.02 * reference.tip_amplitude_m);
  EXPECT_NEAR(a.frequency_hz, reference.frequency_hz, 0.02 * reference.frequency_hz);

  for (int n : {50, 200}) {
    Scenario s = testing::BendFormationWithGain(40);
    s.rod.elements = n;
    const LateMetrics b = RunLate(n == 50 ? "mu_tilde 40, N = 50" : "mu_tilde 40, N = 200", s);
    EXPECT_GT(b.tip_amplitude_m, 0.5 * reference.tip_amplitude_m);
    EXPECT_NEAR(b.frequency_hz, reference.frequency_hz, 0.1 * reference.frequency_hz);
  }
  for (double w : {0.0, 0.04}) {
    Scenario s = testing::BendFormationWithGain(40);
    s.control->indicator_width_m = w;
    const LateMetrics c = RunLate(w == 0.0 ? "mu_tilde 40, sharp indicator" : "mu_tilde 40, width 0.04 m", s);
    EXPECT_GT(c.tip_amplitude_m, 0.5 * reference.tip_amplitude_m);
    EXPECT_NEAR(c.frequency_hz, reference.frequency_hz, 0.1 * reference.frequency_hz);
  }
}

}  // namespace
}  // namespace octoarm::simulation
