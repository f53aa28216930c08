#include "reconstruction/reconstruction.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <random>
#include <stdexcept>

#include "core/error.h"
#include "core/log/logging.h"
#include "core/polyline.h"
#include "core/random.h"
#include "core/statistics.h"
#include "reconstruction/bridging.h"
#include "reconstruction/frame_terms.h"
#include "reconstruction/smoother.h"
#include "reconstruction/temporal.h"
#include "reconstruction/weights.h"

namespace octoarm::reconstruction {
namespace {

bool Usable(const TrackedFrame& frame) { return frame.ok && frame.centerline_m.size() >= 3; }

// `frame` with its points and marks relative to `base`, in `relative`
// (whose storage is reused from frame to frame).
void MoveToBase(const TrackedFrame& frame, const Eigen::Vector2d& base, TrackedFrame& relative) {
  relative = frame;
  for (Eigen::Vector2d& p : relative.centerline_m) p -= base;
  for (FrameMark& mark : relative.marks) mark.position_m -= base;
}

// What the steps share: the frames (the fit reads them again), the
// options, the rod, a few numbers per frame, and the pilot frames the
// weights are chosen on, in memory.
struct Problem {
  Problem(const FrameSequence<TrackedFrame>& frames, const ReconstructionOptions& options, RodGrid grid,
          std::optional<double> base_angle_rad)
      : frames(frames), options(options), grid(std::move(grid)), base_angle_rad(base_angle_rad) {}

  const FrameSequence<TrackedFrame>& frames;
  const ReconstructionOptions& options;
  RodGrid grid;
  std::optional<double> base_angle_rad;  // unset: fitted per frame.
  std::vector<int> index;                // per input frame: TrackedFrame::index.
  std::vector<double> t_s;               // per input frame.
  std::vector<Eigen::Vector2d> base_m;   // per input frame: the tracked centerline's first point, smoothed (lab).
  std::vector<int> usable;               // frames ok with a tracked centerline.
  int marker_count = 0;                  // 1 + the largest marker id of any frame (0: no marks).
  // The frames of Pilot, ascending, and the same frames relative to their
  // base; the ones of them chi_c is chosen on (WeightPilot).
  std::vector<int> pilot_frames;
  std::vector<int> weight_pilot;
  CenterlineTrack pilot;
  double meters_per_pixel = 0.0;         // PixelScale of the frames relative to their base.
  double centerline_points_per_m = 0.0;  // the pilot frames' median (FrameWeights).

  // Positions in `pilot` of pilot frames.
  std::vector<int> PilotSlots(const std::vector<int>& frames) const {
    std::vector<int> slots;
    for (int f : frames) {
      slots.push_back(
          static_cast<int>(std::lower_bound(pilot_frames.begin(), pilot_frames.end(), f) - pilot_frames.begin()));
    }
    return slots;
  }
  // The tracked centerline's own angles, with the given base angle.
  FrameState InitialState(const TrackedFrame& relative) const {
    FrameState state = StateFromPolyline(grid, relative.centerline_m);
    if (base_angle_rad) state.base_angle_rad = *base_angle_rad;
    return state;
  }
  std::vector<FrameState> InitialStates(const std::vector<int>& frames) const {
    std::vector<FrameState> states;
    for (int slot : PilotSlots(frames)) states.push_back(InitialState(pilot.frames[slot]));
    return states;
  }
  // Pilot frames' centerline data, without marks.
  std::vector<FrameData> DataOf(const std::vector<int>& frames) const {
    std::vector<FrameData> subset;
    for (int slot : PilotSlots(frames)) {
      subset.push_back(CenterlineData(pilot.frames[slot], options.max_centerline_points));
    }
    return subset;
  }
};

// The tracker measures the base in every frame (the centerline starts
// there), so a base that moves is followed. The measured points (series:
// x and y per frame, weight w 1 where the frame is usable) are smoothed over
// the frames first, by GCV on the two coordinate series (a tracked base is
// one point's worth of noise, and a base that stays put is best held nearly
// constant; unusable frames are interpolated). Each frame's data are then
// moved to its base: the rod is fitted there and placed back in the lab
// frame on output.
std::vector<Eigen::Vector2d> SmoothBase(std::vector<std::vector<double>> series, const std::vector<double>& w) {
  const double lambda = ChooseSmoothingByGcv(series, w);
  for (auto& coordinate : series) coordinate = WhittakerSmooth(coordinate, w, lambda);
  std::vector<Eigen::Vector2d> base(w.size(), Eigen::Vector2d::Zero());
  for (std::size_t f = 0; f < w.size(); ++f) base[f] = Eigen::Vector2d(series[0][f], series[1][f]);
  return base;
}

// Frames spread evenly over `usable`.
std::vector<int> Spread(const std::vector<int>& usable, int count) {
  std::vector<int> chosen;
  const int n = static_cast<int>(usable.size());
  if (n <= count) return usable;
  for (int i = 0; i < count; ++i) chosen.push_back(usable[static_cast<std::size_t>((i + 0.5) * n / count)]);
  return chosen;
}

// The frames chi_c is chosen on: a few of the pilot frames, spread over the
// whole video, for one scalar. Their fits at the last weight tried start
// the pilot fits of these frames.
std::vector<int> WeightPilot(const Problem& p) { return Spread(p.pilot_frames, std::min(p.options.pilot_frames, 4)); }

// The frames the pilot fits at the chosen chi_c run on, for the marker arc
// lengths (as many as they need when not given) and the mark noise.
std::vector<int> Pilot(const Problem& p, bool arclengths_given) {
  const ReconstructionOptions& options = p.options;
  return Spread(p.usable,
                arclengths_given ? options.pilot_frames : std::max(options.pilot_frames, options.arclength_frames));
}

// Tracked points per metre of centerline, the frames' median (0: none
// with two points).
double PointsPerMeter(const CenterlineTrack& track) {
  std::vector<double> density;
  for (const TrackedFrame& frame : track.frames) {
    const double length_m = PolylineLength(frame.centerline_m);
    if (length_m > 0.0) density.push_back(static_cast<double>(frame.centerline_m.size() - 1) / length_m);
  }
  return density.empty() ? 0.0 : Median(density);
}

// Two passes over the frames: the first keeps a few numbers of each (time,
// usability, marker ids, the first centerline point for the base); the
// second, with the bases smoothed, the pilot frames and the pixel scale.
Problem MakeProblem(const FrameSequence<TrackedFrame>& frames, const RodParameters& rod,
                    std::optional<double> base_angle_rad, bool arclengths_given, const ReconstructionOptions& options) {
  Problem problem(frames, options, RodGrid::Make(rod, options.elements), base_angle_rad);
  const std::size_t count = frames.size();
  std::vector<std::vector<double>> first_point(2, std::vector<double>(count, 0.0));
  std::vector<double> w(count, 0.0);
  problem.index.resize(count);
  problem.t_s.resize(count);
  frames.ForEach([&](std::size_t f, const TrackedFrame& frame) {
    problem.index[f] = frame.index;
    problem.t_s[f] = frame.t_s;
    for (const FrameMark& mark : frame.marks) problem.marker_count = std::max(problem.marker_count, mark.marker + 1);
    if (!Usable(frame)) return;
    problem.usable.push_back(static_cast<int>(f));
    w[f] = 1.0;
    for (int axis = 0; axis < 2; ++axis) first_point[axis][f] = frame.centerline_m.front()[axis];
  });
  problem.base_m = SmoothBase(std::move(first_point), w);

  const std::vector<int>& pilot = problem.pilot_frames = Pilot(problem, arclengths_given);
  problem.weight_pilot = WeightPilot(problem);
  PixelScale scale;
  TrackedFrame relative;
  std::size_t next = 0;  // the next pilot frame.
  frames.ForEach([&](std::size_t f, const TrackedFrame& frame) {
    const bool is_pilot = next < pilot.size() && pilot[next] == static_cast<int>(f);
    if (scale.full() && !is_pilot) return;
    MoveToBase(frame, problem.base_m[f], relative);
    scale.Add(relative);
    if (!is_pilot) return;
    problem.pilot.frames.push_back(relative);
    ++next;
  });
  problem.meters_per_pixel = scale.MetersPerPixel();
  problem.centerline_points_per_m = PointsPerMeter(problem.pilot);
  return problem;
}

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

// The weight choice's fits stop at a relative change of J of 1e-5 unless
// the options stop sooner: what they give (the minimum of a flat score,
// medians of arc lengths, a robust spread) does not move with the digits a
// tighter stop would add.
SolverOptions PilotSolverOptions(const SolverOptions& solver) {
  SolverOptions pilot = solver;
  pilot.function_tolerance = std::max(solver.function_tolerance, 1e-5);
  return pilot;
}

// The held base angle's test (BaseTurnTest) on the frames chi_c is chosen
// on (`slots` among the pilot frames), fitted at chi_c with the angle free
// (`free`; the pilot frames' states in `states`): the same frames fitted
// with it held at the lab x axis, from the free fits. Where the base does
// not turn, `states` become held fits (the other pilot frames refitted
// too). Sets the summary's base angle evidence and source.
void DecideBaseAngle(const Problem& p, const CenterlineFit& fit, double chi_c, const std::vector<int>& slots,
                     const CrossValidation& free, std::vector<FrameState>& states, ReconstructionSummary& summary) {
  std::vector<FrameData> data;
  std::vector<FrameState> held;
  std::vector<double> free_angles;
  for (int slot : slots) {
    data.push_back(CenterlineData(p.pilot.frames[slot], p.options.max_centerline_points));
    free_angles.push_back(states[slot].base_angle_rad);
    held.push_back(states[slot]);
    held.back().base_angle_rad = 0.0;
  }
  summary.base_angle_min_rad = *std::min_element(free_angles.begin(), free_angles.end());
  summary.base_angle_max_rad = *std::max_element(free_angles.begin(), free_angles.end());
  CenterlineFit held_fit = fit;
  held_fit.fit_base_angle = false;
  std::vector<int> all(slots.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  const CrossValidation held_cv = CrossValidationOf(held_fit.Fit(data, held, chi_c, false, all), free.clip_m);
  const BaseTurnTest test = TestBaseTurn(free, held_cv, p.options.test_level);
  summary.base_turn_statistic = test.statistic;
  summary.base_turn_threshold = test.threshold;
  summary.base_turn_dof = test.dof;
  summary.base_turn_frames = static_cast<int>(slots.size());
  summary.base_angle_source = test.turns ? BaseAngleSource::kFitted : BaseAngleSource::kHeld;
  log::Debug(
      "reconstruction: base angle held at 0 against free ({:.3f} to {:.3f} rad) on {} frames: excess {:.3g} against "
      "{:.3g} (chi-square, {:.2f} degrees of freedom, level {:.3g}): {}",
      *summary.base_angle_min_rad, *summary.base_angle_max_rad, slots.size(), test.statistic, test.threshold, test.dof,
      p.options.test_level, test.turns ? "the base turns" : "held");
  if (test.turns) return;
  for (FrameState& state : states) state.base_angle_rad = 0.0;
  for (std::size_t i = 0; i < slots.size(); ++i) states[slots[i]] = std::move(held[i]);
  if (slots.size() == states.size()) return;
  held_fit.Fit(p.DataOf(p.pilot_frames), states, chi_c);
}

// sigma_c, chi_u and chi_c (generalised cross-validation, under the floor
// on the residual degrees of freedom); the pilot frames fitted at the
// chosen chi_c, their discrepancy ratio, and the base angle's decision
// (DecideBaseAngle) when it is not given. chi_u is tied to the elastic term
// by a length scale.
std::vector<FrameState> ChooseCenterlineWeights(const Problem& p, ReconstructionSummary& summary) {
  const ReconstructionOptions& options = p.options;
  const std::vector<int>& pilot = p.pilot_frames;
  const double sigma_c = EstimateCenterlineNoise(p.pilot, p.PilotSlots(pilot), options.min_centerline_noise_px,
                                                 p.meters_per_pixel, p.grid.length_m);
  summary.centerline_noise_m = sigma_c;
  const double chi_u = UserOrData(options.chi_u_n_m4, summary.chi_u_source, [&] {
    const double length = options.smoothness_length_fraction * p.grid.length_m;
    return p.grid.mean_bending_stiffness_n_m2 * length * length;
  });
  summary.chi_u_n_m4 = chi_u;
  // Each Fit sets chi_c; the marks stay out (chi_r 0).
  const CenterlineFit fit{p.grid, MakeFrameWeights(options, 0.0, 0.0, chi_u, sigma_c, sigma_c), !p.base_angle_rad,
                          PilotSolverOptions(options.solver), sigma_c};
  // Where the weight choice's time goes, for --log-level debug.
  using Clock = std::chrono::steady_clock;
  const auto milliseconds_since = [](Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  };
  const Clock::time_point search_started = Clock::now();
  std::vector<FrameState> pilot_states = p.InitialStates(pilot);
  const std::vector<int> slots = p.PilotSlots(p.weight_pilot);
  const double chi_c = UserOrData(options.chi_c_n_per_m, summary.chi_c_source, [&] {
    std::vector<FrameState> states;
    for (int slot : slots) states.push_back(pilot_states[slot]);
    const CenterlineWeight chosen = ChooseCenterlineWeight(fit, p.DataOf(p.weight_pilot), states,
                                                           options.min_residual_dof_fraction, options.test_level);
    for (std::size_t i = 0; i < slots.size(); ++i) pilot_states[slots[i]] = std::move(states[i]);
    summary.gcv_chi_c_n_per_m = chosen.gcv_chi_c_n_per_m;
    summary.gcv_noise_m = chosen.gcv_noise_m;
    summary.residual_dof_floor_applies = chosen.floor_applies;
    summary.residual_dof_floor_bound = chosen.floor_bound;
    return chosen.chi_c_n_per_m;
  });
  summary.chi_c_n_per_m = chi_c;
  const double search_ms = milliseconds_since(search_started);
  const Clock::time_point pilot_started = Clock::now();
  const std::vector<FrameData> data = p.DataOf(pilot);
  // The degrees of freedom at chi_c on the frames it is chosen on.
  const CrossValidation at_chi_c = CrossValidationOf(fit.Fit(data, pilot_states, chi_c, true, slots));
  summary.discrepancy_ratio = DiscrepancyRatio(p.grid, data, pilot_states, sigma_c);
  if (at_chi_c.ResidualDof() > 0) summary.fit_noise_m = std::sqrt(at_chi_c.squares_m2 / at_chi_c.ResidualDof());
  summary.chi_c_points = at_chi_c.points;
  summary.chi_c_hat_trace = at_chi_c.hat_trace;
  summary.residual_dof_floor = options.min_residual_dof_fraction * at_chi_c.points;
  const double pilot_ms = milliseconds_since(pilot_started);
  const Clock::time_point base_started = Clock::now();
  if (p.base_angle_rad) {
    summary.base_angle_source = BaseAngleSource::kUser;
  } else if (options.base_turn_test) {
    DecideBaseAngle(p, fit, chi_c, slots, at_chi_c, pilot_states, summary);
  }
  log::Debug(
      "reconstruction: chi_c search on {} frames {:.2f} ms; centerline fits of {} pilot frames {:.2f} ms; base angle "
      "test {:.2f} ms",
      p.weight_pilot.size(), search_ms, pilot.size(), pilot_ms, milliseconds_since(base_started));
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
  const int marker_count = std::max(static_cast<int>(arclengths.size()), p.marker_count);
  summary.marker_arclength_samples.assign(marker_count, 0);
  if (arclengths.empty() && marker_count > 0) {
    MarkerArclengths estimate =
        EstimateMarkerArclengths(p.grid, p.pilot, p.PilotSlots(pilot), pilot_states, marker_count);
    summary.marker_arclengths_estimated = true;
    summary.marker_arclength_samples = std::move(estimate.samples);
    arclengths = std::move(estimate.arclengths_m);
  }
  summary.marker_arclengths_m = arclengths;

  const double sigma_c = summary.centerline_noise_m.value();
  const double sigma_m = MarkNoise(p.grid, p.pilot, p.PilotSlots(pilot), pilot_states, arclengths, sigma_c);
  summary.mark_noise_m = sigma_m;
  summary.chi_r_n_per_m = UserOrData(p.options.chi_r_n_per_m, summary.chi_r_source, [&] {
    return summary.chi_c_n_per_m.value() * (sigma_c * sigma_c) / (sigma_m * sigma_m);
  });
  return arclengths;
}

// How the base angle was set, with the test's figures.
std::string BaseAngleRule(const ReconstructionSummary& summary, double level) {
  if (summary.base_angle_source == BaseAngleSource::kUser) return "given";
  if (!summary.base_turn_statistic) return "fitted in every frame (not tested)";
  return fmt::format(
      "{} (centerline-only fits of {} pilot frames at chi_c with the angle free, {:.3f} to {:.3f} rad, and held at "
      "the lab x axis: excess of the held fits {:.3g} against {:.3g}, the chi-square quantile at level {:.3g} for "
      "{:.2f} degrees of freedom)",
      summary.base_angle_source == BaseAngleSource::kHeld
          ? "held along the lab x axis, the data agreeing"
          : "fitted in every frame, the data rejecting the held angle (the base turns or leaves off the lab x axis)",
      summary.base_turn_frames, summary.base_angle_min_rad.value(), summary.base_angle_max_rad.value(),
      summary.base_turn_statistic.value(), summary.base_turn_threshold.value(), level, summary.base_turn_dof.value());
}

// All weights, from the data where the options leave them unset; returns
// the marker arc lengths the fits use. Two pilot sets, both spread over the
// whole video: a few frames for chi_c, more for the marker arc lengths and
// the mark noise.
std::vector<std::optional<double>> ChooseWeights(const Problem& p, const std::vector<double>& given_arclengths_m,
                                                 ReconstructionSummary& summary) {
  const ReconstructionOptions& options = p.options;
  const std::vector<int>& pilot = p.pilot_frames;
  const std::vector<FrameState> pilot_states = ChooseCenterlineWeights(p, summary);
  std::vector<std::optional<double>> arclengths = ChooseMarkWeight(p, given_arclengths_m, pilot, pilot_states, summary);
  const std::string chi_c_rule =
      summary.chi_c_source == WeightSource::kUser
          ? std::string("chi_c given")
          : fmt::format(
                "chi_c by generalised cross-validation of centerline-only fits on {} pilot frames ({:.4g} N/m, its "
                "noise estimate {:.3g} sigma_c), residual degrees of freedom n - tr H held at least {:.3g} n where "
                "that estimate is significantly below sigma_c (chi-square at the larger of n - tr H and the floor, "
                "level {:.3g}; {})",
                p.weight_pilot.size(), summary.gcv_chi_c_n_per_m.value(),
                summary.gcv_noise_m.value() / summary.centerline_noise_m.value(), options.min_residual_dof_fraction,
                options.test_level,
                !summary.residual_dof_floor_applies ? "not applied"
                : summary.residual_dof_floor_bound  ? "applied, bound"
                                                    : "applied, not bound");
  summary.weight_rule = fmt::format(
      "sigma_c by second differences of the tracked centerlines; {}; at chi_c {:.1f} of {:.0f} points' degrees of "
      "freedom, floor on n - tr H {:.1f} (robust RMS of centerline residuals {:.3f} sigma_c on {} frames); chi_r = "
      "chi_c (sigma_c/sigma_m)^2 with sigma_m from pilot mark residuals; chi_u = mean(EI) ({} L)^2; base angle {}",
      chi_c_rule, summary.chi_c_hat_trace.value(), summary.chi_c_points.value(), summary.residual_dof_floor.value(),
      summary.discrepancy_ratio.value(), pilot.size(), options.smoothness_length_fraction,
      BaseAngleRule(summary, options.test_level));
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
// started from the previous fit (warm start) or from its own centerline:
// one pass over the frames.
FrameFits FitFrames(const Problem& p, const std::vector<std::optional<double>>& arclengths_m,
                    const FrameWeights& weights, ReconstructionSummary& summary) {
  const std::size_t frames = p.t_s.size();
  FrameFits fits{std::vector<FrameState>(frames), std::vector<bool>(frames, false)};
  const FrameState* previous = nullptr;
  TrackedFrame frame;  // the frame relative to its base.
  RodPriorCost prior(p.grid.elements);
  const std::optional<PriorDraw>& draw = p.options.prior_draw;
  // A residual of the data has variance chi_c sigma^2 (its weight times
  // the noise of its distance): the temperature of J.
  const double residual_sd = draw ? std::sqrt(weights.chi_c_n_per_m) * draw->noise_m : 0.0;
  if (draw) {
    AddRodPriorTerms(p.grid, weights, !p.base_angle_rad, prior);
    prior.Finalize();
  }
  p.frames.ForEach([&](std::size_t f, const TrackedFrame& tracked) {
    if (!Usable(tracked)) return;
    MoveToBase(tracked, p.base_m[f], frame);
    FrameData data = CenterlineData(frame, p.options.max_centerline_points);
    data.marks = MarkObservations(frame, arclengths_m);
    if (draw) {
      std::mt19937_64 rng(draw->seed * 0x9E3779B97F4A7C15ULL + f);
      Eigen::VectorXd white(p.grid.elements + 1);
      for (Eigen::Index i = 0; i < white.size(); ++i) white(i) = residual_sd * GaussianDraw(rng);
      const Eigen::VectorXd rest = prior.AnglesOfResiduals(white);
      data.rest_angles_rad.assign(rest.data(), rest.data() + rest.size());
    }
    FrameState start = p.InitialState(frame);
    if (p.base_angle_rad) start.base_angle_rad = *p.base_angle_rad;
    FrameSolve solve = SolveFrame(p.grid, data, weights, start, !p.base_angle_rad, p.options.solver);
    if (p.options.warm_start && previous != nullptr) {
      FrameSolve warm = SolveFrame(p.grid, data, weights, *previous, !p.base_angle_rad, p.options.solver);
      if (warm.cost < solve.cost) solve = std::move(warm);
    }
    fits.states[f] = solve.state;
    fits.states[f].base_m = p.base_m[f];
    fits.fitted[f] = true;
    previous = &fits.states[f];
    RecordFit(p.grid, frame, data, solve, f, summary);
  });
  return fits;
}

// The output frames (SelectOutputFrames) with the bridged ones' states
// interpolated; the summary marks and counts them.
OutputFrames BridgeFrames(const Problem& p, FrameFits& fits, ReconstructionSummary& summary) {
  const OutputFrames output = SelectOutputFrames(fits.fitted, p.options.bridge_invalid_frames);
  BridgeStates(output, p.t_s, fits.states);
  for (std::size_t i = 0; i < output.frames.size(); ++i) {
    if (output.bridged[i]) summary.termination[output.frames[i]] = "bridged";
  }
  summary.frames_bridged = static_cast<int>(std::count(output.bridged.begin(), output.bridged.end(), true));
  summary.frames_skipped = static_cast<int>(p.t_s.size()) - summary.frames_fitted - summary.frames_bridged;
  return output;
}

// Angle series k of the output frames (0: the base angle, then the
// element angles): read into y, written back from it. One series at a time,
// so the angles are never held twice.
double& Angle(std::vector<FrameState>& states, int frame, std::size_t series) {
  FrameState& state = states[frame];
  return series == 0 ? state.base_angle_rad : state.theta_rad[series - 1];
}
void ReadSeries(std::vector<FrameState>& states, const std::vector<int>& frames, std::size_t series,
                std::vector<double>& y) {
  y.resize(frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) y[i] = Angle(states, frames[i], series);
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
  for (std::size_t i = 1; i < frames.size(); ++i) steps.push_back(p.t_s[frames[i]] - p.t_s[frames[i - 1]]);
  const double dt = Median(steps);
  std::vector<double> w(frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) w[i] = output.bridged[i] ? 0.0 : 1.0;
  const std::size_t series = static_cast<std::size_t>(p.grid.elements) + 1;
  double lambda = 0.0;
  if (given) {
    lambda = dt > 0 ? std::pow(*given / dt, 2) : 0.0;
  } else if (dt > 0) {
    lambda = ChooseSmoothingByGcv(
        series, [&](std::size_t k, std::vector<double>& y) { ReadSeries(states, frames, k, y); }, w);
  }
  summary.temporal_smoothing_s = std::sqrt(lambda) * dt;
  if (!(lambda > 0)) return;
  std::vector<double> y;
  for (std::size_t k = 0; k < series; ++k) {
    ReadSeries(states, frames, k, y);
    const std::vector<double> z = WhittakerSmooth(y, w, lambda);
    for (std::size_t i = 0; i < frames.size(); ++i) Angle(states, frames[i], k) = z[i];
  }
}

// The arm of one output frame, into `frame` (whose storage is reused).
void ToArmFrame(const RodGrid& grid, const FrameState& state, double t_s, bool free_tip, ArmFrame& frame) {
  const int n = grid.elements;
  const double h = grid.element_length_m;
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
}

// What the output arm is made from: the output frames' states, turned into
// frames on each replay (an ArmFrame holds four times a state's numbers).
struct OutputStates {
  RodGrid grid;
  bool free_tip = true;
  std::vector<FrameState> states;  // per output frame.
  std::vector<double> t_s;         // per output frame.
};

// The output frames as the arm, and its bend track (a frame rate too low
// for the bend filter is reported in the summary, not thrown). The states
// of the output frames move from `states` into the result; the rest go.
void WriteOutput(const Problem& p, const OutputFrames& output, std::vector<FrameState> states,
                 ReconstructionResult& result) {
  auto arm = std::make_shared<OutputStates>();
  arm->grid = p.grid;
  arm->free_tip = p.options.free_tip;
  arm->states.reserve(output.frames.size());
  arm->t_s.reserve(output.frames.size());
  result.frame_index.reserve(output.frames.size());
  result.bridged.reserve(output.frames.size());
  result.fit_rms_m.reserve(output.frames.size());
  for (std::size_t i = 0; i < output.frames.size(); ++i) {
    const int f = output.frames[i];
    arm->states.push_back(std::move(states[f]));
    arm->t_s.push_back(p.t_s[f]);
    result.frame_index.push_back(p.index[f]);
    result.bridged.push_back(output.bridged[i]);
    result.fit_rms_m.push_back(result.summary.fit_rms_m[f]);
  }
  states = {};
  result.arm.s_m.resize(p.grid.elements + 1);
  for (int k = 0; k <= p.grid.elements; ++k) result.arm.s_m[k] = k * p.grid.element_length_m;
  const std::size_t frames = arm->states.size();
  result.arm.frames = FrameSequence<ArmFrame>(
      frames, [arm = std::shared_ptr<const OutputStates>(std::move(arm))](const FrameSequence<ArmFrame>::Visit& visit) {
        ArmFrame frame;
        for (std::size_t i = 0; i < arm->states.size(); ++i) {
          ToArmFrame(arm->grid, arm->states[i], arm->t_s[i], arm->free_tip, frame);
          visit(i, frame);
        }
      });
  if (frames < 2) {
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
      .Within("min_residual_dof_fraction", min_residual_dof_fraction, 0.0, 0.99)
      .Within("test_level", test_level, 1e-6, 0.5)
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
  // chi_c's degrees of freedom, and whether their floor set it.
  const std::string dof = chi_c_hat_trace
                              ? fmt::format(", {:.1f} of {:.0f} points' degrees of freedom{}", *chi_c_hat_trace,
                                            chi_c_points.value(), residual_dof_floor_bound ? " at their floor" : "")
                              : std::string();
  const char* base = base_angle_source == BaseAngleSource::kUser ? "given"
                     : base_angle_source == BaseAngleSource::kHeld
                         ? "held along the lab x axis (the data agree)"
                         : (base_turn_statistic ? "fitted per frame (the data reject the held angle)"
                                                : "fitted per frame (not tested)");
  return fmt::format(
      "reconstruction: {} fitted, {} bridged, {} skipped, {} unconverged; chi_c {} N/m ({}{}), chi_r {} N/m ({}), "
      "chi_u {} N m^4 ({}); base angle {}; noise centerline {} mm, marks {} mm; marker arc lengths {}; temporal "
      "smoothing {:.3g} s ({}); {:.3f} s ({:.3f} s choosing weights)",
      frames_fitted, frames_bridged, frames_skipped, frames_unconverged, figure(chi_c_n_per_m),
      SourceName(chi_c_source), dof, figure(chi_r_n_per_m), SourceName(chi_r_source), figure(chi_u_n_m4),
      SourceName(chi_u_source), base, figure(centerline_noise_m, 1e3), figure(mark_noise_m, 1e3),
      marker_arclengths_estimated ? "estimated" : "given", temporal_smoothing_s, SourceName(temporal_smoothing_source),
      wall_seconds, pilot_seconds);
}

ReconstructionResult Reconstruct(const FrameSequence<TrackedFrame>& track, const RodParameters& rod,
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
  const std::size_t frames = track.size();
  summary.fit_rms_m.assign(frames, std::nullopt);
  summary.mark_rms_m.assign(frames, std::nullopt);
  summary.iterations.assign(frames, 0);
  summary.termination.assign(frames, "skipped");
  Problem problem = MakeProblem(track, rod, base_angle_rad, !marker_arclengths_m.empty(), options);
  if (problem.usable.empty()) {
    summary.message = "no usable frame (ok with a tracked centerline)";
    summary.frames_skipped = static_cast<int>(frames);
    summary.wall_seconds = seconds_since_start();
    return result;
  }

  const double choice_started = seconds_since_start();
  const std::vector<std::optional<double>> arclengths = ChooseWeights(problem, marker_arclengths_m, summary);
  summary.pilot_seconds = seconds_since_start() - choice_started;
  if (summary.base_angle_source == BaseAngleSource::kHeld) problem.base_angle_rad = 0.0;
  FrameWeights weights =
      MakeFrameWeights(options, summary.chi_c_n_per_m.value(), summary.chi_r_n_per_m.value(),
                       summary.chi_u_n_m4.value(), summary.centerline_noise_m.value(), summary.mark_noise_m.value());
  // The weights are chosen with the elastic term everywhere (the smoothing
  // level is the interior's: the layer's length follows chi_c, and GCV
  // would trade the base's few degrees of freedom against it); the frame
  // fits leave it out near a free base.
  weights.centerline_points_per_m = problem.centerline_points_per_m;
  if (!problem.base_angle_rad) {
    summary.free_base_layer_m = FreeBaseLayerLength(problem.grid, weights);
    summary.centerline_points_per_m = problem.centerline_points_per_m;
  }
  FrameFits fits = FitFrames(problem, arclengths, weights, summary);

  const OutputFrames output = BridgeFrames(problem, fits, summary);

  SmoothOverTime(problem, output, fits.states, summary);
  summary.weight_rule += fmt::format(
      "; temporal smoothing {:.4g} s ({})", summary.temporal_smoothing_s,
      summary.temporal_smoothing_source == WeightSource::kUser
          ? "user"
          : "GCV of a first-difference Whittaker smoother over all element angles, tau from dt/10 to 10 dt, "
            "0 when the minimum is at dt/10");
  WriteOutput(problem, output, std::move(fits.states), result);
  summary.wall_seconds = seconds_since_start();
  if (options.log_summary) log::Info("{}", summary.BriefReport());
  return result;
}

ReconstructionResult Reconstruct(const CenterlineTrack& track, const RodParameters& rod,
                                 const std::vector<double>& marker_arclengths_m, std::optional<double> base_angle_rad,
                                 const ReconstructionOptions& options) {
  return Reconstruct(FrameSequence<TrackedFrame>::Of(track.frames), rod, marker_arclengths_m, base_angle_rad, options);
}

}  // namespace octoarm::reconstruction
