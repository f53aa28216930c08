#include "reconstruction/reconstruction.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "core/error.h"
#include "core/log/logging.h"
#include "core/statistics.h"
#include "reconstruction/bridging.h"
#include "reconstruction/smoother.h"
#include "reconstruction/temporal.h"
#include "reconstruction/weights.h"

namespace octoarm::reconstruction {
namespace {

// What the steps share: the track relative to each frame's base, the
// options, the rod and each usable frame's centerline data.
struct Problem {
  CenterlineTrack track;                // each frame's points and marks relative to base_m.
  std::vector<Eigen::Vector2d> base_m;  // per input frame: the tracked centerline's first point (lab).
  const ReconstructionOptions& options;
  RodGrid grid;
  std::optional<double> base_angle_rad;  // unset: fitted per frame.
  std::vector<int> usable;               // frames ok with a tracked centerline.
  std::vector<FrameData> data;           // per input frame, without marks.

  // The tracked centerline's own angles, with the given base angle.
  FrameState InitialState(int f) const {
    FrameState state = StateFromPolyline(grid, track.frames[f].centerline_m);
    if (base_angle_rad) state.base_angle_rad = *base_angle_rad;
    return state;
  }
  std::vector<FrameState> InitialStates(const std::vector<int>& frames) const {
    std::vector<FrameState> states;
    for (int f : frames) states.push_back(InitialState(f));
    return states;
  }
  std::vector<FrameData> DataOf(const std::vector<int>& frames) const {
    std::vector<FrameData> subset;
    for (int f : frames) subset.push_back(data[f]);
    return subset;
  }
};

bool Usable(const TrackedFrame& frame) { return frame.ok && frame.centerline_m.size() >= 3; }

// The tracker measures the base in every frame (the centerline starts
// there), so a base that moves is followed. The measured points are
// smoothed over the frames first, by GCV on the two coordinate series (a
// tracked base is one point's worth of noise, and a base that stays put is
// best held nearly constant; unusable frames are interpolated). Each
// frame's data are then moved to its base: the rod is fitted there and
// placed back in the lab frame on output.
std::vector<Eigen::Vector2d> MoveToBase(CenterlineTrack& track) {
  const std::size_t frames = track.frames.size();
  std::vector<std::vector<double>> series(2, std::vector<double>(frames, 0.0));
  std::vector<double> w(frames, 0.0);
  for (std::size_t f = 0; f < frames; ++f) {
    if (!Usable(track.frames[f])) continue;
    w[f] = 1.0;
    for (int axis = 0; axis < 2; ++axis) series[axis][f] = track.frames[f].centerline_m.front()[axis];
  }
  const double lambda = ChooseSmoothingByGcv(series, w);
  for (auto& coordinate : series) coordinate = WhittakerSmooth(coordinate, w, lambda);
  std::vector<Eigen::Vector2d> base(frames, Eigen::Vector2d::Zero());
  for (std::size_t f = 0; f < frames; ++f) {
    base[f] = Eigen::Vector2d(series[0][f], series[1][f]);
    TrackedFrame& frame = track.frames[f];
    for (Eigen::Vector2d& p : frame.centerline_m) p -= base[f];
    for (FrameMark& mark : frame.marks) mark.position_m -= base[f];
  }
  return base;
}

Problem MakeProblem(const CenterlineTrack& track, const RodParameters& rod, std::optional<double> base_angle_rad,
                    const ReconstructionOptions& options) {
  Problem problem{track, {}, options, RodGrid::Make(rod, options.elements), base_angle_rad, {}, {}};
  problem.base_m = MoveToBase(problem.track);
  problem.data.resize(track.frames.size());
  for (std::size_t f = 0; f < track.frames.size(); ++f) {
    if (!Usable(track.frames[f])) continue;
    problem.usable.push_back(static_cast<int>(f));
    problem.data[f] = CenterlineData(problem.track.frames[f], options.max_centerline_points);
  }
  return problem;
}

// Frames spread evenly over `usable`.
std::vector<int> Spread(const std::vector<int>& usable, int count) {
  std::vector<int> chosen;
  const int n = static_cast<int>(usable.size());
  if (n <= count) return usable;
  for (int i = 0; i < count; ++i) chosen.push_back(usable[static_cast<std::size_t>((i + 0.5) * n / count)]);
  return chosen;
}

// The frames chi_c is chosen on: a few, spread over the whole video, for
// one scalar.
std::vector<int> WeightPilot(const Problem& p) { return Spread(p.usable, std::min(p.options.pilot_frames, 4)); }

// The solver's weights, with loss scales from the noise levels; the marks'
// loss scale is never below the centerline's.
FrameWeights MakeFrameWeights(const ReconstructionOptions& options, double chi_c, double chi_r, double chi_u,
                              double sigma_c, double sigma_m) {
  FrameWeights w;
  w.chi_c_n_per_m = chi_c;
  w.chi_r_n_per_m = chi_r;
  w.chi_u_n_m4 = chi_u;
  w.free_tip = options.free_tip;
  w.centerline_loss = options.centerline_loss;
  w.mark_loss = options.mark_loss;
  w.centerline_loss_m = options.centerline_loss_scale_sigma * sigma_c;
  w.mark_loss_m = options.mark_loss_scale_sigma * std::max(sigma_m, sigma_c);
  return w;
}

// The user's weight when given, else `from_data()`; `source` says which.
template <typename FromData>
double UserOrData(std::optional<double> user, WeightSource& source, FromData from_data) {
  source = user ? WeightSource::kUser : WeightSource::kData;
  return user ? *user : from_data();
}

// sigma_c, chi_u and chi_c (the discrepancy principle); the pilot frames
// fitted at the chosen chi_c and their discrepancy ratio. chi_u is tied to
// the elastic term by a length scale.
std::vector<FrameState> ChooseCenterlineWeights(const Problem& p, const std::vector<int>& pilot,
                                                ReconstructionSummary& summary) {
  const ReconstructionOptions& options = p.options;
  const double sigma_c = EstimateCenterlineNoise(p.track, pilot, options.min_centerline_noise_px, p.grid.length_m);
  summary.centerline_noise_m = sigma_c;
  const double chi_u = UserOrData(options.chi_u_n_m4, summary.chi_u_source, [&] {
    const double length = options.smoothness_length_fraction * p.grid.length_m;
    return p.grid.mean_bending_stiffness_n_m2 * length * length;
  });
  summary.chi_u_n_m4 = chi_u;
  // Each Fit sets chi_c; the marks stay out (chi_r 0).
  const CenterlineFit fit{p.grid, MakeFrameWeights(options, 0.0, 0.0, chi_u, sigma_c, sigma_c), !p.base_angle_rad,
                          options.solver, sigma_c};
  const double chi_c = UserOrData(options.chi_c_n_per_m, summary.chi_c_source, [&] {
    const std::vector<int> weight_pilot = WeightPilot(p);
    std::vector<FrameState> states = p.InitialStates(weight_pilot);
    return ChooseCenterlineWeight(fit, p.DataOf(weight_pilot), states);
  });
  summary.chi_c_n_per_m = chi_c;
  std::vector<FrameState> pilot_states = p.InitialStates(pilot);
  summary.discrepancy_ratio = fit.Fit(p.DataOf(pilot), pilot_states, chi_c, true);
  return pilot_states;
}

// The marker arc lengths (given, or estimated on the pilot fits), sigma_m
// and chi_r: chi_r is tied to chi_c by the noise ratio of marks to
// centerline (both are position data, weighted by their inverse variances).
std::vector<std::optional<double>> ChooseMarkWeight(const Problem& p, const std::vector<double>& given_arclengths_m,
                                                    const std::vector<int>& pilot,
                                                    const std::vector<FrameState>& pilot_states,
                                                    ReconstructionSummary& summary) {
  std::vector<std::optional<double>> arclengths(given_arclengths_m.begin(), given_arclengths_m.end());
  int marker_count = static_cast<int>(arclengths.size());
  for (const TrackedFrame& frame : p.track.frames) {
    for (const FrameMark& mark : frame.marks) marker_count = std::max(marker_count, mark.marker + 1);
  }
  summary.marker_arclength_samples.assign(marker_count, 0);
  if (arclengths.empty() && marker_count > 0) {
    MarkerArclengths estimate = EstimateMarkerArclengths(p.grid, p.track, pilot, pilot_states, marker_count);
    summary.marker_arclengths_estimated = true;
    summary.marker_arclength_samples = std::move(estimate.samples);
    arclengths = std::move(estimate.arclengths_m);
  }
  summary.marker_arclengths_m = arclengths;

  const double sigma_c = summary.centerline_noise_m.value();
  const double sigma_m = MarkNoise(p.grid, p.track, pilot, pilot_states, arclengths, sigma_c);
  summary.mark_noise_m = sigma_m;
  summary.chi_r_n_per_m = UserOrData(p.options.chi_r_n_per_m, summary.chi_r_source, [&] {
    return summary.chi_c_n_per_m.value() * (sigma_c * sigma_c) / (sigma_m * sigma_m);
  });
  return arclengths;
}

// All weights, from the data where the options leave them unset; returns
// the marker arc lengths the fits use. Two pilot sets, both spread over the
// whole video: a few frames for chi_c, more for the marker arc lengths and
// the mark noise.
std::vector<std::optional<double>> ChooseWeights(const Problem& p, const std::vector<double>& given_arclengths_m,
                                                 ReconstructionSummary& summary) {
  const ReconstructionOptions& options = p.options;
  const int pilot_count =
      given_arclengths_m.empty() ? std::max(options.pilot_frames, options.arclength_frames) : options.pilot_frames;
  const std::vector<int> pilot = Spread(p.usable, pilot_count);
  const std::vector<FrameState> pilot_states = ChooseCenterlineWeights(p, pilot, summary);
  std::vector<std::optional<double>> arclengths = ChooseMarkWeight(p, given_arclengths_m, pilot, pilot_states, summary);
  summary.weight_rule = fmt::format(
      "sigma_c by second differences of the tracked centerlines; chi_c by the discrepancy principle (robust RMS of "
      "centerline residuals = sigma_c on {} pilot frames; ratio {:.3f} on {} frames); chi_r = chi_c "
      "(sigma_c/sigma_m)^2 with sigma_m from pilot mark residuals; chi_u = mean(EI) ({} L)^2",
      WeightPilot(p).size(), summary.discrepancy_ratio.value(), pilot.size(), options.smoothness_length_fraction);
  return arclengths;
}

// One frame's solve in the summary: iterations, termination, the RMS
// distance of its tracked points to the fitted arm and the RMS mark
// residual (unset without marks).
void RecordFit(const RodGrid& grid, const TrackedFrame& frame, const FrameData& data, const FrameSolve& solve,
               std::size_t f, ReconstructionSummary& summary) {
  summary.iterations[f] = solve.iterations;
  summary.termination[f] = solve.termination;
  if (solve.termination == "NO_CONVERGENCE") ++summary.frames_unconverged;
  ++summary.frames_fitted;
  const RodShape shape(grid, solve.state.theta_rad);
  double sum = 0.0;
  int hint = -1;
  for (const Eigen::Vector2d& p : frame.centerline_m) sum += std::pow(shape.CenterlineResidual(p, &hint), 2);
  summary.fit_rms_m[f] = std::sqrt(sum / static_cast<double>(frame.centerline_m.size()));
  if (data.marks.empty()) return;
  double marks = 0.0;
  for (const MarkObservation& mark : data.marks) {
    marks += (shape.PositionAt(mark.arclength_m) - mark.position_m).squaredNorm();
  }
  summary.mark_rms_m[f] = std::sqrt(marks / static_cast<double>(data.marks.size()));
}

struct FrameFits {
  std::vector<FrameState> states;  // per input frame.
  std::vector<bool> fitted;        // per input frame.
};

// Every usable frame fitted to its centerline and marks, in order, each
// started from the previous fit (warm start) or from its own centerline.
FrameFits FitFrames(const Problem& p, const std::vector<std::optional<double>>& arclengths_m,
                    const FrameWeights& weights, ReconstructionSummary& summary) {
  const std::size_t frames = p.track.frames.size();
  FrameFits fits{std::vector<FrameState>(frames), std::vector<bool>(frames, false)};
  const FrameState* previous = nullptr;
  for (int f : p.usable) {
    const TrackedFrame& frame = p.track.frames[f];
    FrameData data = p.data[f];
    data.marks = MarkObservations(frame, arclengths_m);
    FrameState start = p.options.warm_start && previous != nullptr ? *previous : p.InitialState(f);
    if (p.base_angle_rad) start.base_angle_rad = *p.base_angle_rad;
    const FrameSolve solve = SolveFrame(p.grid, data, weights, start, !p.base_angle_rad, p.options.solver);
    fits.states[f] = solve.state;
    fits.states[f].base_m = p.base_m[f];
    fits.fitted[f] = true;
    previous = &fits.states[f];
    RecordFit(p.grid, frame, data, solve, f, summary);
  }
  return fits;
}

// The output frames (SelectOutputFrames) with the bridged ones' states
// interpolated; the summary marks and counts them.
OutputFrames BridgeFrames(const Problem& p, FrameFits& fits, ReconstructionSummary& summary) {
  const OutputFrames output = SelectOutputFrames(fits.fitted, p.options.bridge_invalid_frames);
  std::vector<double> t_s;
  for (const TrackedFrame& frame : p.track.frames) t_s.push_back(frame.t_s);
  BridgeStates(output, t_s, fits.states);
  for (std::size_t i = 0; i < output.frames.size(); ++i) {
    if (output.bridged[i]) summary.termination[output.frames[i]] = "bridged";
  }
  summary.frames_bridged = static_cast<int>(std::count(output.bridged.begin(), output.bridged.end(), true));
  summary.frames_skipped = static_cast<int>(p.track.frames.size()) - summary.frames_fitted - summary.frames_bridged;
  return output;
}

// The angle series over the output frames: base angle (index 0), then the
// element angles.
std::vector<std::vector<double>> AngleSeries(const std::vector<FrameState>& states, const std::vector<int>& frames,
                                             int elements) {
  std::vector<std::vector<double>> series(elements + 1, std::vector<double>(frames.size()));
  for (int k = -1; k < elements; ++k) {
    for (std::size_t i = 0; i < frames.size(); ++i) {
      series[k + 1][i] = k < 0 ? states[frames[i]].base_angle_rad : states[frames[i]].theta_rad[k];
    }
  }
  return series;
}

// Temporal smoothing of the output frames' angles: the time constant given,
// or chosen by GCV over all angle series jointly (one lambda for all).
// Bridged frames weigh 0. Sets the summary's time constant and source.
void SmoothOverTime(const Problem& p, const OutputFrames& output, std::vector<FrameState>& states,
                    ReconstructionSummary& summary) {
  const std::optional<double> given = p.options.temporal_smoothing_s;
  summary.temporal_smoothing_source = given ? WeightSource::kUser : WeightSource::kData;
  const std::vector<int>& frames = output.frames;
  if (frames.size() <= 2) return;
  std::vector<double> steps;
  for (std::size_t i = 1; i < frames.size(); ++i) {
    steps.push_back(p.track.frames[frames[i]].t_s - p.track.frames[frames[i - 1]].t_s);
  }
  const double dt = Median(steps);
  std::vector<double> w(frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) w[i] = output.bridged[i] ? 0.0 : 1.0;
  const std::vector<std::vector<double>> series = AngleSeries(states, frames, p.grid.elements);
  double lambda = 0.0;
  if (given) {
    lambda = dt > 0 ? std::pow(*given / dt, 2) : 0.0;
  } else if (dt > 0) {
    lambda = ChooseSmoothingByGcv(series, w);
  }
  summary.temporal_smoothing_s = std::sqrt(lambda) * dt;
  if (!(lambda > 0)) return;
  for (int k = -1; k < p.grid.elements; ++k) {
    const std::vector<double> z = WhittakerSmooth(series[k + 1], w, lambda);
    for (std::size_t i = 0; i < frames.size(); ++i) {
      (k < 0 ? states[frames[i]].base_angle_rad : states[frames[i]].theta_rad[k]) = z[i];
    }
  }
}

ArmFrame ToArmFrame(const RodGrid& grid, const FrameState& state, double t_s, bool free_tip) {
  const int n = grid.elements;
  const double h = grid.element_length_m;
  ArmFrame frame;
  frame.t_s = t_s;
  NodePositions(grid, state, frame.x_m, frame.y_m);
  for (int k = 0; k <= n; ++k) {
    frame.x_m[k] += state.base_m.x();
    frame.y_m[k] += state.base_m.y();
  }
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

// The output frames as the arm, and its bend track (a frame rate too low
// for the bend filter is reported in the summary, not thrown).
void WriteOutput(const Problem& p, const OutputFrames& output, const std::vector<FrameState>& states,
                 ReconstructionResult& result) {
  const RodGrid& grid = p.grid;
  result.arm.s_m.resize(grid.elements + 1);
  for (int k = 0; k <= grid.elements; ++k) result.arm.s_m[k] = k * grid.element_length_m;
  for (std::size_t i = 0; i < output.frames.size(); ++i) {
    const int f = output.frames[i];
    result.arm.frames.push_back(ToArmFrame(grid, states[f], p.track.frames[f].t_s, p.options.free_tip));
    result.frame_index.push_back(p.track.frames[f].index);
    result.bridged.push_back(output.bridged[i]);
    result.fit_rms_m.push_back(result.summary.fit_rms_m[f]);
  }
  if (result.arm.frames.size() < 2) {
    result.bend.reason = "fewer than two frames were reconstructed";
    return;
  }
  result.bend = TrackBend(result.arm, p.options.bend);
}

const char* SourceName(WeightSource source) { return source == WeightSource::kUser ? "user" : "data"; }

}  // namespace

void ReconstructionOptions::Check(const OptionsCheck& check) const {
  check.Within("elements", elements, 4, 10000);  // a scenario's rod.elements allow as many.
  // Named as the command line and reconstruction.json name them.
  if (chi_r_n_per_m) check.NonNegative("chi_r", *chi_r_n_per_m);
  if (chi_c_n_per_m) check.Positive("chi_c", *chi_c_n_per_m);
  if (chi_u_n_m4) check.NonNegative("chi_u", *chi_u_n_m4);
  check.NonNegative("smoothness_length_fraction", smoothness_length_fraction)
      .Positive("mark_loss_scale_sigma", mark_loss_scale_sigma)
      .Positive("centerline_loss_scale_sigma", centerline_loss_scale_sigma)
      .AtLeast("max_centerline_points", max_centerline_points, 3)
      .NonNegative("min_centerline_noise_px", min_centerline_noise_px)
      .AtLeast("pilot_frames", pilot_frames, 1)
      .AtLeast("arclength_frames", arclength_frames, 1);
  if (temporal_smoothing_s) check.NonNegative("temporal_smoothing", *temporal_smoothing_s);
  check.Member("solver")
      .AtLeast("max_iterations", solver.max_iterations, 1)
      .Positive("function_tolerance", solver.function_tolerance);
}

std::string ReconstructionSummary::BriefReport() const {
  if (!message.empty()) return "reconstruction: " + message;
  // Three significant digits, scaled; "none" for a value not chosen.
  auto figure = [](std::optional<double> value, double scale = 1.0) {
    return value ? fmt::format("{:.3g}", scale * *value) : std::string("none");
  };
  return fmt::format(
      "reconstruction: {} fitted, {} bridged, {} skipped, {} unconverged; chi_c {} N/m ({}), chi_r {} N/m ({}), "
      "chi_u {} N m^4 ({}); noise centerline {} mm, marks {} mm; marker arc lengths {}; temporal smoothing "
      "{:.3g} s ({}); {:.3f} s ({:.3f} s choosing weights)",
      frames_fitted, frames_bridged, frames_skipped, frames_unconverged, figure(chi_c_n_per_m),
      SourceName(chi_c_source), figure(chi_r_n_per_m), SourceName(chi_r_source), figure(chi_u_n_m4),
      SourceName(chi_u_source), figure(centerline_noise_m, 1e3), figure(mark_noise_m, 1e3),
      marker_arclengths_estimated ? "estimated" : "given", temporal_smoothing_s, SourceName(temporal_smoothing_source),
      wall_seconds, pilot_seconds);
}

ReconstructionResult Reconstruct(const CenterlineTrack& track, const RodParameters& rod,
                                 const std::vector<double>& marker_arclengths_m, std::optional<double> base_angle_rad,
                                 const ReconstructionOptions& options) {
  options.Check();
  const OptionsCheck inputs("reconstruction");
  inputs.Positive("rod.length_m", rod.length_m);
  for (std::size_t id = 0; id < marker_arclengths_m.size(); ++id) {
    inputs.Within(fmt::format("marker_arclengths_m[{}]", id), marker_arclengths_m[id], 0.0, rod.length_m);
  }
  const auto started = std::chrono::steady_clock::now();
  auto seconds_since_start = [started] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  };

  ReconstructionResult result;
  ReconstructionSummary& summary = result.summary;
  const std::size_t frames = track.frames.size();
  summary.fit_rms_m.assign(frames, std::nullopt);
  summary.mark_rms_m.assign(frames, std::nullopt);
  summary.iterations.assign(frames, 0);
  summary.termination.assign(frames, "skipped");
  const Problem problem = MakeProblem(track, rod, base_angle_rad, options);
  if (problem.usable.empty()) {
    summary.message = "no usable frame (ok with a tracked centerline)";
    summary.frames_skipped = static_cast<int>(frames);
    summary.wall_seconds = seconds_since_start();
    return result;
  }

  const std::vector<std::optional<double>> arclengths = ChooseWeights(problem, marker_arclengths_m, summary);
  summary.pilot_seconds = seconds_since_start();
  const FrameWeights weights =
      MakeFrameWeights(options, summary.chi_c_n_per_m.value(), summary.chi_r_n_per_m.value(),
                       summary.chi_u_n_m4.value(), summary.centerline_noise_m.value(), summary.mark_noise_m.value());
  FrameFits fits = FitFrames(problem, arclengths, weights, summary);

  const OutputFrames output = BridgeFrames(problem, fits, summary);

  SmoothOverTime(problem, output, fits.states, summary);
  summary.weight_rule += fmt::format(
      "; temporal smoothing {:.4g} s ({})", summary.temporal_smoothing_s,
      summary.temporal_smoothing_source == WeightSource::kUser
          ? "user"
          : "GCV of a first-difference Whittaker smoother over all element angles, tau from dt/10 to 10 dt, "
            "0 when the minimum is at dt/10");
  WriteOutput(problem, output, fits.states, result);
  summary.wall_seconds = seconds_since_start();
  log::Info("{}", summary.BriefReport());
  return result;
}

}  // namespace octoarm::reconstruction
