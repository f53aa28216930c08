#include "compare/compare.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/testing/bending_arm.h"
#include "tests/testing/input_error.h"

namespace octoarm::compare {
namespace {

// A bend track with one segment whose filtered speed is `speed(t)`, on an
// arm whose base stays put (base-relative speeds equal the lab ones).
BendTrack Track(double rate_hz, double duration_s, double (*speed)(double)) {
  BendTrack track;
  track.main_segment = 0;
  for (int i = 0; i <= static_cast<int>(duration_s * rate_hz); ++i) {
    const double t = i / rate_hz;
    track.t_s.push_back(t);
    track.segment.push_back(0);
    track.speed_filtered_m_per_s.push_back(speed(t));
    track.material_speed_filtered_m_per_s.push_back(speed(t));
    track.base_relative_speed_filtered_m_per_s.push_back(speed(t));
    track.base_relative_material_speed_filtered_m_per_s.push_back(speed(t));
  }
  return track;
}

double Gaussian(double t) { return 0.15 * std::exp(-0.5 * std::pow((t - 0.4) / 0.12, 2)); }
// The same bell, twice as fast and twice as long, delayed by 0.3 s.
double SlowGaussian(double t) { return 0.3 * std::exp(-0.5 * std::pow((t - 1.1) / 0.24, 2)); }
double Ramp(double t) { return 0.01 + 0.1 * t; }

TEST(FitBell, RecoversAGaussianExactly) {
  const BendTrack track = Track(100, 1.0, Gaussian);
  const BellFit fit = FitBell(track.t_s, track.speed_filtered_m_per_s);
  EXPECT_NEAR(fit.peak_m_per_s, 0.15, 1e-9);
  EXPECT_NEAR(fit.center_s, 0.4, 1e-9);
  EXPECT_NEAR(fit.width_s, 0.12, 1e-9);
  EXPECT_NEAR(fit.r2, 1.0, 1e-9);
  EXPECT_TRUE(fit.bell);
}

TEST(FitBell, AMonotoneRampIsNoBell) {
  const BendTrack track = Track(100, 1.0, Ramp);
  // ln(ramp) is concave, so a Gaussian flank fits it closely; its centre lies
  // beyond the data, which is what tells a ramp from a bell.
  const BellFit fit = FitBell(track.t_s, track.speed_filtered_m_per_s);
  EXPECT_FALSE(fit.bell);
  EXPECT_GT(fit.center_s, 1.0);
}

TEST(CompareProfiles, NormalisationMakesScaledBellsIdentical) {
  const ComparisonResult result =
      CompareProfiles(Track(60, 1.0, Gaussian), Track(100, 2.5, SlowGaussian)).result.value();
  EXPECT_NEAR(result.metrics.correlation, 1.0, 1e-3);
  // Onsets fall on 60 Hz and 100 Hz samples: up to one sample of misalignment.
  EXPECT_LT(result.metrics.nrmse, 0.02);
  EXPECT_NEAR(result.metrics.peak_time_shift, 0.0, 0.02);
  EXPECT_NEAR(result.metrics.peak_speed_ratio, 2.0, 1e-3);
  // Peaks 1 sigma-multiple later from their onsets: the slow bell's is twice as far.
  const double e_offset = result.experiment.peak_time_s - result.experiment.onset_s;
  EXPECT_NEAR(result.metrics.peak_time_shift_s, e_offset, 0.03);
  // Onset at 10 % of the peak: center - sigma sqrt(2 ln 10).
  EXPECT_NEAR(result.experiment.onset_s, 0.4 - 0.12 * std::sqrt(2 * std::log(10.0)), 1.0 / 60);
  EXPECT_NEAR(result.experiment.bell_fit.r2, 1.0, 1e-6);
}

TEST(CompareProfiles, ABellAgainstARampCorrelatesPoorly) {
  const ComparisonResult result = CompareProfiles(Track(100, 1.0, Gaussian), Track(100, 1.0, Ramp)).result.value();
  EXPECT_LT(result.metrics.correlation, 0.5);
  EXPECT_GT(result.metrics.nrmse, 0.2);
}

TEST(CompareProfiles, ComparesTheChosenSpeedOnBothSides) {
  BendTrack bell = Track(100, 1.0, Gaussian);
  // Geometric speed flat, material speed a bell.
  for (auto* speed : {&bell.speed_filtered_m_per_s, &bell.base_relative_speed_filtered_m_per_s}) {
    for (double& v : *speed) v = 0.2;
  }
  ComparisonOptions options;
  options.quantity = BendSpeed::kMaterial;
  EXPECT_NEAR(ExtractProfile(bell, options)->peak_speed_m_per_s, 0.15, 1e-9);
  options.quantity = BendSpeed::kBendPoint;
  EXPECT_NEAR(ExtractProfile(bell, options)->peak_speed_m_per_s, 0.2, 1e-12);
}

TEST(CompareProfiles, ComparesBaseRelativeSpeedsUnlessToldTheLab) {
  // The base drifts at 0.05 m/s: the lab material speed carries it, the
  // base-relative one does not.
  BendTrack drifting = Track(100, 1.0, Gaussian);
  for (double& v : drifting.material_speed_filtered_m_per_s) v += 0.05;
  for (double& v : drifting.base_relative_speed_filtered_m_per_s) v = 0.2;
  ComparisonOptions options;
  EXPECT_EQ(options.frame, SpeedFrame::kBaseRelative);
  EXPECT_NEAR(ExtractProfile(drifting, options)->peak_speed_m_per_s, 0.15, 1e-9);
  options.quantity = BendSpeed::kBendPoint;
  EXPECT_NEAR(ExtractProfile(drifting, options)->peak_speed_m_per_s, 0.2, 1e-12);
  options.quantity = BendSpeed::kMaterial;
  options.frame = SpeedFrame::kLab;
  EXPECT_NEAR(ExtractProfile(drifting, options)->peak_speed_m_per_s, 0.2, 1e-9);
  EXPECT_EQ(CompareProfiles(drifting, drifting, options).result->frame, SpeedFrame::kLab);
}

TEST(CompareProfiles, ATrackWithoutABendIsAnOutcomeWithItsReason) {
  const BendTrack empty;
  const Comparison video_without = CompareProfiles(empty, Track(100, 1.0, Gaussian));
  EXPECT_FALSE(video_without.result);
  EXPECT_EQ(video_without.reason, "the video's bend track has no segment of 3 or more frames");
  const Comparison simulation_without = CompareProfiles(Track(100, 1.0, Gaussian), empty);
  EXPECT_EQ(simulation_without.reason, "the simulation's bend track has no segment of 3 or more frames");
  EXPECT_FALSE(ExtractProfile(empty));
}

TEST(CompareProfiles, BadOptionsAreBadInput) {
  ComparisonOptions bad;
  bad.grid_points = 1;
  EXPECT_EQ(testing::InputErrorOf([&] { bad.Check(); }), "compare options: grid_points: must be >= 3, got 1");
  bad.grid_points = 101;
  bad.onset_fraction = 1;
  EXPECT_EQ(testing::InputErrorOf([&] { CompareProfiles(Track(100, 1.0, Gaussian), Track(100, 1.0, Gaussian), bad); }),
            "compare options: onset_fraction: must be in (0, 1), got 1");
}

// The Gaussian bell scaled by `scale`, over `duration_s`.
BendTrack Scaled(double scale, double duration_s = 1.0) {
  BendTrack track = Track(100, duration_s, Gaussian);
  for (auto* series :
       {&track.speed_filtered_m_per_s, &track.material_speed_filtered_m_per_s,
        &track.base_relative_speed_filtered_m_per_s, &track.base_relative_material_speed_filtered_m_per_s}) {
    for (double& v : *series) v *= scale;
  }
  return track;
}

// 101 replicates whose speeds are the video's times `from` ... `from` +
// 0.2 evenly.
std::vector<BendTrack> ScaledReplicates(double from) {
  std::vector<BendTrack> replicates;
  for (int i = 0; i <= 100; ++i) replicates.push_back(Scaled(from + 0.2 * i / 100));
  return replicates;
}

// The band is `low` ... `high` times the video at every one of its times.
void ExpectBandIs(const SpeedBand& band, const SpeedProfile& video, double low, double high) {
  ASSERT_EQ(band.t_s.size(), video.t_s.size());
  for (std::size_t k = 0; k < band.t_s.size(); ++k) {
    const double v = video.speed_filtered_m_per_s[k];
    EXPECT_NEAR(band.low_m_per_s[k], low * v, 1e-12);
    EXPECT_NEAR(band.high_m_per_s[k], high * v, 1e-12);
  }
}

// Replicates at 0.9 ... 1.1 of the video: their errors' quantiles 0.05 and
// 0.95 are -0.09 and +0.09 of the video, so the 0.9 band is 0.91 and 1.09
// of it at every time.
TEST(BandOf, IsTheVideoLessTheQuantilesOfTheReplicatesErrors) {
  const SpeedProfile video = *ExtractProfile(Scaled(1.0));
  const SpeedBand band = BandOf(video, ScaledReplicates(0.9), 0.9);
  EXPECT_EQ(band.replicates, 101);
  EXPECT_DOUBLE_EQ(band.level, 0.9);
  ExpectBandIs(band, video, 0.91, 1.09);
}

// Replicates that read 1.0 ... 1.2 of the video (measured from a world
// whose truth is the video, they read 10 % high): the estimator's bias is
// taken off the video, the band 0.81 ... 0.99 of it, below it.
TEST(BandOf, TakesTheReplicatesBiasOffTheVideo) {
  const SpeedProfile video = *ExtractProfile(Scaled(1.0));
  ExpectBandIs(BandOf(video, ScaledReplicates(1.0), 0.9), video, 0.81, 0.99);
}

// A time that fewer than half the replicates hold has no band.
TEST(BandOf, LeavesOutTimesMostReplicatesDoNotHold) {
  std::vector<BendTrack> replicates;
  for (int i = 0; i < 10; ++i) replicates.push_back(Scaled(1.0, i < 6 ? 0.5 : 1.0));
  const SpeedProfile video = *ExtractProfile(Scaled(1.0));
  const SpeedBand band = BandOf(video, replicates, 0.9);
  ASSERT_FALSE(band.t_s.empty());
  EXPECT_NEAR(band.t_s.back(), 0.5, 1e-9);
}

// Replicates whose bend track splits in two at different times (each part
// 3 frames or more) still give their speed on both sides of the split: the
// band spans the whole profile, as from unsplit replicates; a part of 2
// frames gives none.
TEST(BandOf, TakesAReplicatesSpeedOnEitherSideOfASplit) {
  std::vector<BendTrack> replicates = ScaledReplicates(0.9);
  for (std::size_t r = 0; r < replicates.size(); ++r) {
    BendTrack& track = replicates[r];
    const std::size_t split = 10 + r % 70;
    for (std::size_t i = split; i < track.segment.size(); ++i) track.segment[i] = 1;
    track.main_segment = split > track.segment.size() / 2 ? 0 : 1;
  }
  const SpeedProfile video = *ExtractProfile(Scaled(1.0));
  ExpectBandIs(BandOf(video, replicates, 0.9), video, 0.91, 1.09);

  for (BendTrack& track : replicates) {
    track.segment.assign(track.segment.size(), 0);
    track.segment[0] = 2;  // the first two frames: a part of 2 frames.
    track.segment[1] = 2;
  }
  const SpeedBand band = BandOf(video, replicates, 0.9);
  ASSERT_EQ(band.t_s.size(), video.t_s.size() - 2);
  EXPECT_NEAR(band.t_s.front(), video.t_s[2], 1e-12);
}

TEST(InsideBandFraction, CountsTheMovementsTimesWhereTheSimulationLiesInTheBand) {
  const SpeedProfile video = *ExtractProfile(Scaled(1.0));
  const SpeedBand band = BandOf(video, ScaledReplicates(0.9), 0.9);
  EXPECT_DOUBLE_EQ(*InsideBandFraction(band, video, *ExtractProfile(Scaled(1.05)), 0.0), 1.0);
  EXPECT_DOUBLE_EQ(*InsideBandFraction(band, video, *ExtractProfile(Scaled(1.2)), 0.0), 0.0);
  // Started 2 s into the video, the simulation covers none of the movement.
  EXPECT_DOUBLE_EQ(*InsideBandFraction(band, video, *ExtractProfile(Scaled(1.0)), 2.0), 0.0);
  EXPECT_FALSE(InsideBandFraction(SpeedBand{}, video, video, 0.0));
}

// Video frame times k / fps over [0, duration_s].
std::vector<double> FrameTimes(double fps, double duration_s) {
  std::vector<double> times;
  for (int k = 0; k <= static_cast<int>(duration_s * fps + 1e-9); ++k) times.push_back(k / fps);
  return times;
}

// A bend travelling with a bell-shaped speed over 2 s, simulated at `dt_s`.
ArmTrajectory Simulated(double dt_s) {
  return testing::BendingArm(0.2, 2.0, dt_s, {}, testing::BendTravel::kBellShaped);
}

// The simulation's output at 500 frames/s, measured for a 30 frames/s
// video, is the same arm filmed at 30 frames/s: the speeds of an arm output
// at the frame times, to the interpolation's error. Its exact velocities,
// here deliberately wrong, are not what is measured: the video's speeds come
// from positions, and so do the simulation's.
TEST(MeasureSimulation, IsTheArmAtTheVideosFrameTimesMeasuredFromPositions) {
  ArmTrajectory simulation = Simulated(0.002);
  for (ArmFrame& frame : simulation.frames) {
    frame.vx_m_per_s.assign(simulation.s_m.size(), 10.0);
    frame.vy_m_per_s.assign(simulation.s_m.size(), 0.0);
  }
  const BendTrack measured = MeasureSimulation(simulation, FrameTimes(30, 2.0), 0.0, "simulation.json");
  const BendTrack filmed = TrackBend(Simulated(1.0 / 30));
  ASSERT_EQ(measured.t_s.size(), filmed.t_s.size());
  ASSERT_GT(filmed.peak_speed_m_per_s, 0.05);
  for (std::size_t k = 0; k < filmed.t_s.size(); ++k) {
    EXPECT_NEAR(measured.t_s[k], filmed.t_s[k], 1e-12);
    EXPECT_NEAR(measured.material_speed_filtered_m_per_s[k], filmed.material_speed_filtered_m_per_s[k],
                1e-3 * filmed.peak_speed_m_per_s);
  }
  EXPECT_NEAR(measured.peak_speed_m_per_s, filmed.peak_speed_m_per_s, 1e-3 * filmed.peak_speed_m_per_s);
}

// A simulation whose t = 0 is the video's 0.5 s is measured at the video's
// frames from 0.5 s to its end, 2.5 s, each at its own time.
TEST(MeasureSimulation, TakesTheVideosFramesTheSimulationSpans) {
  const BendTrack measured = MeasureSimulation(Simulated(0.01), FrameTimes(30, 4.0), 0.5, "simulation.json");
  const BendTrack filmed = TrackBend(Simulated(1.0 / 30));
  ASSERT_FALSE(measured.t_s.empty());
  EXPECT_EQ(measured.t_s.size(), filmed.t_s.size());
  EXPECT_NEAR(measured.t_s.front(), filmed.t_s.front(), 1e-9);
  EXPECT_NEAR(measured.t_s.back(), filmed.t_s.back(), 1e-9);
}

TEST(MeasureSimulation, RefusesAnOutputCoarserThanTheVideo) {
  EXPECT_EQ(testing::InputErrorOf([] { MeasureSimulation(Simulated(0.05), FrameTimes(30, 2.0), 0.0, "sim.json"); }),
            "sim.json: output interval 0.05 s is coarser than the video's frame interval 0.03333 s: simulate with "
            "time.output_interval at most 0.03333");
  EXPECT_EQ(testing::InputErrorOf([] { MeasureSimulation(Simulated(0.01), FrameTimes(30, 2.0), 5.0, "sim.json"); }),
            "sim.json: spans 0 of the video's frame times (simulation t = video t - 5 s)");
}

}  // namespace
}  // namespace octoarm::compare
