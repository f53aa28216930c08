#include "reconstruction/weights.h"

#include <algorithm>
#include <cmath>

#include "core/statistics.h"

namespace octoarm::reconstruction {
namespace {

// The difference-based estimate itself (0 without interior points).
double SecondDifferenceNoise(const CenterlineTrack& track, const std::vector<int>& frames) {
  std::vector<double> d;
  for (int f : frames) {
    const std::vector<Eigen::Vector2d>& p = track.frames[f].centerline_m;
    for (std::size_t j = 1; j + 1 < p.size(); ++j) {
      const Eigen::Vector2d chord = p[j + 1] - p[j - 1];
      if (chord.norm() == 0) continue;
      const Eigen::Vector2d normal(-chord.y() / chord.norm(), chord.x() / chord.norm());
      d.push_back(normal.dot(p[j - 1] - 2 * p[j] + p[j + 1]));
    }
  }
  if (d.empty()) return 0.0;
  return MadSigma(d) / std::sqrt(6.0);
}

}  // namespace

void PixelScale::Add(const TrackedFrame& frame) {
  if (full() || frame.centerline_px.size() != frame.centerline_m.size()) return;
  for (std::size_t j = 1; j < frame.centerline_m.size(); ++j) {
    const double px = (frame.centerline_px[j] - frame.centerline_px[j - 1]).norm();
    if (px > 0) ratios_.push_back((frame.centerline_m[j] - frame.centerline_m[j - 1]).norm() / px);
  }
}

double PixelScale::MetersPerPixel() const { return ratios_.empty() ? 0.0 : Median(ratios_); }

double MetersPerPixel(const CenterlineTrack& track) {
  PixelScale scale;
  for (const TrackedFrame& frame : track.frames) scale.Add(frame);
  return scale.MetersPerPixel();
}

double EstimateCenterlineNoise(const CenterlineTrack& track, const std::vector<int>& frames, double floor_px,
                               double meters_per_pixel, double arm_length_m) {
  const double sigma = std::max(SecondDifferenceNoise(track, frames), floor_px * meters_per_pixel);
  return sigma > 0 ? sigma : 1e-4 * arm_length_m;
}

double DiscrepancyRatio(const RodGrid& grid, const std::vector<FrameData>& data, const std::vector<FrameState>& states,
                        double sigma_c_m) {
  std::vector<double> z;
  for (std::size_t i = 0; i < data.size(); ++i) {
    const RodShape shape(grid, states[i].theta_rad);
    for (std::size_t j = 0; j < data[i].points_m.size(); ++j) {
      const double r = shape.CenterlineResidual(data[i].points_m[j]);
      z.push_back(std::abs(r) * std::sqrt(static_cast<double>(data[i].point_counts[j])) / sigma_c_m);
    }
  }
  return kMadToSigma * Median(z);
}

double WeightByDiscrepancy(const std::function<double(double weight)>& ratio, double log10_low, double log10_high,
                           int halvings) {
  double lo = log10_low, hi = log10_high;
  for (int step = 0; step < halvings; ++step) {
    const double mid = 0.5 * (lo + hi);
    // Ratio above 1: the fit is too smooth for the noise, so more weight.
    (ratio(std::pow(10.0, mid)) > 1.0 ? lo : hi) = mid;
  }
  return std::pow(10.0, 0.5 * (lo + hi));
}

double CenterlineFit::Fit(const std::vector<FrameData>& data, std::vector<FrameState>& states, double chi_c,
                          bool in_sequence) const {
  FrameWeights w = weights;
  w.chi_c_n_per_m = chi_c;
  w.chi_r_n_per_m = 0.0;
  for (std::size_t i = 0; i < data.size(); ++i) {
    if (in_sequence && i > 0 && FrameCost(grid, data[i], w, states[i - 1]) < FrameCost(grid, data[i], w, states[i])) {
      states[i] = states[i - 1];
    }
    states[i] = SolveFrame(grid, data[i], w, states[i], fit_base_angle, limits).state;
  }
  return DiscrepancyRatio(grid, data, states, sigma_c_m);
}

double ChooseCenterlineWeight(const CenterlineFit& fit, const std::vector<FrameData>& data,
                              std::vector<FrameState>& states) {
  const double reference = fit.grid.mean_bending_stiffness_n_m2 / std::pow(fit.grid.length_m, 3);
  const double center = std::log10(reference);
  return WeightByDiscrepancy([&](double chi_c) { return fit.Fit(data, states, chi_c); }, center - 2, center + 12, 7);
}

MarkerArclengths EstimateMarkerArclengths(const RodGrid& grid, const CenterlineTrack& track,
                                          const std::vector<int>& frames, const std::vector<FrameState>& states,
                                          int marker_count) {
  std::vector<std::vector<double>> samples(marker_count);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    for (const FrameMark& mark : track.frames[frames[i]].marks) {
      if (mark.marker >= 0 && mark.marker < marker_count) {
        samples[mark.marker].push_back(NearestArclength(grid, states[i], mark.position_m));
      }
    }
  }
  MarkerArclengths estimate;
  estimate.arclengths_m.assign(marker_count, std::nullopt);
  estimate.samples.assign(marker_count, 0);
  for (int id = 0; id < marker_count; ++id) {
    estimate.samples[id] = static_cast<int>(samples[id].size());
    if (!samples[id].empty()) estimate.arclengths_m[id] = Median(samples[id]);
  }
  return estimate;
}

double MarkNoise(const RodGrid& grid, const CenterlineTrack& track, const std::vector<int>& frames,
                 const std::vector<FrameState>& states, const std::vector<std::optional<double>>& arclengths_m,
                 double sigma_c_m) {
  std::vector<double> components;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const RodShape shape(grid, states[i].theta_rad);
    for (const MarkObservation& mark : MarkObservations(track.frames[frames[i]], arclengths_m)) {
      const Eigen::Vector2d r = shape.PositionAt(mark.arclength_m) - mark.position_m;
      components.push_back(std::abs(r.x()));
      components.push_back(std::abs(r.y()));
    }
  }
  return components.empty() ? sigma_c_m : std::max(sigma_c_m, kMadToSigma * Median(components));
}

}  // namespace octoarm::reconstruction
