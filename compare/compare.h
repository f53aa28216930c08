#pragma once
// The compare stage: bend-speed profiles of the video (reconstruction) and
// of the simulation, each normalised as in the octopus literature (speed by
// its peak, time by the movement's duration: Gutfreund et al. 1996), a bell
// fit per profile, and agreement metrics between the two (paper Sec. VI-B,
// Fig. 6c).

#include <optional>
#include <string>
#include <vector>

#include "core/analysis/bend.h"
#include "core/check.h"

namespace octoarm::compare {

// Which speed of the bend is compared (the same on both sides).
enum class BendSpeed {
  // |r_t| of the material point at the bend point: rises and falls once
  // in a bend propagation (the authors' code measures the material point at
  // s_bar, which follows the bend within 9 mm in bend propagation:
  // docs/simulation.md).
  kMaterial,
  // |d/dt| of the bend point's position: a geometric speed, dominated by
  // the start-up transient of an arm set in motion at once.
  kBendPoint,
};

// In which frame the speed is measured.
enum class SpeedFrame {
  // With the base's translation removed: an animal that shifts its arm
  // while the bend travels is compared with a clamped simulated arm by the
  // bend's own movement.
  kBaseRelative,
  kLab,
};

struct ComparisonOptions {
  BendSpeed quantity = BendSpeed::kMaterial;
  SpeedFrame frame = SpeedFrame::kBaseRelative;
  // Samples of the common normalised-time grid on [0, 1] where the two
  // profiles are compared.
  int grid_points = 101;
  // The movement spans where the filtered speed exceeds this fraction of
  // its peak (the same rule as core/analysis/bend.h's onset and end).
  double onset_fraction = 0.1;

  // Throws InputError naming the field.
  void Check(const OptionsCheck& check = OptionsCheck("compare options")) const;
};

// A bell-shaped fit v(t) = peak exp(-(t - center)^2 / (2 width^2)).
struct BellFit {
  double peak_m_per_s = 0.0;
  double center_s = 0.0;
  double width_s = 0.0;
  double r2 = 0.0;  // coefficient of determination over the movement span.
  // The profile rises and falls: the fitted centre lies inside the samples'
  // time span (a monotone ramp is well fitted by a Gaussian's flank, but it
  // is no bell).
  bool bell = false;
  // The fitted curve at t; 0 without a width (no fit).
  double At(double t_s) const;
};

// One side's profile: the main segment of a bend track.
struct SpeedProfile {
  std::vector<double> t_s, speed_filtered_m_per_s;  // the main segment, as tracked
  // (t - onset) / duration and speed / peak over the movement: the samples
  // between the threshold crossings, with the crossings themselves (linear
  // between samples) first and last where the speed crosses inside the segment.
  std::vector<double> t_norm, speed_norm;
  double peak_speed_m_per_s = 0.0;
  double peak_time_s = 0.0;
  double onset_s = 0.0;
  double duration_s = 0.0;
  BellFit bell_fit;
};

// The video's profile's uncertainty: at each time of its main segment, the
// band that holds the true profile with probability `level` (each side's
// quantile of a bootstrap's replicate profiles, as a deviation from their
// median, laid around the video's own value).
struct SpeedBand {
  double level = 0.0;
  int replicates = 0;  // bootstrap replicates the band was drawn from.
  std::vector<double> t_s, low_m_per_s, high_m_per_s;
};

struct ComparisonMetrics {
  double correlation = 0.0;        // Pearson r of the normalised profiles on the common grid.
  double nrmse = 0.0;              // RMS difference of the normalised profiles (speeds are in [0, 1]).
  double peak_time_shift = 0.0;    // simulation minus experiment, in normalised time.
  double peak_time_shift_s = 0.0;  // the same from each onset, in seconds.
  double peak_speed_ratio = 0.0;   // simulation peak / experiment peak.
  // The fraction of the video's movement (onset to end) over which the
  // simulation's speed lies inside the video's band; unset without a band.
  std::optional<double> inside_band_fraction;
};

struct ComparisonResult {
  BendSpeed quantity = BendSpeed::kMaterial;  // what was compared
  SpeedFrame frame = SpeedFrame::kBaseRelative;
  SpeedProfile experiment, simulation;
  std::optional<SpeedBand> band;  // around the experiment's profile.
  ComparisonMetrics metrics;
};

// A comparison is an outcome, not a certainty: a side without a bend leaves
// nothing to compare, and `reason` says which and why.
struct Comparison {
  std::optional<ComparisonResult> result;
  std::string reason;  // set when result is not.
};

// The simulation measured as the video is: its arm at the video's frame
// times (the caller passes those of the video's main bend segment, so that
// both filters have their edges at the same frames; simulation time = video
// time - `simulation_start_s`; the times the simulation spans), through the bend rule of TrackFilmedBend, so its speeds
// come from positions at the frame rate, as the video's and truth.json's
// do. Throws InputError naming `simulation_file` when its output interval
// is coarser than the video's frame interval (no frame rate can be measured
// from fewer frames), or when it spans fewer than two of the video's frames.
BendTrack MeasureSimulation(const ArmTrajectory& simulation, const std::vector<double>& video_times_s,
                            double simulation_start_s, const std::string& simulation_file,
                            const BendOptions& options = {});

// The main segment's profile; nullopt when the track has no main segment
// of at least three samples (no bend).
std::optional<SpeedProfile> ExtractProfile(const BendTrack& bend, const ComparisonOptions& options = {});
// The normalised profile at grid_points equally spaced normalised times on
// [0, 1] (linear between samples): where two profiles are compared.
std::vector<double> NormalisedOnGrid(const SpeedProfile& profile, int grid_points);

BellFit FitBell(const std::vector<double>& t_s, const std::vector<double>& speed);

// The band at `level` (in (0, 1)) around `video` from the bend tracks of
// the video's bootstrap replicates: at each of the profile's times, the
// replicates that hold that frame in a segment of 3 or more frames (at
// least half of them, else the time is left out; a replicate whose track
// splits where the video's does not still measures the bend on either
// side) give their filtered speed there. The replicates are measurements
// of a world whose truth is the video's profile (the fit), so their
// deviations from it are the estimator's errors: the band is the video's
// value less their quantiles, [2 v - q_(1+level)/2, 2 v - q_(1-level)/2]
// (the basic bootstrap interval), which takes their mean error, the bias,
// off the video as well as spanning their spread.
SpeedBand BandOf(const SpeedProfile& video, const std::vector<BendTrack>& replicates, double level,
                 const ComparisonOptions& options = {});
// The fraction of the band's times inside the video's movement (onset to
// onset + duration) at which the simulation's speed (its profile linear
// between samples, at video time - `simulation_start_s`) lies inside the
// band; times outside the simulation's profile count as outside. Unset
// when no band time falls in the movement.
std::optional<double> InsideBandFraction(const SpeedBand& band, const SpeedProfile& video,
                                         const SpeedProfile& simulation, double simulation_start_s);
// Throws InputError for bad options only.
Comparison CompareProfiles(const BendTrack& experiment, const BendTrack& simulation,
                           const ComparisonOptions& options = {});

}  // namespace octoarm::compare
