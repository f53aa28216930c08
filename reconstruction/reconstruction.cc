#include "reconstruction/reconstruction.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "core/error.h"
#include "core/logging.h"
#include "core/statistics.h"
#include "reconstruction/smoother.h"

namespace octoarm::reconstruction {
namespace {

bool Usable(const TrackedFrame& frame) { return frame.ok && frame.centerline_m.size() >= 3; }

// Tracked points averaged in runs of consecutive points, at most `max_points` runs.
FrameData CenterlineData(const TrackedFrame& frame, int max_points) {
  FrameData data;
  const int m = static_cast<int>(frame.centerline_m.size());
  const int run = std::max(1, (m + max_points - 1) / max_points);
  for (int start = 0; start < m; start += run) {
    const int end = std::min(m, start + run);
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (int j = start; j < end; ++j) sum += frame.centerline_m[j];
    data.points_m.push_back(sum / (end - start));
    data.point_counts.push_back(end - start);
  }
  return data;
}

void AddMarks(const TrackedFrame& frame, const std::vector<std::optional<double>>& arclengths_m, FrameData& data) {
  data.marks.clear();
  for (const FrameMark& mark : frame.marks) {
    if (mark.marker < 0 || mark.marker >= static_cast<int>(arclengths_m.size())) continue;
    const std::optional<double> s = arclengths_m[mark.marker];
    if (!s) continue;
    data.marks.push_back({mark.marker, mark.position_m, *s});
  }
}

// Metres per pixel from the two copies of the centerline (0 when unknown).
double MetersPerPixel(const CenterlineTrack& track) {
  std::vector<double> ratios;
  for (const TrackedFrame& frame : track.frames) {
    if (frame.centerline_px.size() != frame.centerline_m.size()) continue;
    for (std::size_t j = 1; j < frame.centerline_m.size(); ++j) {
      const double px = (frame.centerline_px[j] - frame.centerline_px[j - 1]).norm();
      if (px > 0) ratios.push_back((frame.centerline_m[j] - frame.centerline_m[j - 1]).norm() / px);
    }
    if (ratios.size() > 1000) break;
  }
  return ratios.empty() ? 0.0 : Median(ratios);
}

// Difference-based noise estimate (Gasser, Sroka and Jennen-Steinmetz
// 1986): the second difference of a smooth curve sampled densely is almost
// zero along the normal, that of white noise has variance 6 sigma^2. MAD
// instead of RMS so outlying points do not count.
double CenterlineNoise(const CenterlineTrack& track, const std::vector<int>& frames) {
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

// Frames spread evenly over `usable`.
std::vector<int> Spread(const std::vector<int>& usable, int count) {
  std::vector<int> chosen;
  const int n = static_cast<int>(usable.size());
  if (n <= count) return usable;
  for (int i = 0; i < count; ++i) chosen.push_back(usable[static_cast<std::size_t>((i + 0.5) * n / count)]);
  return chosen;
}

// Robust RMS of the normalised centerline residuals over `states`: 1 when
// the fit leaves exactly the noise (the discrepancy principle).
double DiscrepancyRatio(const RodGrid& grid, const std::vector<FrameData>& data, const std::vector<FrameState>& states,
                        double sigma_c_m) {
  std::vector<double> z;
  for (std::size_t i = 0; i < data.size(); ++i) {
    for (std::size_t j = 0; j < data[i].points_m.size(); ++j) {
      const double r = CenterlineResidual(grid, states[i], data[i].points_m[j]);
      z.push_back(std::abs(r) * std::sqrt(static_cast<double>(data[i].point_counts[j])) / sigma_c_m);
    }
  }
  return kMadToSigma * Median(z);
}

// Zero-phase first-difference Whittaker smoother: minimises
// sum w_t (z_t - y_t)^2 + lambda sum (z_{t+1} - z_t)^2 (tridiagonal solve).
std::vector<double> Whittaker(const std::vector<double>& y, const std::vector<double>& w, double lambda) {
  const std::size_t n = y.size();
  if (n < 2 || lambda <= 0) return y;
  std::vector<double> a(n, 0.0), b(n, 0.0), c(n, 0.0), r(n, 0.0);
  for (std::size_t t = 0; t < n; ++t) {
    b[t] = w[t] + lambda * ((t > 0) + (t + 1 < n));
    if (t > 0) a[t] = -lambda;
    if (t + 1 < n) c[t] = -lambda;
    r[t] = w[t] * y[t];
  }
  for (std::size_t t = 1; t < n; ++t) {
    const double m = a[t] / b[t - 1];
    b[t] -= m * c[t - 1];
    r[t] -= m * r[t - 1];
  }
  std::vector<double> z(n);
  z[n - 1] = r[n - 1] / b[n - 1];
  for (std::size_t t = n - 1; t-- > 0;) z[t] = (r[t] - c[t] * z[t + 1]) / b[t];
  return z;
}

ArmFrame ToArmFrame(const RodGrid& grid, const FrameState& state, double t_s, bool free_tip) {
  const int n = grid.elements;
  const double h = grid.element_length_m;
  ArmFrame frame;
  frame.t_s = t_s;
  NodePositions(grid, state, frame.x_m, frame.y_m);
  frame.theta_rad.assign(n + 1, 0.0);
  frame.kappa_per_m.assign(n + 1, 0.0);
  frame.theta_rad[0] = state.base_angle_rad;
  for (int k = 1; k < n; ++k) frame.theta_rad[k] = 0.5 * (state.theta_rad[k - 1] + state.theta_rad[k]);
  frame.theta_rad[n] = state.theta_rad[n - 1];
  // The same discrete curvatures as the elastic term; the tip node is 0 for
  // a moment-free tip, else repeats its neighbour.
  frame.kappa_per_m[0] = (state.theta_rad[0] - state.base_angle_rad) / (0.5 * h);
  for (int k = 1; k < n; ++k) frame.kappa_per_m[k] = (state.theta_rad[k] - state.theta_rad[k - 1]) / h;
  frame.kappa_per_m[n] = free_tip ? 0.0 : frame.kappa_per_m[n - 1];
  return frame;
}

const char* SourceName(WeightSource source) { return source == WeightSource::kUser ? "user" : "data"; }

}  // namespace

void ReconstructionOptions::Check(const OptionsCheck& check) const {
  check.AtLeast("elements", elements, 4);
  if (chi_r_n_per_m) check.NonNegative("chi_r_n_per_m", *chi_r_n_per_m);
  if (chi_c_n_per_m) check.Positive("chi_c_n_per_m", *chi_c_n_per_m);
  if (chi_u_n_m4) check.NonNegative("chi_u_n_m4", *chi_u_n_m4);
  check.NonNegative("smoothness_length_fraction", smoothness_length_fraction)
      .Positive("mark_loss_scale_sigma", mark_loss_scale_sigma)
      .Positive("centerline_loss_scale_sigma", centerline_loss_scale_sigma)
      .AtLeast("max_centerline_points", max_centerline_points, 3)
      .NonNegative("min_centerline_noise_px", min_centerline_noise_px)
      .AtLeast("pilot_frames", pilot_frames, 1)
      .AtLeast("arclength_frames", arclength_frames, 1);
  if (temporal_smoothing_s) check.NonNegative("temporal_smoothing_s", *temporal_smoothing_s);
  check.Member("solver")
      .AtLeast("max_iterations", solver.max_iterations, 1)
      .Positive("function_tolerance", solver.function_tolerance);
}

std::string ReconstructionSummary::BriefReport() const {
  if (!message.empty()) return "reconstruction: " + message;
  return fmt::format(
      "reconstruction: {} fitted, {} bridged, {} skipped, {} unconverged; chi_c {:.3g} N/m ({}), chi_r {:.3g} N/m "
      "({}), chi_u {:.3g} N m^4 ({}); noise centerline {:.3g} mm, marks {:.3g} mm; marker arc lengths {}; "
      "temporal smoothing {:.3g} s ({}); {:.3f} s ({:.3f} s choosing weights)",
      frames_fitted, frames_bridged, frames_skipped, frames_unconverged, chi_c_n_per_m, SourceName(chi_c_source),
      chi_r_n_per_m, SourceName(chi_r_source), chi_u_n_m4, SourceName(chi_u_source), 1e3 * centerline_noise_m,
      1e3 * mark_noise_m, marker_arclengths_estimated ? "estimated" : "given", temporal_smoothing_s,
      SourceName(temporal_smoothing_source), wall_seconds, pilot_seconds);
}

ReconstructionResult Reconstruct(const CenterlineTrack& track, const RodParameters& rod,
                                 const std::vector<double>& marker_arclengths_m,
                                 std::optional<double> base_angle_rad, const ReconstructionOptions& options) {
  options.Check();
  const OptionsCheck inputs("reconstruction");
  inputs.Positive("rod.length_m", rod.length_m);
  for (std::size_t id = 0; id < marker_arclengths_m.size(); ++id) {
    inputs.Within(fmt::format("marker_arclengths_m[{}]", id), marker_arclengths_m[id], 0.0, rod.length_m);
  }
  const auto started = std::chrono::steady_clock::now();
  auto seconds_since = [](std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };

  ReconstructionResult result;
  ReconstructionSummary& summary = result.summary;
  const std::size_t frames = track.frames.size();
  summary.fit_rms_m.assign(frames, std::nullopt);
  summary.mark_rms_m.assign(frames, std::nullopt);
  summary.iterations.assign(frames, 0);
  summary.termination.assign(frames, "skipped");

  const RodGrid grid = RodGrid::Make(rod, options.elements);
  const bool fit_base = !base_angle_rad.has_value();
  std::vector<int> usable;
  for (std::size_t f = 0; f < frames; ++f) {
    if (Usable(track.frames[f])) usable.push_back(static_cast<int>(f));
  }
  if (usable.empty()) {
    summary.message = "no usable frame (ok with a tracked centerline)";
    summary.frames_skipped = static_cast<int>(frames);
    summary.wall_seconds = seconds_since(started);
    return result;
  }

  std::vector<FrameData> data(frames);
  for (int f : usable) data[f] = CenterlineData(track.frames[f], options.max_centerline_points);
  auto initial_state = [&](int f) {
    FrameState state = StateFromPolyline(grid, track.frames[f].centerline_m);
    if (base_angle_rad) state.base_angle_rad = *base_angle_rad;
    return state;
  };

  // --- Weights (issue item 3) ------------------------------------------
  // sigma_c from the tracked centerlines themselves; chi_c by the
  // discrepancy principle on pilot frames fitted to the centerline alone:
  // the largest regularisation whose residuals are no larger than the
  // noise. chi_u is tied to the elastic term by a length scale, and chi_r
  // to chi_c by the noise ratio of marks to centerline (both are position
  // data, weighted by their inverse variances).
  const bool estimate_arclengths = marker_arclengths_m.empty();
  const std::vector<int> pilot =
      Spread(usable, estimate_arclengths ? std::max(options.pilot_frames, options.arclength_frames) : options.pilot_frames);
  const double meters_per_pixel = MetersPerPixel(track);
  summary.centerline_noise_m =
      std::max(CenterlineNoise(track, pilot), options.min_centerline_noise_px * meters_per_pixel);
  if (!(summary.centerline_noise_m > 0)) summary.centerline_noise_m = 1e-4 * rod.length_m;
  const double sigma_c = summary.centerline_noise_m;

  if (options.chi_u_n_m4) {
    summary.chi_u_n_m4 = *options.chi_u_n_m4;
    summary.chi_u_source = WeightSource::kUser;
  } else {
    const double length = options.smoothness_length_fraction * rod.length_m;
    summary.chi_u_n_m4 = grid.mean_bending_stiffness_n_m2 * length * length;
  }

  auto weights_for = [&](double chi_c, double chi_r) {
    FrameWeights w;
    w.chi_c_n_per_m = chi_c;
    w.chi_r_n_per_m = chi_r;
    w.chi_u_n_m4 = summary.chi_u_n_m4;
    w.free_tip = options.free_tip;
    w.centerline_loss = options.centerline_loss;
    w.mark_loss = options.mark_loss;
    w.centerline_loss_m = options.centerline_loss_scale_sigma * sigma_c;
    w.mark_loss_m = options.mark_loss_scale_sigma * std::max(summary.mark_noise_m, sigma_c);
    return w;
  };
  // Two pilot sets, both spread over the whole video: a few frames for the
  // one scalar chi_c, more for the marker arc lengths and mark noise.
  const std::vector<int> weight_pilot = Spread(usable, std::min(options.pilot_frames, 4));
  auto fit_frames = [&](const std::vector<int>& which, std::vector<FrameState>& states, double chi_c) {
    const FrameWeights w = weights_for(chi_c, 0.0);
    std::vector<FrameData> subset;
    for (std::size_t i = 0; i < which.size(); ++i) {
      states[i] = SolveFrame(grid, data[which[i]], w, states[i], fit_base, options.solver).state;
      subset.push_back(data[which[i]]);
    }
    return DiscrepancyRatio(grid, subset, states, sigma_c);
  };
  std::vector<FrameState> weight_states, pilot_states;
  for (int f : weight_pilot) weight_states.push_back(initial_state(f));
  for (int f : pilot) pilot_states.push_back(initial_state(f));

  if (options.chi_c_n_per_m) {
    summary.chi_c_n_per_m = *options.chi_c_n_per_m;
    summary.chi_c_source = WeightSource::kUser;
  } else {
    // Bisection in log chi_c: the residual ratio falls as chi_c grows
    // (less regularisation). Bracket around the beam stiffness EI/L^3;
    // 7 halvings of 14 decades leave chi_c within 13 %.
    const double reference = grid.mean_bending_stiffness_n_m2 / std::pow(rod.length_m, 3);
    double lo = std::log10(reference) - 2, hi = std::log10(reference) + 12;
    for (int step = 0; step < 7; ++step) {
      const double mid = 0.5 * (lo + hi);
      (fit_frames(weight_pilot, weight_states, std::pow(10.0, mid)) > 1.0 ? lo : hi) = mid;
    }
    summary.chi_c_n_per_m = std::pow(10.0, 0.5 * (lo + hi));
  }
  summary.discrepancy_ratio = fit_frames(pilot, pilot_states, summary.chi_c_n_per_m);

  // --- Marker arc lengths (issue item 2) --------------------------------
  // Given, or the median over the arclength_frames of each mark's nearest arc
  // length on the centerline-only fit: measured along the inextensible
  // model, not along the tracked polyline, whose length pixel noise inflates.
  std::vector<std::optional<double>> arclengths(marker_arclengths_m.begin(), marker_arclengths_m.end());
  int marker_count = static_cast<int>(arclengths.size());
  for (const TrackedFrame& frame : track.frames) {
    for (const FrameMark& mark : frame.marks) marker_count = std::max(marker_count, mark.marker + 1);
  }
  summary.marker_arclength_samples.assign(marker_count, 0);
  if (arclengths.empty() && marker_count > 0) {
    summary.marker_arclengths_estimated = true;
    std::vector<std::vector<double>> samples(marker_count);
    for (std::size_t i = 0; i < pilot.size(); ++i) {
      for (const FrameMark& mark : track.frames[pilot[i]].marks) {
        if (mark.marker >= 0) samples[mark.marker].push_back(NearestArclength(grid, pilot_states[i], mark.position_m));
      }
    }
    arclengths.assign(marker_count, std::nullopt);
    for (int id = 0; id < marker_count; ++id) {
      summary.marker_arclength_samples[id] = static_cast<int>(samples[id].size());
      if (!samples[id].empty()) arclengths[id] = Median(samples[id]);
    }
  }
  summary.marker_arclengths_m = arclengths;

  // Mark noise from the pilot fits' mark residuals (per component, MAD).
  {
    std::vector<double> components;
    for (std::size_t i = 0; i < pilot.size(); ++i) {
      FrameData marks;
      AddMarks(track.frames[pilot[i]], arclengths, marks);
      for (const MarkObservation& mark : marks.marks) {
        const Eigen::Vector2d r = PositionAt(grid, pilot_states[i], mark.arclength_m) - mark.position_m;
        components.push_back(std::abs(r.x()));
        components.push_back(std::abs(r.y()));
      }
    }
    summary.mark_noise_m = components.empty() ? sigma_c : std::max(sigma_c, kMadToSigma * Median(components));
  }
  if (options.chi_r_n_per_m) {
    summary.chi_r_n_per_m = *options.chi_r_n_per_m;
    summary.chi_r_source = WeightSource::kUser;
  } else {
    summary.chi_r_n_per_m = summary.chi_c_n_per_m * (sigma_c * sigma_c) / (summary.mark_noise_m * summary.mark_noise_m);
  }
  summary.weight_rule = fmt::format(
      "sigma_c by second differences of the tracked centerlines; chi_c by the discrepancy principle (robust RMS of "
      "centerline residuals = sigma_c on {} pilot frames, ratio {:.3f}); chi_r = chi_c (sigma_c/sigma_m)^2 with "
      "sigma_m from pilot mark residuals; chi_u = mean(EI) ({} L)^2",
      weight_pilot.size(), summary.discrepancy_ratio, options.smoothness_length_fraction);
  summary.pilot_seconds = seconds_since(started);

  // --- Per-frame smoothing (item 1) -------------------------------------
  const FrameWeights weights = weights_for(summary.chi_c_n_per_m, summary.chi_r_n_per_m);
  std::vector<FrameState> states(frames);
  std::vector<char> fitted(frames, 0);
  bool have_previous = false;
  FrameState previous;
  for (int f : usable) {
    const TrackedFrame& frame = track.frames[f];
    AddMarks(frame, arclengths, data[f]);
    FrameState start = options.warm_start && have_previous ? previous : initial_state(f);
    if (base_angle_rad) start.base_angle_rad = *base_angle_rad;
    const FrameSolve solve = SolveFrame(grid, data[f], weights, start, fit_base, options.solver);
    states[f] = solve.state;
    fitted[f] = 1;
    previous = solve.state;
    have_previous = true;
    summary.iterations[f] = solve.iterations;
    summary.termination[f] = solve.termination;
    if (solve.termination == "NO_CONVERGENCE") ++summary.frames_unconverged;
    ++summary.frames_fitted;

    double sum = 0.0;
    for (const Eigen::Vector2d& p : frame.centerline_m) sum += std::pow(CenterlineResidual(grid, solve.state, p), 2);
    summary.fit_rms_m[f] = std::sqrt(sum / static_cast<double>(frame.centerline_m.size()));
    if (!data[f].marks.empty()) {
      double marks = 0.0;
      for (const MarkObservation& mark : data[f].marks) {
        marks += (PositionAt(grid, solve.state, mark.arclength_m) - mark.position_m).squaredNorm();
      }
      summary.mark_rms_m[f] = std::sqrt(marks / static_cast<double>(data[f].marks.size()));
    }
  }

  // --- Time (item 4): bridge, then optional temporal smoothing ----------
  std::vector<int> output;  // input frame indices in the output.
  for (std::size_t f = 0; f < frames; ++f) {
    if (fitted[f]) {
      output.push_back(static_cast<int>(f));
      continue;
    }
    if (!options.bridge_invalid_frames) continue;
    // Nearest fitted frames before and after; linear in time between them.
    int before = -1, after = -1;
    for (int g = static_cast<int>(f) - 1; g >= 0 && before < 0; --g) {
      if (fitted[g]) before = g;
    }
    for (std::size_t g = f + 1; g < frames && after < 0; ++g) {
      if (fitted[g]) after = static_cast<int>(g);
    }
    // Before the first or after the last fitted frame there is nothing to
    // interpolate: holding the nearest fit would show a moving arm standing
    // still (and a bend that waits, then jumps). Left out.
    if (before < 0 || after < 0) continue;
    const double t0 = track.frames[before].t_s, t1 = track.frames[after].t_s;
    const double a = t1 > t0 ? (track.frames[f].t_s - t0) / (t1 - t0) : 0.5;
    states[f] = states[before];
    states[f].base_angle_rad += a * (states[after].base_angle_rad - states[before].base_angle_rad);
    for (int k = 0; k < grid.elements; ++k) {
      states[f].theta_rad[k] += a * (states[after].theta_rad[k] - states[before].theta_rad[k]);
    }
    summary.termination[f] = "bridged";
    ++summary.frames_bridged;
    output.push_back(static_cast<int>(f));
  }
  summary.frames_skipped = static_cast<int>(frames) - summary.frames_fitted - summary.frames_bridged;

  // Temporal smoothing: the time constant given, or chosen by generalised
  // cross-validation over all angle series jointly (one lambda for all).
  summary.temporal_smoothing_source =
      options.temporal_smoothing_s ? WeightSource::kUser : WeightSource::kData;
  if (output.size() > 2) {
    std::vector<double> steps;
    for (std::size_t i = 1; i < output.size(); ++i) {
      steps.push_back(track.frames[output[i]].t_s - track.frames[output[i - 1]].t_s);
    }
    const double dt = Median(steps);
    std::vector<double> w(output.size());
    for (std::size_t i = 0; i < output.size(); ++i) w[i] = fitted[output[i]] ? 1.0 : 0.0;
    std::vector<std::vector<double>> series(grid.elements + 1, std::vector<double>(output.size()));
    for (int k = -1; k < grid.elements; ++k) {
      for (std::size_t i = 0; i < output.size(); ++i) {
        series[k + 1][i] = k < 0 ? states[output[i]].base_angle_rad : states[output[i]].theta_rad[k];
      }
    }
    double lambda = 0.0;
    if (options.temporal_smoothing_s) {
      lambda = dt > 0 ? std::pow(*options.temporal_smoothing_s / dt, 2) : 0.0;
    } else if (dt > 0) {
      // GCV(lambda) = n RSS / (n - tr H)^2. The hat matrix of the
      // first-difference smoother with unit weights is (I + lambda L)^-1,
      // L the path-graph Laplacian with eigenvalues 2 - 2 cos(pi j / n):
      // its trace is exact without forming H (bridged frames, weight 0,
      // are left out of n and RSS). Search: lambda = (tau / dt)^2 on a
      // log grid of tau from dt/10 to 10 dt.
      const int n = summary.frames_fitted;
      double best = std::numeric_limits<double>::infinity();
      int best_step = -1;
      for (int step = 0; step <= 40 && n > 2; ++step) {
        const double candidate = std::pow(10.0, -2.0 + 4.0 * step / 40.0);
        double trace = 0.0;
        for (int j = 0; j < n; ++j) trace += 1.0 / (1.0 + candidate * (2.0 - 2.0 * std::cos(std::numbers::pi * j / n)));
        double rss = 0.0;
        for (const std::vector<double>& y : series) {
          const std::vector<double> z = Whittaker(y, w, candidate);
          for (std::size_t i = 0; i < y.size(); ++i) rss += w[i] * (z[i] - y[i]) * (z[i] - y[i]);
        }
        const double gcv = n * rss / std::pow(n - trace, 2);
        if (gcv < best) {
          best = gcv;
          lambda = candidate;
          best_step = step;
        }
      }
      // The minimum at the grid's lower edge: the data ask for no smoothing.
      if (best_step == 0) lambda = 0.0;
    }
    summary.temporal_smoothing_s = std::sqrt(lambda) * dt;
    if (lambda > 0) {
      for (int k = -1; k < grid.elements; ++k) {
        const std::vector<double> z = Whittaker(series[k + 1], w, lambda);
        for (std::size_t i = 0; i < output.size(); ++i) {
          (k < 0 ? states[output[i]].base_angle_rad : states[output[i]].theta_rad[k]) = z[i];
        }
      }
    }
  }
  summary.weight_rule += fmt::format(
      "; temporal smoothing {:.4g} s ({})", summary.temporal_smoothing_s,
      summary.temporal_smoothing_source == WeightSource::kUser
          ? "user"
          : "GCV of a first-difference Whittaker smoother over all element angles, tau from dt/10 to 10 dt, "
            "0 when the minimum is at dt/10");

  // --- Output (and item 5: the shared bend tracker) ---------------------
  result.arm.s_m.resize(grid.elements + 1);
  for (int k = 0; k <= grid.elements; ++k) result.arm.s_m[k] = k * grid.element_length_m;
  for (int f : output) {
    result.arm.frames.push_back(ToArmFrame(grid, states[f], track.frames[f].t_s, options.free_tip));
    result.frame_index.push_back(track.frames[f].index);
    result.bridged.push_back(!fitted[f]);
    result.fit_rms_m.push_back(summary.fit_rms_m[f]);
  }
  if (result.arm.frames.size() >= 2) {
    try {
      result.bend = TrackBend(result.arm, options.bend);
    } catch (const std::invalid_argument& e) {
      summary.bend_message = e.what();  // e.g. a frame rate too low for the filter.
    }
  }
  summary.wall_seconds = seconds_since(started);
  log::Info("{}", summary.BriefReport());
  return result;
}

}  // namespace octoarm::reconstruction
