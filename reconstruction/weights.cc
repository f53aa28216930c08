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

CrossValidation CrossValidationOf(const std::vector<FrameInfluence>& frames, double clip_m) {
  CrossValidation cv;
  std::vector<double> magnitude;
  bool defined = true;
  for (const FrameInfluence& frame : frames) {
    defined = defined && frame.defined;
    cv.hat_trace += frame.hat_trace;
    for (double z : frame.residual_m) magnitude.push_back(std::abs(z));
  }
  cv.points = static_cast<double>(magnitude.size());
  if (!defined || magnitude.empty()) {
    cv.score = std::numeric_limits<double>::infinity();
    return cv;
  }
  // Winsorised at kWinsor robust standard deviations of these residuals
  // (not of sigma_c, which a floor or smooth tracking errors can put well
  // below them): an outlier counts as a point there.
  constexpr double kWinsor = 3.0;
  cv.clip_m = clip_m > 0 ? clip_m : kWinsor * kMadToSigma * Median(magnitude);
  for (double v : magnitude) cv.squares_m2 += std::min(v * v, cv.clip_m * cv.clip_m);
  cv.score = GeneralisedCrossValidation(cv.points, cv.squares_m2, cv.hat_trace);
  return cv;
}

FrameWeights CenterlineFit::At(double chi_c) const {
  FrameWeights w = CenterlineOnly(weights);
  w.chi_c_n_per_m = chi_c;
  return w;
}

namespace {

// A pilot solve's influence (FrameInfluence) from its residuals and leverages.
FrameInfluence InfluenceOf(const FrameData& data, const PilotSolve& pilot) {
  FrameInfluence influence;
  influence.defined = pilot.leverage.size() == data.points_m.size();
  if (!influence.defined) return influence;
  for (std::size_t j = 0; j < pilot.leverage.size(); ++j) {
    influence.residual_m.push_back(pilot.residual_m[j] * std::sqrt(static_cast<double>(data.point_counts[j])));
    influence.hat_trace += pilot.leverage[j];
  }
  return influence;
}

}  // namespace

std::vector<FrameInfluence> CenterlineFit::Fit(const std::vector<FrameData>& data, std::vector<FrameState>& states,
                                               double chi_c, bool in_sequence,
                                               const std::vector<int>& influence_of) const {
  const FrameWeights w = At(chi_c);
  std::vector<FrameInfluence> influence;
  auto next = influence_of.begin();
  for (std::size_t i = 0; i < data.size(); ++i) {
    const FrameState* previous = in_sequence && i > 0 ? &states[i - 1] : nullptr;
    const bool wanted = next != influence_of.end() && *next == static_cast<int>(i);
    PilotSolve pilot = SolvePilotFrame(grid, data[i], w, states[i], previous, fit_base_angle, limits, wanted);
    states[i] = std::move(pilot.solve.state);
    if (!wanted) continue;
    influence.push_back(InfluenceOf(data[i], pilot));
    ++next;
  }
  return influence;
}

CrossValidation CenterlineFit::CrossValidate(const std::vector<FrameData>& data, const std::vector<FrameState>& starts,
                                             std::vector<FrameState>& states, double chi_c) const {
  const FrameWeights w = At(chi_c);
  std::vector<FrameInfluence> influence;
  for (std::size_t i = 0; i < data.size(); ++i) {
    PilotSolve pilot = SolvePilotFrame(grid, data[i], w, states[i], &starts[i], fit_base_angle, limits, true);
    states[i] = std::move(pilot.solve.state);
    influence.push_back(InfluenceOf(data[i], pilot));
  }
  const CrossValidation cv = CrossValidationOf(influence);
  log::Debug("reconstruction: chi_c {:.4g} N/m: GCV {:.5g}, {:.1f} degrees of freedom for {} centerline points", chi_c,
             cv.score, cv.hat_trace, cv.points);
  return cv;
}

namespace {

// The weights tried, by log10(chi_c), with their degrees of freedom and
// GCV's estimate of the noise variance, sum psi / (n - tr H).
struct Tried {
  double log10_chi_c = 0.0;
  double hat_trace = 0.0;
  double variance_m2 = 0.0;
};

// A field of the weights tried at x, linear in log10(chi_c) between the
// weights around it (held beyond them); `tried` ascending.
double TriedAt(const std::vector<Tried>& tried, double x, double Tried::*field) {
  if (x <= tried.front().log10_chi_c) return tried.front().*field;
  for (std::size_t i = 1; i < tried.size(); ++i) {
    if (x <= tried[i].log10_chi_c) {
      const Tried &a = tried[i - 1], &b = tried[i];
      return a.*field + (b.*field - a.*field) * (x - a.log10_chi_c) / (b.log10_chi_c - a.log10_chi_c);
    }
  }
  return tried.back().*field;
}

}  // namespace

CenterlineWeight ChooseCenterlineWeight(const CenterlineFit& fit, const std::vector<FrameData>& data,
                                        std::vector<FrameState>& states, double min_residual_dof_fraction,
                                        double level) {
  const std::vector<FrameState> starts = states;
  const double reference = std::log10(fit.grid.mean_bending_stiffness_n_m2 / std::pow(fit.grid.length_m, 3));
  const double low = reference - 2, high = reference + 12;
  std::vector<Tried> tried;
  double points = 0.0;
  const auto evaluate = [&](double log10_chi_c) {
    const CrossValidation cv = fit.CrossValidate(data, starts, states, std::pow(10.0, log10_chi_c));
    const auto at = std::lower_bound(tried.begin(), tried.end(), log10_chi_c,
                                     [](const Tried& t, double x) { return t.log10_chi_c < x; });
    tried.insert(at, Tried{log10_chi_c, cv.hat_trace, cv.ResidualDof() > 0 ? cv.squares_m2 / cv.ResidualDof() : 0.0});
    points = cv.points;
    return cv;
  };
  CenterlineWeight chosen;
  const double gcv_minimum =
      MinimizeInLog10([&](double x) { return evaluate(x).score; }, reference + 5, 0.5, low, high);
  chosen.gcv_chi_c_n_per_m = chosen.chi_c_n_per_m = std::pow(10.0, gcv_minimum);
  const double hat_trace = TriedAt(tried, gcv_minimum, &Tried::hat_trace);
  chosen.gcv_noise_m = std::sqrt(TriedAt(tried, gcv_minimum, &Tried::variance_m2));
  chosen.gcv_residual_dof = points - hat_trace;
  // Tested with at least the residual degrees of freedom the floor leaves:
  // a fit that interpolates leaves too few to tell any noise level from
  // another, and it is then held to the floor unless even the floor's
  // number makes its noise estimate no less than sigma_c.
  const double residual_dof = std::max({1.0, chosen.gcv_residual_dof, min_residual_dof_fraction * points});
  chosen.noise_threshold = ChiSquareQuantile(level, residual_dof) / residual_dof;
  chosen.floor_applies = std::pow(chosen.gcv_noise_m / fit.sigma_c_m, 2) < chosen.noise_threshold;
  log::Debug(
      "reconstruction: GCV's minimum at chi_c {:.4g} N/m: {:.1f} degrees of freedom for {} centerline points, noise "
      "estimate {:.3g} sigma_c (squared, against {:.3g}): floor on n - tr H {}",
      chosen.gcv_chi_c_n_per_m, hat_trace, points, chosen.gcv_noise_m / fit.sigma_c_m, chosen.noise_threshold,
      chosen.floor_applies ? "applies" : "does not apply");
  const double most_dof = (1.0 - min_residual_dof_fraction) * points;  // the most tr H may reach.
  if (!chosen.floor_applies || !(hat_trace > most_dof)) return chosen;
  // Above the floor: tr H rises with chi_c, so the weight where it meets
  // the floor lies below the minimum. Bracket it between weights tried
  // (stepping down where none is below), then regula falsi in log10(chi_c)
  // until tr H is within 1 % of n of the most it may reach.
  while (tried.front().hat_trace > most_dof && tried.front().log10_chi_c > low) {
    evaluate(std::max(low, tried.front().log10_chi_c - 0.5));
  }
  double x = tried.front().log10_chi_c;
  for (int iteration = 0; iteration < 4; ++iteration) {
    const auto above = std::find_if(tried.begin(), tried.end(), [&](const Tried& t) { return t.hat_trace > most_dof; });
    if (above == tried.begin() || above == tried.end()) break;
    const Tried &a = *(above - 1), &b = *above;
    x = a.log10_chi_c + (most_dof - a.hat_trace) * (b.log10_chi_c - a.log10_chi_c) / (b.hat_trace - a.hat_trace);
    if (std::abs(a.hat_trace - most_dof) <= 0.01 * points) {
      x = a.log10_chi_c;
      break;
    }
    if (std::abs(evaluate(x).hat_trace - most_dof) <= 0.01 * points) break;
  }
  chosen.chi_c_n_per_m = std::pow(10.0, std::min(x, gcv_minimum));
  chosen.floor_bound = true;
  return chosen;
}

BaseTurnTest TestBaseTurn(const CrossValidation& free, const CrossValidation& held, double level) {
  BaseTurnTest test;
  test.dof = std::max(1.0, free.hat_trace - held.hat_trace);
  test.threshold = ChiSquareQuantile(1.0 - level, test.dof);
  const double variance = free.ResidualDof() > 0 ? free.squares_m2 / free.ResidualDof() : 0.0;
  test.statistic = variance > 0 ? (held.squares_m2 - free.squares_m2) / variance : 0.0;
  test.turns = test.statistic > test.threshold;
  return test;
}

double ChiSquareQuantile(double p, double dof) {
  // The standard normal quantile z, by bisection on the CDF.
  double lo = -10.0, hi = 10.0;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
  }
  const double z = 0.5 * (lo + hi);
  const double a = 2.0 / (9.0 * dof);
  return dof * std::pow(std::max(0.0, 1.0 - a + z * std::sqrt(a)), 3);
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
