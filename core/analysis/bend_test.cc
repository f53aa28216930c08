#include "core/analysis/bend.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>
#include <vector>

#include "core/error.h"
#include "tests/testing/input_error.h"

namespace octoarm {
namespace {

// An arm of length 0.2 m on `nodes` nodes whose curvature is a sum of
// Gaussian bumps; positions by integrating theta (trapezoid, fine enough).
struct Bump {
  double amplitude_per_m, center_m, width_m;
};

ArmFrame MakeFrame(double t, const std::vector<double>& s, const std::vector<Bump>& bumps) {
  ArmFrame frame;
  frame.t_s = t;
  const std::size_t n = s.size();
  frame.kappa_per_m.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    for (const Bump& b : bumps) {
      frame.kappa_per_m[i] += b.amplitude_per_m * std::exp(-0.5 * std::pow((s[i] - b.center_m) / b.width_m, 2));
    }
  }
  frame.theta_rad.assign(n, 0.0);
  frame.x_m.assign(n, 0.0);
  frame.y_m.assign(n, 0.0);
  for (std::size_t i = 1; i < n; ++i) {
    const double h = s[i] - s[i - 1];
    frame.theta_rad[i] = frame.theta_rad[i - 1] + 0.5 * h * (frame.kappa_per_m[i] + frame.kappa_per_m[i - 1]);
    const double mid = 0.5 * (frame.theta_rad[i] + frame.theta_rad[i - 1]);
    frame.x_m[i] = frame.x_m[i - 1] + h * std::cos(mid);
    frame.y_m[i] = frame.y_m[i - 1] + h * std::sin(mid);
  }
  return frame;
}

std::vector<double> Grid(int nodes) {
  std::vector<double> s(nodes);
  for (int i = 0; i < nodes; ++i) s[i] = 0.2 * i / (nodes - 1);
  return s;
}

// The rule the centroid replaced, to show what it would make of a peak: the
// vertex of the parabola through the largest |kappa| and its neighbours.
double ParabolaVertex(const std::vector<double>& s, const std::vector<double>& kappa, std::size_t best) {
  const double left = std::abs(kappa[best - 1]), mid = std::abs(kappa[best]), right = std::abs(kappa[best + 1]);
  return s[best] + 0.5 * (left - right) / (left - 2 * mid + right) * (s[best + 1] - s[best]);
}

TEST(InteriorCurvaturePeak, TheKappaReportedIsTheParabolasVertexValue) {
  // A parabolic cap of -30 1/m at 0.113 m, zero beyond +-3.2 cm, on a 2 mm
  // grid: the peak's curvature is the vertex of the parabola through the
  // three nodes around the maximum, exact for a parabola; its place is the
  // centroid of the (symmetric) cap, linear between nodes.
  const std::vector<double> s = Grid(101);
  std::vector<double> kappa(101);
  for (int i = 0; i < 101; ++i) kappa[i] = -std::max(0.0, 30.0 - 3e4 * std::pow(s[i] - 0.113, 2));
  const std::optional<CurvaturePeak> peak = InteriorCurvaturePeak(s, kappa);
  ASSERT_TRUE(peak);
  EXPECT_NEAR(peak->kappa_per_m, -30.0, 1e-9);
  EXPECT_NEAR(peak->s_m, 0.113, 5e-5);
  EXPECT_EQ(peak->node, 56u);  // s = 0.112, the node nearest 0.113.
  // A peak at an end node is no interior bend.
  const std::vector<double> ramp = {0, 1, 2, 3, 4};
  EXPECT_FALSE(InteriorCurvaturePeak(Grid(5), ramp));
}

TEST(InteriorCurvaturePeak, AFlatToppedPeakOffTheNodesIsFoundAtItsCentre) {
  // A super-Gaussian bend, 30 exp(-((s - c) / 1 cm)^4 / 2) 1/m (2.2 cm
  // above half its height), on a 5 mm grid, its centre moved across one
  // spacing: the centroid stays within 0.1 mm of c; the parabola through
  // the three top nodes, nearly level on the flat top, strays 0.5 mm and
  // more (0.67 mm at a quarter spacing).
  const std::vector<double> s = Grid(41);
  double worst_centroid = 0, worst_parabola = 0;
  for (int step = 0; step <= 20; ++step) {
    const double c = 0.1 + 0.005 * step / 20.0;
    std::vector<double> kappa;
    for (double si : s) kappa.push_back(30.0 * std::exp(-0.5 * std::pow((si - c) / 0.01, 4)));
    const std::optional<CurvaturePeak> peak = InteriorCurvaturePeak(s, kappa);
    ASSERT_TRUE(peak);
    worst_centroid = std::max(worst_centroid, std::abs(peak->s_m - c));
    worst_parabola = std::max(worst_parabola, std::abs(ParabolaVertex(s, kappa, peak->node) - c));
  }
  EXPECT_LT(worst_centroid, 1e-4);
  EXPECT_GT(worst_parabola, 5e-4);
  // A sampled sech^2 of 30 1/m, 8 mm wide, likewise.
  std::vector<double> kappa;
  for (double si : s) kappa.push_back(-30.0 / std::pow(std::cosh((si - 0.10125) / 0.008), 2));
  const std::optional<CurvaturePeak> peak = InteriorCurvaturePeak(s, kappa);
  ASSERT_TRUE(peak);
  EXPECT_NEAR(peak->s_m, 0.10125, 1e-4);
  EXPECT_GT(std::abs(ParabolaVertex(s, kappa, peak->node) - 0.10125), 2e-4);
  EXPECT_LT(peak->kappa_per_m, -29.0);  // signed.
}

TEST(InteriorCurvaturePeak, NoiseOnAFlatTopMovesTheCentroidLessThanTheMaximum) {
  // The super-Gaussian bend on a 2 mm grid with 0.6 1/m (2 %) of white noise
  // at every node, 200 draws: the largest node hops along the flat top (RMS
  // about 2.4 mm), the centroid moves a few hundredths of that.
  const std::vector<double> s = Grid(101);
  const double c = 0.1013;
  std::mt19937 random(7);
  std::normal_distribution<double> noise(0.0, 0.6);
  double centroid_sq = 0, maximum_sq = 0;
  const int draws = 200;
  for (int draw = 0; draw < draws; ++draw) {
    std::vector<double> kappa;
    for (double si : s) kappa.push_back(30.0 * std::exp(-0.5 * std::pow((si - c) / 0.01, 4)) + noise(random));
    const std::optional<CurvaturePeak> peak = InteriorCurvaturePeak(s, kappa);
    ASSERT_TRUE(peak);
    centroid_sq += std::pow(peak->s_m - c, 2) / draws;
    maximum_sq += std::pow(s[peak->node] - c, 2) / draws;
  }
  EXPECT_GT(std::sqrt(maximum_sq), 1.5e-3);
  EXPECT_LT(std::sqrt(centroid_sq), 2e-4);
  EXPECT_LT(std::sqrt(centroid_sq), 0.1 * std::sqrt(maximum_sq));
}

TEST(InteriorCurvaturePeak, ASkewedPeakIsPlacedAtTheCentroidOfItsTop) {
  // A plateau of -30 1/m over 0.090-0.100 m, rising from 0 over 3 cm on the
  // proximal side and falling over 6 mm on the distal side, its corners on
  // the 1 mm grid (so linear between nodes is exact). Half the height is
  // crossed at 0.075 and 0.103 m; the cap above it (a 15 1/m triangle over
  // 0.075-0.090, a 15 1/m block to 0.100, a triangle to 0.103) has its
  // centroid at 0.026085 / 0.285 = 0.091526 m: 3.5 mm proximal of the
  // plateau's middle, towards the longer flank.
  const std::vector<double> s = Grid(201);
  std::vector<double> kappa;
  for (double si : s) {
    const double rise = (si - 0.060) / 0.030, fall = (0.106 - si) / 0.006;
    kappa.push_back(-30.0 * std::clamp(std::min(rise, fall), 0.0, 1.0));
  }
  const std::optional<CurvaturePeak> peak = InteriorCurvaturePeak(s, kappa);
  ASSERT_TRUE(peak);
  EXPECT_NEAR(peak->s_m, 0.026085 / 0.285, 1e-9);
  // The kappa: the vertex of the parabola through the maximum node and its
  // neighbours (at a corner of the plateau, 29-30-30: 30.125), signed.
  EXPECT_LE(peak->kappa_per_m, -30.0);
  EXPECT_GE(peak->kappa_per_m, -30.125 - 1e-9);
  // A lower fraction takes in more of the long flank.
  BendOptions low;
  low.peak_region_fraction = 0.25;
  const std::optional<CurvaturePeak> wider = InteriorCurvaturePeak(s, kappa, low);
  ASSERT_TRUE(wider);
  EXPECT_LT(wider->s_m, peak->s_m - 1e-3);
}

TEST(FrameBendPeak, APeakNearTheEdgesKeepsItsRegionUpToTheArmsEnd) {
  // A bend of 40 1/m at 0.015 m (a core maximum, 5 mm past the 1 cm edge
  // margin) whose half-height region, +-9.4 mm, reaches into the edge zone:
  // the region is not cut at the margin, so the centroid is the centre.
  const std::vector<double> s = Grid(201);
  const ArmFrame inside = MakeFrame(0.0, s, {{40.0, 0.015, 0.008}});
  const std::optional<CurvaturePeak> near_edge = FrameBendPeak(s, inside.kappa_per_m, 0.0);
  ASSERT_TRUE(near_edge);
  EXPECT_NEAR(near_edge->s_m, 0.015, 5e-5);
  // A tent of 40 1/m at 4 mm, 1 cm to either foot: its region above 20 1/m,
  // -1 to 9 mm, is cut at the base; the cap on the arm, 4 to 20 1/m at
  // 0-4 mm and 20 to 0 at 4-9 mm, has its centroid 0.088 mm distal of the
  // maximum (8.6667e-6 / 0.098 m from it).
  std::vector<double> tent;
  for (double si : s) tent.push_back(40.0 * std::max(0.0, 1.0 - std::abs(si - 0.004) / 0.010));
  const std::optional<CurvaturePeak> cut = FrameBendPeak(s, tent, 0.0);
  ASSERT_TRUE(cut);
  EXPECT_NEAR(cut->s_m, 0.004 + 8.6667e-6 / 0.098, 1e-8);
}

TEST(FrameBendPeak, TheRegionStopsAtTheColBeforeAHigherPeak) {
  // A clamp's curvature of 100 1/m at 3 mm (in the edge zone) and a bend of
  // 60 1/m at 2 cm, joined by a col of 40 1/m at 1 cm, above half the
  // bend's height: the bend's region runs from the col to the distal
  // crossing at 2.6 cm, not up the clamp's spike. Its cap, 10 to 30 1/m
  // over 1-2 cm and 30 to 0 over 2-2.6 cm, has its centroid at
  // 0.0051467 / 0.29 m.
  const std::vector<double> s = Grid(201);
  std::vector<double> kappa;
  for (double si : s) {
    double k;
    if (si <= 0.003)
      k = 90.0 + 10.0 * si / 0.003;
    else if (si <= 0.010)
      k = 100.0 - 60.0 * (si - 0.003) / 0.007;
    else if (si <= 0.020)
      k = 40.0 + 20.0 * (si - 0.010) / 0.010;
    else
      k = std::max(0.0, 60.0 * (1.0 - (si - 0.020) / 0.012));
    kappa.push_back(k);
  }
  const std::optional<CurvaturePeak> bend = FrameBendPeak(s, kappa, 0.0);
  ASSERT_TRUE(bend);
  EXPECT_NEAR(s[bend->node], 0.020, 1e-12);
  EXPECT_NEAR(bend->s_m, (0.01 / 6 * (0.010 * 50 + 0.020 * 70) + 0.001 * (0.020 * 60 + 0.026 * 30)) / 0.29, 1e-9);
}

TEST(BendOptions, ThePeakRegionFractionIsAFractionOfTheHeight) {
  const std::vector<double> s = Grid(11), kappa = {0, 1, 2, 3, 2, 1, 0, 0, 0, 0, 0};
  for (double bad : {0.0, 1.0, -0.5}) {
    BendOptions options;
    options.peak_region_fraction = bad;
    EXPECT_EQ(testing::InputErrorOf([&] { InteriorCurvaturePeak(s, kappa, options); }),
              "bend options: peak_region_fraction: must be in (0, 1), got " + FormatNumber(bad));
  }
}

TEST(TrackBend, ConstantSpeedBendIsMeasuredAtThatSpeed) {
  // A small bump travelling at 0.15 m/s: the arm stays nearly straight, so the
  // lab speed lies between c cos(turn) and c; the arclength speed is c.
  const std::vector<double> s = Grid(101);
  ArmTrajectory trajectory{s, {}};
  const double c = 0.15;
  for (int k = 0; k <= 60; ++k)
    trajectory.frames.push_back(MakeFrame(k * 0.01, s, {{5.0, 0.05 + c * k * 0.01, 0.012}}));
  const BendTrack track = TrackBend(trajectory);
  ASSERT_EQ(track.t_s.size(), 61u);
  EXPECT_EQ(track.main_segment, 0);
  for (std::size_t j = 0; j < track.t_s.size(); ++j) {
    EXPECT_NEAR(track.s_m[j], 0.05 + c * track.t_s[j], 2e-4) << j;
    EXPECT_NEAR(track.arclength_speed_m_per_s[j], c, 0.02 * c) << j;
    EXPECT_LE(track.speed_m_per_s[j], 1.02 * c) << j;
    EXPECT_GE(track.speed_m_per_s[j], 0.97 * c) << j;
    EXPECT_NEAR(track.speed_filtered_m_per_s[j], c, 0.03 * c) << j;
  }
}

TEST(TrackBend, ANoisyLastFrameMovesTheEndOfTheProfileLittle) {
  // A bump travelling at 0.1 m/s filmed at 30 frames/s, its last frame's
  // peak 2 mm off (a reconstruction's noise). The line fit over +-0.1 s
  // uses the last seven frames there; a one-sided difference (window 0: the
  // neighbours only) would carry the whole error, and the filter's end
  // padding doubles what the last sample carries.
  const std::vector<double> s = Grid(201);
  const double c = 0.1, fps = 30;
  ArmTrajectory trajectory{s, {}};
  for (int k = 0; k <= 30; ++k) {
    const double center = 0.05 + c * k / fps + (k == 30 ? 0.002 : 0.0);
    trajectory.frames.push_back(MakeFrame(k / fps, s, {{5.0, center, 0.012}}));
  }
  BendOptions plain;
  plain.line_fit_half_window_periods = 0.0;
  const BendTrack fitted = TrackBend(trajectory), differenced = TrackBend(trajectory, plain);
  ASSERT_EQ(fitted.t_s.size(), 31u);
  ASSERT_EQ(differenced.t_s.size(), 31u);
  const double fitted_error = std::abs(fitted.speed_filtered_m_per_s.back() - c);
  const double differenced_error = std::abs(differenced.speed_filtered_m_per_s.back() - c);
  EXPECT_LT(fitted_error, 0.25 * c);
  EXPECT_LT(fitted_error, 0.5 * differenced_error);
  // The end frame's position too: its 2 mm weigh about half in a line fit
  // over the last seven frames, fully in its own peak.
  EXPECT_NEAR(differenced.s_m.back(), 0.05 + c + 0.002, 2e-4);
  EXPECT_LT(std::abs(fitted.s_m.back() - (0.05 + c)), 0.0012);
  BendOptions negative;
  negative.line_fit_half_window_periods = -0.1;
  EXPECT_EQ(testing::InputErrorOf([&] { TrackBend(trajectory, negative); }),
            "bend options: line_fit_half_window_periods: must be >= 0, got -0.1");
  // Away from the end both follow the bump.
  EXPECT_NEAR(fitted.speed_filtered_m_per_s[10], c, 0.05 * c);
  EXPECT_NEAR(fitted.arclength_speed_m_per_s[10], c, 0.02 * c);
}

TEST(TrackBend, TheVelocityWindowIsSymmetricInside) {
  // A bend accelerating at 0.2 m/s^2 filmed at 30 frames/s: a line fitted
  // over a symmetric window gives a quadratic's derivative exactly; a
  // window one frame short on one side (frame times rounded against the
  // +-0.1 s edge) would be 0.0033 m/s off.
  const std::vector<double> s = Grid(401);
  const double a = 0.2, fps = 30;
  ArmTrajectory trajectory{s, {}};
  for (int k = 0; k <= 30; ++k) {
    const double t = k / fps;
    trajectory.frames.push_back(MakeFrame(t, s, {{5.0, 0.05 + 0.5 * a * t * t, 0.012}}));
  }
  const BendTrack track = TrackBend(trajectory);
  ASSERT_EQ(track.t_s.size(), 31u);
  for (std::size_t j = 3; j + 3 < track.t_s.size(); ++j) {
    EXPECT_NEAR(track.arclength_speed_m_per_s[j], a * track.t_s[j], 1e-3) << "frame " << j;
  }
}

TEST(TrackBend, TheBendPointIsTheLineFitOfTheFramesPeaks) {
  // A bump travelling at 0.1 m/s at 30 frames/s whose peak noise moves by up
  // to 1.5 mm from frame to frame (a reconstruction's flat-topped bend): the
  // frames' own peaks (s_peak) carry it, the bend point (the line fitted
  // over +-0.1 s, 7 frames, shifted inwards at the ends) a tenth of it.
  const std::vector<double> s = Grid(401);
  const double c = 0.1, fps = 30, noise = 0.0015;
  ArmTrajectory trajectory{s, {}};
  std::vector<double> truth;
  for (int k = 0; k <= 30; ++k) {
    const double center = 0.05 + c * k / fps;
    truth.push_back(center);
    trajectory.frames.push_back(MakeFrame(k / fps, s, {{5.0, center + noise * std::sin(2.4 * k), 0.012}}));
  }
  const BendTrack track = TrackBend(trajectory);
  ASSERT_EQ(track.t_s.size(), 31u);
  double peak_error = 0, fit_error = 0;
  for (std::size_t j = 0; j < track.t_s.size(); ++j) {
    peak_error = std::max(peak_error, std::abs(track.s_peak_m[j] - truth[j]));
    fit_error = std::max(fit_error, std::abs(track.s_m[j] - truth[j]));
    // The lab position is the fit's too: on the straight arm it is s itself.
    EXPECT_NEAR(track.x_m[j], track.s_m[j], 1e-3 * track.s_m[j]) << j;
  }
  EXPECT_GT(peak_error, 0.9 * noise);
  EXPECT_LT(fit_error, 0.4 * noise);
  // Exactly the least-squares line through seven frames' peaks: frames 0-6
  // for frame 0 (shifted, not cut), 12-18 for frame 15, 24-30 for frame 30.
  auto line_at = [&](std::size_t first, std::size_t j) {
    double mt = 0, ms = 0;
    for (std::size_t i = first; i < first + 7; ++i) mt += track.t_s[i] / 7, ms += track.s_peak_m[i] / 7;
    double stt = 0, sts = 0;
    for (std::size_t i = first; i < first + 7; ++i) {
      stt += std::pow(track.t_s[i] - mt, 2);
      sts += (track.t_s[i] - mt) * (track.s_peak_m[i] - ms);
    }
    return ms + sts / stt * (track.t_s[j] - mt);
  };
  EXPECT_NEAR(track.s_m[0], line_at(0, 0), 1e-12);
  EXPECT_NEAR(track.s_m[15], line_at(12, 15), 1e-12);
  EXPECT_NEAR(track.s_m[30], line_at(24, 30), 1e-12);
  // Window 0: the frames' own peaks.
  BendOptions plain;
  plain.line_fit_half_window_periods = 0.0;
  const BendTrack raw = TrackBend(trajectory, plain);
  for (std::size_t j = 0; j < raw.t_s.size(); ++j) EXPECT_EQ(raw.s_m[j], raw.s_peak_m[j]) << j;
}

TEST(TrackBend, AWiggleOnTheTopOfOneBendIsNoSecondBend) {
  // Two close maxima on one bend, 15 mm apart over a shallow col, trading
  // the highest place every frame (reconstruction noise on a flat top):
  // neither stands a quarter of the peak above the col, so the track is one
  // segment. Far apart over a deep valley they are two bends
  // (ASecondBendTakingOverSplitsTheTrack).
  const std::vector<double> s = Grid(201);
  ArmTrajectory trajectory{s, {}};
  for (int k = 0; k <= 30; ++k) {
    const double shift = 0.002 * k / 30.0, swap = k % 2 == 0 ? 0.5 : -0.5;
    trajectory.frames.push_back(
        MakeFrame(k / 30.0, s, {{10.0 + swap, 0.100 + shift, 0.006}, {10.0 - swap, 0.115 + shift, 0.006}}));
  }
  const BendTrack track = TrackBend(trajectory);
  ASSERT_EQ(track.t_s.size(), 31u);
  for (int id : track.segment) EXPECT_EQ(id, 0);
  // The maximum alternates by 13 mm; the frames' peaks, the centroid of the
  // top both maxima share, by 1.5 mm.
  EXPECT_LT(std::abs(track.s_peak_m[1] - track.s_peak_m[0]), 0.002);
}

TEST(TrackBend, AWeakBendTakingOverEarlySplitsTheTrack) {
  // Bend A at 0.05 m fades while bend B at 0.15 m grows, on a broad
  // curvature of 12 1/m, and they trade places at 32 1/m; later B grows to
  // about 100 1/m. At the trade each stands 20 1/m above the col between
  // them: a second bend for that frame (a quarter of its 32 1/m), though
  // less than a quarter of the series' 100. The jump must split the track,
  // not become a 3 m/s speed.
  const std::vector<double> s = Grid(201);
  ArmTrajectory trajectory{s, {}};
  for (int k = 0; k <= 40; ++k) {
    const double a = k <= 20 ? 30.0 - k : 10.0;
    const double b = k <= 20 ? 10.0 + k : 30.0 + 3.0 * (k - 20);
    trajectory.frames.push_back(
        MakeFrame(k / 30.0, s, {{12.0, 0.10, 0.08}, {a, 0.05, 0.01}, {b, 0.15 + 0.0005 * k, 0.01}}));
  }
  const BendTrack track = TrackBend(trajectory);
  ASSERT_FALSE(track.segment.empty());
  EXPECT_NE(track.segment.front(), track.segment.back());
  for (double v : track.arclength_speed_m_per_s) EXPECT_LT(std::abs(v), 0.5);
}

TEST(TrackBend, BendLeavingTheTipEndsTheTrackWithoutASpike) {
  const std::vector<double> s = Grid(101);
  ArmTrajectory trajectory{s, {}};
  for (int k = 0; k <= 100; ++k)
    trajectory.frames.push_back(MakeFrame(k * 0.01, s, {{8.0, 0.1 + 0.2 * k * 0.01, 0.01}}));
  const BendTrack track = TrackBend(trajectory);
  ASSERT_FALSE(track.t_s.empty());
  // Once the peak is the tip node the frames carry no bend.
  EXPECT_LT(track.s_m.back(), 0.2);
  EXPECT_LT(track.t_s.back(), 0.51);
  for (double v : track.arclength_speed_m_per_s) EXPECT_NEAR(v, 0.2, 0.02);
}

TEST(TrackBend, ASecondBendTakingOverSplitsTheTrack) {
  // Bend A at 0.05 m fades while bend B at 0.15 m grows: the global peak jumps
  // 0.1 m between two frames. That jump must not become a speed.
  const std::vector<double> s = Grid(101);
  ArmTrajectory trajectory{s, {}};
  for (int k = 0; k <= 40; ++k) {
    const double t = k * 0.01;
    const double fade = 1.0 - k / 40.0;
    trajectory.frames.push_back(MakeFrame(
        t, s, {{10.0 * fade + 1.0, 0.05 + 0.05 * t, 0.01}, {10.0 * (1 - fade) + 1.0, 0.15 + 0.05 * t, 0.01}}));
  }
  const BendTrack track = TrackBend(trajectory);
  ASSERT_FALSE(track.segment.empty());
  EXPECT_EQ(track.segment.front(), 0);
  EXPECT_EQ(track.segment.back(), 1);
  for (double v : track.arclength_speed_m_per_s) EXPECT_NEAR(v, 0.05, 0.01);
}

TEST(FrameBendPeak, TheArmsCoreOutranksItsEnds) {
  // A clamp spike of 100 1/m 2 mm from the base and a bend of 80 1/m at 0.08 m:
  // the bend is the core's peak; with a core floor above it, the spike.
  const std::vector<double> s = Grid(101);
  const ArmFrame frame = MakeFrame(0.0, s, {{100.0, 0.002, 0.002}, {80.0, 0.08, 0.012}});
  const std::optional<CurvaturePeak> bend = FrameBendPeak(s, frame.kappa_per_m, 0.0);
  ASSERT_TRUE(bend);
  EXPECT_NEAR(bend->s_m, 0.08, 1e-3);
  EXPECT_NEAR(bend->kappa_per_m, 80.0, 0.5);
  const std::optional<CurvaturePeak> floor_too_high = FrameBendPeak(s, frame.kappa_per_m, 90.0);
  ASSERT_TRUE(floor_too_high);
  EXPECT_NEAR(floor_too_high->s_m, 0.002, 1e-3);
}

TEST(TrackBend, ATurningBasesCurvatureSpikeIsNotTheBend) {
  // The base turns against the fit's smoothing: a spike at the clamp higher
  // than the real bend, which travels at 0.1 m/s. The track follows the bend.
  const std::vector<double> s = Grid(101);
  ArmTrajectory trajectory{s, {}};
  for (int k = 0; k <= 60; ++k) {
    const double t = k * 0.01;
    trajectory.frames.push_back(MakeFrame(t, s, {{100.0 + 20 * t, 0.002, 0.003}, {80.0, 0.05 + 0.1 * t, 0.012}}));
  }
  const BendTrack track = TrackBend(trajectory);
  ASSERT_EQ(track.t_s.size(), 61u);
  EXPECT_EQ(track.main_segment, 0);
  for (std::size_t j = 0; j < track.t_s.size(); ++j) EXPECT_NEAR(track.s_m[j], 0.05 + 0.1 * track.t_s[j], 5e-4) << j;
}

TEST(TrackBend, AWhippingTipIsNotTheBend) {
  // A sharp curl in the distal 5 % stronger than the bend at mid-arm.
  const std::vector<double> s = Grid(101);
  ArmTrajectory trajectory{s, {}};
  for (int k = 0; k <= 40; ++k) {
    const double t = k * 0.01;
    trajectory.frames.push_back(MakeFrame(t, s, {{120.0, 0.196, 0.002}, {50.0, 0.08 + 0.1 * t, 0.012}}));
  }
  const BendTrack track = TrackBend(trajectory);
  ASSERT_EQ(track.t_s.size(), 41u);
  for (std::size_t j = 0; j < track.t_s.size(); ++j) EXPECT_NEAR(track.s_m[j], 0.08 + 0.1 * track.t_s[j], 5e-4) << j;
}

TEST(TrackBend, AnEdgePeakIsTheBendWhenTheCoreHasNone) {
  // Only the clamp bends the arm: its peak is all there is, and it is tracked.
  const std::vector<double> s = Grid(101);
  ArmTrajectory trajectory{s, {}};
  for (int k = 0; k <= 30; ++k) trajectory.frames.push_back(MakeFrame(k * 0.01, s, {{50.0, 0.004, 0.002}}));
  const BendTrack track = TrackBend(trajectory);
  ASSERT_EQ(track.t_s.size(), 31u);
  for (double peak : track.s_peak_m) EXPECT_NEAR(peak, 0.004, 2e-4);
}

TEST(TrackBend, BaseRelativeSpeedsRemoveTheBasesTranslation) {
  // The same travelling bend on an arm whose base drifts at (0.1, -0.05) m/s:
  // the lab speeds change, the base-relative ones are the fixed arm's.
  const std::vector<double> s = Grid(101);
  ArmTrajectory fixed{s, {}}, drifting{s, {}};
  for (int k = 0; k <= 60; ++k) {
    const double t = k * 0.01;
    ArmFrame frame = MakeFrame(t, s, {{40.0, 0.05 + 0.15 * t, 0.012}});
    fixed.frames.push_back(frame);
    for (double& x : frame.x_m) x += 0.1 * t;
    for (double& y : frame.y_m) y -= 0.05 * t;
    drifting.frames.push_back(frame);
  }
  const BendTrack still = TrackBend(fixed), moving = TrackBend(drifting);
  ASSERT_EQ(still.t_s.size(), moving.t_s.size());
  double largest_lab_difference = 0;
  for (std::size_t j = 0; j < still.t_s.size(); ++j) {
    EXPECT_NEAR(moving.base_relative_speed_m_per_s[j], still.speed_m_per_s[j], 1e-9) << j;
    EXPECT_NEAR(moving.base_relative_speed_filtered_m_per_s[j], still.speed_filtered_m_per_s[j], 1e-9) << j;
    EXPECT_NEAR(moving.base_relative_material_speed_m_per_s[j], still.material_speed_m_per_s[j], 1e-9) << j;
    EXPECT_NEAR(moving.base_relative_material_speed_filtered_m_per_s[j], still.material_speed_filtered_m_per_s[j], 1e-9)
        << j;
    EXPECT_EQ(still.base_relative_speed_m_per_s[j], still.speed_m_per_s[j]) << j;
    largest_lab_difference =
        std::max(largest_lab_difference, std::abs(moving.material_speed_m_per_s[j] - still.material_speed_m_per_s[j]));
  }
  EXPECT_GT(largest_lab_difference, 0.05);
}

TEST(TrackBend, FramesMadeOnEachReplayGiveTheTrackOfTheFramesInMemory) {
  // Two bends, the second taking over, on a drifting base: two segments, the
  // material speeds from central differences of neighbouring frames. Made
  // one at a time into one buffer that is spoiled after each visit, the
  // frames give the same track as held in memory: nothing is kept but copies.
  const std::vector<double> s = Grid(101);
  auto frame_at = [&s](int k) {
    const double t = k * 0.01, fade = 1.0 - k / 40.0;
    ArmFrame frame =
        MakeFrame(t, s, {{10.0 * fade + 1.0, 0.05 + 0.05 * t, 0.01}, {10.0 * (1 - fade) + 1.0, 0.15 + 0.05 * t, 0.01}});
    for (double& x : frame.x_m) x += 0.1 * t;
    return frame;
  };
  ArmTrajectory trajectory{s, {}};
  for (int k = 0; k <= 40; ++k) trajectory.frames.push_back(frame_at(k));
  int replays = 0;
  const ArmFrames made{s, FrameSequence<ArmFrame>(41, [&](const FrameSequence<ArmFrame>::Visit& visit) {
                         ++replays;
                         ArmFrame buffer;
                         for (int k = 0; k <= 40; ++k) {
                           buffer = frame_at(k);
                           visit(k, buffer);
                           for (auto* values : {&buffer.x_m, &buffer.y_m, &buffer.kappa_per_m}) {
                             values->assign(values->size(), std::nan(""));
                           }
                         }
                       })};
  const BendTrack in_memory = TrackBend(trajectory), replayed = TrackBend(made);
  EXPECT_GE(replays, 2);
  ASSERT_EQ(in_memory.segment.back(), 1);
  EXPECT_EQ(replayed.t_s, in_memory.t_s);
  EXPECT_EQ(replayed.s_m, in_memory.s_m);
  EXPECT_EQ(replayed.s_peak_m, in_memory.s_peak_m);
  EXPECT_EQ(replayed.x_m, in_memory.x_m);
  EXPECT_EQ(replayed.y_m, in_memory.y_m);
  EXPECT_EQ(replayed.kappa_per_m, in_memory.kappa_per_m);
  EXPECT_EQ(replayed.segment, in_memory.segment);
  EXPECT_EQ(replayed.speed_filtered_m_per_s, in_memory.speed_filtered_m_per_s);
  EXPECT_EQ(replayed.material_speed_m_per_s, in_memory.material_speed_m_per_s);
  EXPECT_EQ(replayed.base_relative_material_speed_filtered_m_per_s,
            in_memory.base_relative_material_speed_filtered_m_per_s);
  EXPECT_EQ(replayed.peak_speed_m_per_s, in_memory.peak_speed_m_per_s);
  EXPECT_EQ(replayed.onset_time_s, in_memory.onset_time_s);
  EXPECT_EQ(replayed.end_time_s, in_memory.end_time_s);
  // The material speed at the base is the drift's 0.1 m/s (central differences).
  for (std::size_t j = 0; j < replayed.t_s.size(); ++j) {
    const double relative = replayed.base_relative_material_speed_m_per_s[j], lab = replayed.material_speed_m_per_s[j];
    EXPECT_LE(std::abs(lab - relative), 0.1 + 1e-9) << j;
  }
}

TEST(MaterialSpeedAt, RigidRotationGivesOmegaTimesS) {
  // A straight arm turning about its base at 2 rad/s: |r_t(s)| = 2 s. No vx/vy
  // given, so the speed comes from central differences of positions.
  const std::vector<double> s = Grid(41);
  ArmTrajectory trajectory{s, {}};
  for (int k = 0; k <= 50; ++k) {
    ArmFrame frame;
    frame.t_s = k * 0.002;
    const double angle = 2.0 * frame.t_s;
    for (double si : s) {
      frame.x_m.push_back(si * std::cos(angle));
      frame.y_m.push_back(si * std::sin(angle));
      frame.kappa_per_m.push_back(0.0);
    }
    trajectory.frames.push_back(frame);
  }
  const PointSpeedSeries series = MaterialSpeedAt(trajectory, std::vector<double>(51, 0.15), {1.0, 2});
  for (double v : series.speed_m_per_s) EXPECT_NEAR(v, 0.3, 1e-5);
  for (double v : series.speed_filtered_m_per_s) EXPECT_NEAR(v, 0.3, 1e-5);
}

TEST(TrackBend, StraightArmHasNoBend) {
  const std::vector<double> s = Grid(21);
  ArmTrajectory trajectory{s, {}};
  for (int k = 0; k < 10; ++k) trajectory.frames.push_back(MakeFrame(k * 0.01, s, {}));
  const BendTrack track = TrackBend(trajectory);
  EXPECT_TRUE(track.t_s.empty());
  EXPECT_EQ(track.main_segment, -1);
  EXPECT_EQ(track.reason, "no frame has an interior curvature peak");
}

TEST(TrackBend, AFrameRateTooLowForTheFilterIsAnOutcomeNotAFailure) {
  // One frame per second cannot carry a 1 Hz low-pass: the bend moves, but
  // its speeds are not defined, and the track says why instead of throwing.
  const std::vector<double> s = Grid(101);
  ArmTrajectory trajectory{s, {}};
  for (int k = 0; k < 10; ++k) trajectory.frames.push_back(MakeFrame(k, s, {{5.0, 0.05 + 0.01 * k, 0.012}}));
  const BendTrack track = TrackBend(trajectory);
  EXPECT_EQ(track.main_segment, -1);
  EXPECT_TRUE(track.t_s.empty());
  EXPECT_EQ(track.reason, "a 1 Hz low-pass needs more than 2 frames per second, got 1");
  const PointSpeedSeries at_fixed_s = MaterialSpeedAt(trajectory, std::vector<double>(10, 0.1));
  EXPECT_EQ(at_fixed_s.speed_m_per_s.size(), 10u);
  EXPECT_TRUE(at_fixed_s.speed_filtered_m_per_s.empty());
  EXPECT_EQ(at_fixed_s.reason, track.reason);
}

}  // namespace
}  // namespace octoarm
