#include "reconstruction/weights.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "core/log/logging.h"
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

// The vertex of the parabola through three points, x[1] the lowest, kept
// between x[0] and x[2]; x[1] when an end is infinite or they are collinear.
double ParabolaVertex(std::array<double, 3> x, std::array<double, 3> f) {
  if (!std::isfinite(f[0]) || !std::isfinite(f[2])) return x[1];
  const double a = x[1] - x[0], b = x[1] - x[2];
  const double denominator = a * (f[1] - f[2]) - b * (f[1] - f[0]);
  if (denominator == 0 || !std::isfinite(denominator)) return x[1];
  const double vertex = x[1] - 0.5 * (a * a * (f[1] - f[2]) - b * b * (f[1] - f[0])) / denominator;
  return std::clamp(vertex, std::min(x[0], x[2]), std::max(x[0], x[2]));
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

double MinimizeInLog10(const std::function<double(double log10_weight)>& score, double start, double step, double low,
                       double high) {
  constexpr double kNone = std::numeric_limits<double>::infinity();  // the score beyond a bound.
  start = std::clamp(start, low, high);
  const double f_start = score(start);
  const double up = std::min(high, start + step);
  const double f_up = up > start ? score(up) : kNone;
  double direction = 1.0, lowest = up, f_lowest = f_up;
  if (!(f_up < f_start)) {
    const double down = std::max(low, start - step);
    const double f_down = down < start ? score(down) : kNone;
    if (!(f_down < f_start)) return ParabolaVertex({down, start, up}, {f_down, f_start, f_up});
    direction = -1.0, lowest = down, f_lowest = f_down;
  }
  double behind = start, f_behind = f_start;
  for (;;) {
    const double next = std::clamp(lowest + direction * step, low, high);
    if (next == lowest) return lowest;
    const double f_next = score(next);
    if (!(f_next < f_lowest)) return ParabolaVertex({behind, lowest, next}, {f_behind, f_lowest, f_next});
    behind = lowest, f_behind = f_lowest;
    lowest = next, f_lowest = f_next;
  }
}

FrameWeights CenterlineFit::At(double chi_c) const {
  FrameWeights w = CenterlineOnly(weights);
  w.chi_c_n_per_m = chi_c;
  return w;
}

double CenterlineFit::Fit(const std::vector<FrameData>& data, std::vector<FrameState>& states, double chi_c,
                          bool in_sequence) const {
  const FrameWeights w = At(chi_c);
  for (std::size_t i = 0; i < data.size(); ++i) {
    const FrameState* previous = in_sequence && i > 0 ? &states[i - 1] : nullptr;
    states[i] = SolvePilotFrame(grid, data[i], w, states[i], previous, fit_base_angle, limits, false).solve.state;
  }
  return DiscrepancyRatio(grid, data, states, sigma_c_m);
}

double CenterlineFit::CrossValidate(const std::vector<FrameData>& data, const std::vector<FrameState>& starts,
                                    std::vector<FrameState>& states, double chi_c) const {
  const FrameWeights w = At(chi_c);
  std::vector<double> z;  // residuals of the points, each as one tracked point's.
  double hat_trace = 0.0;
  bool defined = true;
  for (std::size_t i = 0; i < data.size(); ++i) {
    PilotSolve pilot = SolvePilotFrame(grid, data[i], w, states[i], &starts[i], fit_base_angle, limits, true);
    states[i] = std::move(pilot.solve.state);
    if (pilot.leverage.size() != data[i].points_m.size()) defined = false;
    if (!defined) continue;
    for (std::size_t j = 0; j < pilot.leverage.size(); ++j) {
      z.push_back(pilot.residual_m[j] * std::sqrt(static_cast<double>(data[i].point_counts[j])));
      hat_trace += pilot.leverage[j];
    }
  }
  if (!defined) return std::numeric_limits<double>::infinity();
  // Winsorised at kWinsor robust standard deviations of these residuals
  // (not of sigma_c, which a floor or smooth tracking errors can put well
  // below them): an outlier counts as a point there.
  constexpr double kWinsor = 3.0;
  std::vector<double> magnitude(z.size());
  for (std::size_t j = 0; j < z.size(); ++j) magnitude[j] = std::abs(z[j]);
  const double clip = kWinsor * kMadToSigma * Median(magnitude);
  double squares = 0.0;
  for (double v : magnitude) squares += std::min(v * v, clip * clip);
  const double score = GeneralisedCrossValidation(static_cast<double>(z.size()), squares, hat_trace);
  log::Debug("reconstruction: chi_c {:.4g} N/m: GCV {:.5g}, {:.1f} degrees of freedom for {} centerline points", chi_c,
             score, hat_trace, z.size());
  return score;
}

double ChooseCenterlineWeight(const CenterlineFit& fit, const std::vector<FrameData>& data,
                              std::vector<FrameState>& states) {
  const std::vector<FrameState> starts = states;
  const double reference = std::log10(fit.grid.mean_bending_stiffness_n_m2 / std::pow(fit.grid.length_m, 3));
  const auto score = [&](double log10_chi_c) {
    return fit.CrossValidate(data, starts, states, std::pow(10.0, log10_chi_c));
  };
  return std::pow(10.0, MinimizeInLog10(score, reference + 5, 0.5, reference - 2, reference + 12));
}

MarkerArclengths EstimateMarkerArclengths(const RodGrid& grid, const CenterlineTrack& track,
                                          const std::vector<int>& frames, const std::vector<FrameState>& states,
                                          int marker_count) {
  std::vector<std::vector<double>> samples(marker_count);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const Eigen::Matrix2Xd nodes = NodeMatrix(grid, states[i]);
    for (const FrameMark& mark : track.frames[frames[i]].marks) {
      if (mark.marker >= 0 && mark.marker < marker_count) {
        samples[mark.marker].push_back(NearestArclength(grid, nodes, mark.position_m));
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
