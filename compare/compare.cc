#include "compare/compare.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>

#include "core/error.h"
#include "core/polyline.h"
#include "core/statistics.h"

namespace octoarm::compare {

double BellFit::At(double t_s) const {
  return width_s > 0 ? peak_m_per_s * std::exp(-0.5 * std::pow((t_s - center_s) / width_s, 2)) : 0.0;
}
namespace {

// The filtered series that options compare.
const std::vector<double>& FilteredSpeed(const BendTrack& bend, const ComparisonOptions& options) {
  const bool relative = options.frame == SpeedFrame::kBaseRelative;
  if (options.quantity == BendSpeed::kMaterial) {
    return relative ? bend.base_relative_material_speed_filtered_m_per_s : bend.material_speed_filtered_m_per_s;
  }
  return relative ? bend.base_relative_speed_filtered_m_per_s : bend.speed_filtered_m_per_s;
}

}  // namespace

BendTrack MeasureSimulation(const ArmTrajectory& simulation, const std::vector<double>& video_times_s,
                            double simulation_start_s, const std::string& simulation_file, const BendOptions& options) {
  std::vector<double> simulated_t;
  for (const ArmFrame& frame : simulation.frames) simulated_t.push_back(frame.t_s);
  const double video_interval = MedianStep(video_times_s);
  const double simulated_interval = MedianStep(simulated_t);
  // Output steps land on the integrator's steps: a frame interval matched to
  // a few parts in a million is the same.
  if (simulated_interval > video_interval * (1 + 1e-6) + 1e-12) {
    throw InputError(simulation_file,
                     fmt::format("output interval {:.4g} s is coarser than the video's frame interval {:.4g} s: "
                                 "simulate with time.output_interval at most {:.4g}",
                                 simulated_interval, video_interval, video_interval));
  }
  std::vector<double> times;
  if (!simulated_t.empty()) {
    // The slack keeps a frame that lands on the simulation's end up to rounding.
    const double slack = 1e-9 * std::max(1.0, std::abs(simulated_t.back()));
    for (double t : video_times_s) {
      const double at = t - simulation_start_s;
      if (at >= simulated_t.front() - slack && at <= simulated_t.back() + slack) times.push_back(at);
    }
  }
  if (times.size() < 2) {
    throw InputError(simulation_file,
                     fmt::format("spans {} of the video's frame times (simulation t = video t - {:.4g} s)",
                                 times.size(), simulation_start_s));
  }
  return TrackFilmedBend(simulation, times, options);
}

void ComparisonOptions::Check(const OptionsCheck& check) const {
  check.AtLeast("grid_points", grid_points, 3).Between("onset_fraction", onset_fraction, 0, 1);
}

BellFit FitBell(const std::vector<double>& t_s, const std::vector<double>& speed) {
  BellFit fit;
  if (t_s.size() < 3) return fit;
  // Caruana's method: ln v is a parabola for a Gaussian; weighting each row by
  // v (Guo's refinement) keeps the noisy low tails from dominating.
  const double peak = *std::max_element(speed.begin(), speed.end());
  Eigen::MatrixXd a(t_s.size(), 3);
  Eigen::VectorXd b(t_s.size());
  Eigen::Index rows = 0;
  for (std::size_t i = 0; i < t_s.size(); ++i) {
    if (!(speed[i] > 0.05 * peak)) continue;
    a.row(rows) << speed[i], speed[i] * t_s[i], speed[i] * t_s[i] * t_s[i];
    b(rows) = speed[i] * std::log(speed[i]);
    ++rows;
  }
  if (rows < 3) return fit;
  const Eigen::Vector3d c = a.topRows(rows).colPivHouseholderQr().solve(b.head(rows));
  if (!(c(2) < 0)) return fit;  // ln v opens upward: no bell.
  fit.center_s = -c(1) / (2 * c(2));
  fit.width_s = std::sqrt(-1 / (2 * c(2)));
  fit.peak_m_per_s = std::exp(c(0) - c(1) * c(1) / (4 * c(2)));
  double mean = 0;
  for (double v : speed) mean += v;
  mean /= static_cast<double>(speed.size());
  double residual = 0, total = 0;
  for (std::size_t i = 0; i < t_s.size(); ++i) {
    const double model = fit.At(t_s[i]);
    residual += std::pow(speed[i] - model, 2);
    total += std::pow(speed[i] - mean, 2);
  }
  fit.r2 = total > 0 ? 1 - residual / total : 0.0;
  fit.bell = fit.center_s > t_s.front() && fit.center_s < t_s.back();
  return fit;
}

std::optional<SpeedProfile> ExtractProfile(const BendTrack& bend, const ComparisonOptions& options) {
  options.Check();
  SpeedProfile profile;
  const std::vector<double>& speed = FilteredSpeed(bend, options);
  for (std::size_t i = 0; i < bend.t_s.size(); ++i) {
    if (bend.segment[i] != bend.main_segment) continue;
    profile.t_s.push_back(bend.t_s[i]);
    profile.speed_filtered_m_per_s.push_back(speed[i]);
  }
  if (profile.t_s.size() < 3) return std::nullopt;
  const std::vector<double>& v = profile.speed_filtered_m_per_s;
  const std::size_t peak = static_cast<std::size_t>(std::max_element(v.begin(), v.end()) - v.begin());
  profile.peak_speed_m_per_s = v[peak];
  profile.peak_time_s = profile.t_s[peak];
  const double threshold = options.onset_fraction * v[peak];
  std::size_t onset = peak, end = peak;
  while (onset > 0 && v[onset - 1] >= threshold) --onset;
  while (end + 1 < v.size() && v[end + 1] >= threshold) ++end;
  // The crossings of the threshold, linear between samples, so that the
  // normalisation moves continuously with the data (a fit differentiates it).
  const std::vector<double>& t = profile.t_s;
  auto crossing = [&](std::size_t below, std::size_t above) {
    return t[below] + (threshold - v[below]) / (v[above] - v[below]) * (t[above] - t[below]);
  };
  const bool rises = onset > 0 && v[onset - 1] < threshold;
  const bool falls = end + 1 < v.size() && v[end + 1] < threshold;
  profile.onset_s = rises ? crossing(onset - 1, onset) : t[onset];
  const double end_s = falls ? crossing(end + 1, end) : t[end];
  profile.duration_s = end_s - profile.onset_s;
  auto add_normalised = [&](double at_s, double speed) {
    profile.t_norm.push_back(profile.duration_s > 0 ? (at_s - profile.onset_s) / profile.duration_s : 0.0);
    profile.speed_norm.push_back(speed / v[peak]);
  };
  if (rises) add_normalised(profile.onset_s, threshold);
  std::vector<double> span_t, span_v;
  for (std::size_t i = onset; i <= end; ++i) {
    span_t.push_back(t[i]);
    span_v.push_back(v[i]);
    add_normalised(t[i], v[i]);
  }
  if (falls) add_normalised(end_s, threshold);
  profile.bell_fit = FitBell(span_t, span_v);
  return profile;
}

SpeedBand BandOf(const SpeedProfile& video, const std::vector<BendTrack>& replicates, double level,
                 const ComparisonOptions& options) {
  SpeedBand band;
  band.level = level;
  band.replicates = static_cast<int>(replicates.size());
  // Each replicate's filtered speed by frame time, over its segments of 3
  // or more frames: a replicate whose bend track splits where the video's
  // does not still measures the bend on either side.
  std::vector<std::map<long long, double>> speeds(replicates.size());
  for (std::size_t r = 0; r < replicates.size(); ++r) {
    const BendTrack& replicate = replicates[r];
    const std::vector<double>& speed = FilteredSpeed(replicate, options);
    std::map<int, int> frames_in;
    for (int segment : replicate.segment) ++frames_in[segment];
    for (std::size_t i = 0; i < replicate.t_s.size(); ++i) {
      if (frames_in[replicate.segment[i]] >= 3) speeds[r][std::llround(replicate.t_s[i] * 1e6)] = speed[i];
    }
  }
  for (std::size_t k = 0; k < video.t_s.size(); ++k) {
    const double t = video.t_s[k];
    std::vector<double> values;
    for (const std::map<long long, double>& at : speeds) {
      const auto it = at.find(std::llround(t * 1e6));
      if (it != at.end()) values.push_back(it->second);
    }
    if (values.empty() || 2 * values.size() < replicates.size()) continue;
    // The replicates' errors are their deviations from the video's profile
    // (their truth); the truth's place about the video's is the mirror of
    // theirs about it, bias included (the basic bootstrap interval).
    const double v = video.speed_filtered_m_per_s[k];
    band.t_s.push_back(t);
    band.low_m_per_s.push_back(std::max(0.0, 2 * v - Quantile(values, (1 + level) / 2)));
    band.high_m_per_s.push_back(2 * v - Quantile(values, (1 - level) / 2));
  }
  return band;
}

std::optional<double> InsideBandFraction(const SpeedBand& band, const SpeedProfile& video,
                                         const SpeedProfile& simulation, double simulation_start_s) {
  int inside = 0, count = 0;
  const std::vector<double>& ts = simulation.t_s;
  for (std::size_t k = 0; k < band.t_s.size(); ++k) {
    const double t = band.t_s[k];
    if (t < video.onset_s - 1e-9 || t > video.onset_s + video.duration_s + 1e-9) continue;
    ++count;
    const double at = t - simulation_start_s;
    if (ts.empty() || at < ts.front() - 1e-9 || at > ts.back() + 1e-9) continue;
    const double v = InterpolateLinear(ts, simulation.speed_filtered_m_per_s, at);
    if (v >= band.low_m_per_s[k] && v <= band.high_m_per_s[k]) ++inside;
  }
  if (count == 0) return std::nullopt;
  return static_cast<double>(inside) / count;
}

std::vector<double> NormalisedOnGrid(const SpeedProfile& profile, int grid_points) {
  std::vector<double> values;
  for (int i = 0; i < grid_points; ++i) {
    values.push_back(InterpolateLinear(profile.t_norm, profile.speed_norm, static_cast<double>(i) / (grid_points - 1)));
  }
  return values;
}

Comparison CompareProfiles(const BendTrack& experiment, const BendTrack& simulation, const ComparisonOptions& options) {
  const std::optional<SpeedProfile> video = ExtractProfile(experiment, options);
  const std::optional<SpeedProfile> simulated = ExtractProfile(simulation, options);
  if (!video || !simulated) {
    return {std::nullopt, std::string(!video ? "the video's" : "the simulation's") +
                              " bend track has no segment of 3 or more frames"};
  }
  if (video->t_norm.size() < 2 || simulated->t_norm.size() < 2) {
    return {std::nullopt, std::string(video->t_norm.size() < 2 ? "the video's" : "the simulation's") +
                              " movement spans fewer than 2 samples"};
  }
  ComparisonResult result;
  result.quantity = options.quantity;
  result.frame = options.frame;
  result.experiment = *video;
  result.simulation = *simulated;
  const SpeedProfile& e = result.experiment;
  const SpeedProfile& s = result.simulation;
  const std::vector<double> ve = NormalisedOnGrid(e, options.grid_points);
  const std::vector<double> vs = NormalisedOnGrid(s, options.grid_points);
  double squared = 0;
  for (std::size_t i = 0; i < ve.size(); ++i) squared += std::pow(ve[i] - vs[i], 2);
  ComparisonMetrics& m = result.metrics;
  m.correlation = PearsonCorrelation(ve, vs);
  m.nrmse = std::sqrt(squared / options.grid_points);
  auto peak_norm = [](const SpeedProfile& p) {
    return p.duration_s > 0 ? (p.peak_time_s - p.onset_s) / p.duration_s : 0.0;
  };
  m.peak_time_shift = peak_norm(s) - peak_norm(e);
  m.peak_time_shift_s = (s.peak_time_s - s.onset_s) - (e.peak_time_s - e.onset_s);
  m.peak_speed_ratio = s.peak_speed_m_per_s / e.peak_speed_m_per_s;
  return {result, ""};
}

}  // namespace octoarm::compare
