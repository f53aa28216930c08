// The comparison's metrics (compare.h: correlation, NRMSE, peak time shift,
// peak speed ratio) on bend tracks whose filtered speeds are triangles, so
// each normalised profile is known in closed form. Every series a track
// carries is filled, each with its own triangle (material or bend point,
// base-relative or lab), and each raw series is its triangle plus noise of
// 30 % of its peak: a metric computed on another series than the one the
// options name, or on the raw speeds, gives other numbers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "compare/compare.h"

namespace octoarm::compare {
namespace {

// A speed that rises linearly from 0 at t0 to `peak` at tp and falls back
// to 0 at t1 (0 outside), its knots on the 100 Hz sampling grid.
struct Triangle {
  double t0, tp, t1, peak;
  double At(double t) const {
    if (t <= t0 || t >= t1) return 0.0;
    return t <= tp ? peak * (t - t0) / (tp - t0) : peak * (t1 - t) / (t1 - tp);
  }
  // The crossings of 10 % of the peak: onset and end of the movement.
  double Onset() const { return t0 + 0.1 * (tp - t0); }
  double End() const { return t1 - 0.1 * (t1 - tp); }
  // The peak's normalised time.
  double PeakNorm() const { return (tp - Onset()) / (End() - Onset()); }
  // Speed over peak at normalised time tau in [0, 1]: from 0.1 up to 1 at
  // PeakNorm and back to 0.1, linearly.
  double Normalised(double tau) const {
    const double p = PeakNorm();
    return tau <= p ? 0.1 + 0.9 * tau / p : 0.1 + 0.9 * (1 - tau) / (1 - p);
  }
};

// The four speeds of one side.
struct Speeds {
  Triangle material_relative, material_lab, bend_point_relative, bend_point_lab;
};

constexpr double kRate = 100;
constexpr double kDuration = 2.0;

// Deterministic noise in [-1, 1].
double Noise(int i, int series) { return std::sin(12.9898 * i + 78.233 * series) * 0.999; }

BendTrack TrackOf(const Speeds& speeds) {
  BendTrack track;
  track.main_segment = 0;
  auto fill = [](const Triangle& shape, int series, double t, int i, std::vector<double>& raw,
                 std::vector<double>& filtered) {
    filtered.push_back(shape.At(t));
    raw.push_back(std::max(0.0, shape.At(t) + 0.3 * shape.peak * Noise(i, series)));
  };
  for (int i = 0; i <= static_cast<int>(kDuration * kRate); ++i) {
    const double t = i / kRate;
    track.t_s.push_back(t);
    track.segment.push_back(0);
    track.s_m.push_back(0.05 + 0.05 * t);
    track.s_peak_m.push_back(0.05 + 0.05 * t);
    track.x_m.push_back(0.05 + 0.05 * t);
    track.y_m.push_back(0.0);
    track.kappa_per_m.push_back(40);
    track.arclength_speed_m_per_s.push_back(0.05);
    fill(speeds.bend_point_lab, 0, t, i, track.speed_m_per_s, track.speed_filtered_m_per_s);
    fill(speeds.material_lab, 1, t, i, track.material_speed_m_per_s, track.material_speed_filtered_m_per_s);
    fill(speeds.bend_point_relative, 2, t, i, track.base_relative_speed_m_per_s,
         track.base_relative_speed_filtered_m_per_s);
    fill(speeds.material_relative, 3, t, i, track.base_relative_material_speed_m_per_s,
         track.base_relative_material_speed_filtered_m_per_s);
  }
  const auto& v = track.base_relative_material_speed_filtered_m_per_s;
  const auto peak = std::max_element(v.begin(), v.end()) - v.begin();
  track.peak_speed_m_per_s = v[peak];
  track.peak_time_s = track.t_s[peak];
  track.onset_time_s = 0;
  track.end_time_s = kDuration;
  return track;
}

// The video: a bell-like triangle peaking early in its movement; its lab
// material speed 1.5 times the base-relative one (a base that moves with
// the bend). The simulation: a clamped arm (lab = base-relative), its
// triangle peaking late.
Speeds Video() { return {{0.3, 0.8, 1.5, 0.12}, {0.3, 0.8, 1.5, 0.18}, {0.2, 0.5, 1.6, 0.25}, {0.2, 0.5, 1.6, 0.3}}; }
Speeds Simulation() {
  return {{0.2, 1.0, 1.4, 0.09}, {0.2, 1.0, 1.4, 0.09}, {0.1, 1.2, 1.3, 0.2}, {0.1, 1.2, 1.3, 0.2}};
}

// The metrics of the triangles on the 101-point normalised grid.
struct Expected {
  double correlation, nrmse, peak_time_shift, peak_time_shift_s, peak_speed_ratio;
};

Expected ExpectedMetrics(const Triangle& video, const Triangle& simulation, int grid_points = 101) {
  std::vector<double> e, s;
  for (int i = 0; i < grid_points; ++i) {
    const double tau = static_cast<double>(i) / (grid_points - 1);
    e.push_back(video.Normalised(tau));
    s.push_back(simulation.Normalised(tau));
  }
  double mean_e = 0, mean_s = 0;
  for (int i = 0; i < grid_points; ++i) {
    mean_e += e[i] / grid_points;
    mean_s += s[i] / grid_points;
  }
  double cov = 0, var_e = 0, var_s = 0, squared = 0;
  for (int i = 0; i < grid_points; ++i) {
    cov += (e[i] - mean_e) * (s[i] - mean_s);
    var_e += (e[i] - mean_e) * (e[i] - mean_e);
    var_s += (s[i] - mean_s) * (s[i] - mean_s);
    squared += (e[i] - s[i]) * (e[i] - s[i]);
  }
  return {cov / std::sqrt(var_e * var_s), std::sqrt(squared / grid_points), simulation.PeakNorm() - video.PeakNorm(),
          (simulation.tp - simulation.Onset()) - (video.tp - video.Onset()), simulation.peak / video.peak};
}

void ExpectMetrics(const ComparisonResult& result, const Expected& expected, const char* what) {
  const ComparisonMetrics& m = result.metrics;
  EXPECT_NEAR(m.correlation, expected.correlation, 1e-9) << what << ": correlation";
  EXPECT_NEAR(m.nrmse, expected.nrmse, 1e-9) << what << ": NRMSE";
  EXPECT_NEAR(m.peak_time_shift, expected.peak_time_shift, 1e-9) << what << ": peak time shift (normalised)";
  EXPECT_NEAR(m.peak_time_shift_s, expected.peak_time_shift_s, 1e-9) << what << ": peak time shift [s]";
  EXPECT_NEAR(m.peak_speed_ratio, expected.peak_speed_ratio, 1e-9) << what << ": peak speed ratio";
}

TEST(Metrics, TheTrianglesGiveDistinctAnswers) {
  // The closed forms are far from the trivial ones, so a wrong series shows.
  const Expected material = ExpectedMetrics(Video().material_relative, Simulation().material_relative);
  std::printf("material, base-relative: r %.4f, NRMSE %.4f, peak shift %.4f (%.3f s), peak ratio %.3f\n",
              material.correlation, material.nrmse, material.peak_time_shift, material.peak_time_shift_s,
              material.peak_speed_ratio);
  EXPECT_LT(material.correlation, 0.8);
  EXPECT_GT(material.nrmse, 0.1);
  EXPECT_GT(material.peak_time_shift, 0.2);
  EXPECT_NEAR(material.peak_speed_ratio, 0.75, 1e-12);
}

TEST(Metrics, MaterialBaseRelativeSpeedsByDefault) {
  const Comparison comparison = CompareProfiles(TrackOf(Video()), TrackOf(Simulation()));
  ASSERT_TRUE(comparison.result) << comparison.reason;
  const ComparisonResult& r = *comparison.result;
  EXPECT_EQ(r.quantity, BendSpeed::kMaterial);
  EXPECT_EQ(r.frame, SpeedFrame::kBaseRelative);
  // Each profile: onset, duration and peak of its filtered triangle.
  const Triangle video = Video().material_relative;
  EXPECT_NEAR(r.experiment.onset_s, video.Onset(), 1e-9);
  EXPECT_NEAR(r.experiment.duration_s, video.End() - video.Onset(), 1e-9);
  EXPECT_NEAR(r.experiment.peak_speed_m_per_s, video.peak, 1e-12);
  EXPECT_NEAR(r.experiment.peak_time_s, video.tp, 1e-12);
  ExpectMetrics(r, ExpectedMetrics(video, Simulation().material_relative), "material, base-relative");
}

TEST(Metrics, LabMaterialSpeedsWhenAsked) {
  ComparisonOptions options;
  options.frame = SpeedFrame::kLab;
  const Comparison comparison = CompareProfiles(TrackOf(Video()), TrackOf(Simulation()), options);
  ASSERT_TRUE(comparison.result) << comparison.reason;
  ExpectMetrics(*comparison.result, ExpectedMetrics(Video().material_lab, Simulation().material_lab), "material, lab");
  EXPECT_NEAR(comparison.result->metrics.peak_speed_ratio, 0.5, 1e-12);
}

TEST(Metrics, BendPointSpeedsWhenAsked) {
  ComparisonOptions options;
  options.quantity = BendSpeed::kBendPoint;
  for (SpeedFrame frame : {SpeedFrame::kBaseRelative, SpeedFrame::kLab}) {
    options.frame = frame;
    const Comparison comparison = CompareProfiles(TrackOf(Video()), TrackOf(Simulation()), options);
    ASSERT_TRUE(comparison.result) << comparison.reason;
    const bool lab = frame == SpeedFrame::kLab;
    ExpectMetrics(*comparison.result,
                  ExpectedMetrics(lab ? Video().bend_point_lab : Video().bend_point_relative,
                                  lab ? Simulation().bend_point_lab : Simulation().bend_point_relative),
                  lab ? "bend point, lab" : "bend point, base-relative");
  }
}

// The same triangle at another amplitude and over another time span is the
// same normalised profile: correlation 1, no error, no shift, the amplitude
// ratio, however noisy the raw speeds.
TEST(Metrics, AScaledCopyAgreesExactly) {
  Speeds slow = Video();
  for (Triangle* t : {&slow.material_relative, &slow.material_lab, &slow.bend_point_relative, &slow.bend_point_lab}) {
    *t = {0.1 + 0.5 * t->t0, 0.1 + 0.5 * t->tp, 0.1 + 0.5 * t->t1, 2 * t->peak};
  }
  const Comparison comparison = CompareProfiles(TrackOf(Video()), TrackOf(slow));
  ASSERT_TRUE(comparison.result) << comparison.reason;
  const ComparisonMetrics& m = comparison.result->metrics;
  EXPECT_NEAR(m.correlation, 1.0, 1e-9);
  EXPECT_NEAR(m.nrmse, 0.0, 1e-9);
  EXPECT_NEAR(m.peak_time_shift, 0.0, 1e-9);
  EXPECT_NEAR(m.peak_time_shift_s, 0.5 * (0.8 - 0.35) - (0.8 - 0.35), 1e-9);
  EXPECT_NEAR(m.peak_speed_ratio, 2.0, 1e-12);
}

}  // namespace
}  // namespace octoarm::compare
