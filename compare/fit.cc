#include "compare/fit.h"

#include <ceres/ceres.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <random>
#include <thread>

#include "core/analysis/signal.h"
#include "core/error.h"
#include "core/polyline.h"
#include "core/random.h"
#include "core/statistics.h"

namespace octoarm::compare {
namespace {

int StartFrameIndex(const ArmTrajectory& video, double start_s) {
  for (std::size_t k = 0; k < video.frames.size(); ++k) {
    if (video.frames[k].t_s >= start_s - 1e-9) return static_cast<int>(k);
  }
  throw InputError("", "no reconstructed frame at or after the start time " + FormatNumber(start_s) + " s");
}

// One per-node array of the simulated arm at time t (linear between output
// frames) and at arc length s (linear between nodes).
class FrameSampler {
 public:
  explicit FrameSampler(const ArmTrajectory& arm) : arm_(arm) {
    for (const ArmFrame& frame : arm.frames) times_.push_back(frame.t_s);
  }
  template <typename Field>
  double At(Field field, double t_s, double s_m) const {
    if (times_.size() == 1 || t_s <= times_.front()) return Node(arm_.frames.front().*field, s_m);
    if (t_s >= times_.back()) return Node(arm_.frames.back().*field, s_m);
    const std::size_t i =
        static_cast<std::size_t>(std::upper_bound(times_.begin(), times_.end(), t_s) - times_.begin());
    const double f = (t_s - times_[i - 1]) / (times_[i] - times_[i - 1]);
    return (1 - f) * Node(arm_.frames[i - 1].*field, s_m) + f * Node(arm_.frames[i].*field, s_m);
  }

 private:
  double Node(const std::vector<double>& values, double s_m) const { return InterpolateLinear(arm_.s_m, values, s_m); }
  const ArmTrajectory& arm_;
  std::vector<double> times_;
};

// Runs fn(0), ..., fn(count - 1) on up to `jobs` threads; the first
// exception is rethrown after all have stopped.
template <typename Fn>
void ParallelFor(int count, int jobs, Fn fn) {
  std::atomic<int> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto work = [&] {
    for (int i = next++; i < count; i = next++) {
      try {
        fn(i);
      } catch (...) {
        const std::lock_guard lock(error_mutex);
        if (!error) error = std::current_exception();
      }
    }
  };
  std::vector<std::thread> threads;
  for (int t = 1; t < std::min(jobs, count); ++t) threads.emplace_back(work);
  work();
  for (std::thread& thread : threads) thread.join();
  if (error) std::rethrow_exception(error);
}

// The number of independent residuals a block of serially correlated ones
// is worth: a rows x cols block (frames x nodes for kappa and the
// centerline, samples x 1 for a series) counts rows / tau, tau = 1 + 2 sum
// rho_k of the autocorrelations along time up to the first lag that is not
// positive (the integrated autocorrelation time, initial positive
// sequence). A frame's misfit along the arm counts once: the reconstruction
// draws each frame as one smooth curve, not as independent nodes. A misfit
// that is smooth over the movement counts a few times, however many frames
// sample it.
double EffectiveCount(const Eigen::Ref<const Eigen::VectorXd>& r, int rows, int cols) {
  const double energy = r.squaredNorm();
  if (!(energy > 0)) return rows;
  double tau = 1;
  for (int lag = 1; lag < rows; ++lag) {
    const double rho = r.head((rows - lag) * cols).dot(r.tail((rows - lag) * cols)) / energy;
    if (!(rho > 0)) break;
    tau += 2 * rho;
  }
  return std::max(1.0, rows / tau);
}

// The parameters as one vector z in [0, 1]^n (each component scaled to its
// bounds), so that steps, tolerances and the random starts mean the same for
// a gain in 1/m and a position in metres.
class ParameterSpace {
 public:
  explicit ParameterSpace(const std::vector<FitParameter>& parameters) : parameters_(parameters) {
    for (const FitParameter& p : parameters) size_ += p.size();
  }
  int size() const { return size_; }
  std::vector<Eigen::VectorXd> Values(const Eigen::VectorXd& z) const {
    std::vector<Eigen::VectorXd> values;
    int j = 0;
    for (const FitParameter& p : parameters_) {
      values.push_back(p.lower + (z.segment(j, p.size()).array() * (p.upper - p.lower).array()).matrix());
      j += p.size();
    }
    return values;
  }
  Eigen::VectorXd Unit(const std::vector<Eigen::VectorXd>& values) const {
    Eigen::VectorXd z(size_);
    int j = 0;
    for (std::size_t i = 0; i < parameters_.size(); ++i) {
      const FitParameter& p = parameters_[i];
      z.segment(j, p.size()) = ((values[i] - p.lower).array() / (p.upper - p.lower).array()).cwiseMax(0).cwiseMin(1);
      j += p.size();
    }
    return z;
  }
  Eigen::VectorXd Span() const {
    Eigen::VectorXd span(size_);
    int j = 0;
    for (const FitParameter& p : parameters_) {
      span.segment(j, p.size()) = p.upper - p.lower;
      j += p.size();
    }
    return span;
  }

 private:
  const std::vector<FitParameter>& parameters_;
  int size_ = 0;
};

// Simulations and their record: thread-safe.
class Evaluator {
 public:
  Evaluator(const FitModel& model, const ParameterSpace& space, const FitCost& cost, const FitOptions& options)
      : model_(model), space_(space), cost_(cost), options_(options) {
    progress_.starts = options.starts;
  }

  struct Outcome {
    std::optional<Eigen::VectorXd> residuals;
    std::string failure;
  };
  Outcome Evaluate(const Eigen::VectorXd& z, const char* kind, int start, std::vector<FitEvaluation>& log) {
    FitEvaluation record;
    record.start = start;
    record.kind = kind;
    record.values = space_.Values(z);
    Outcome outcome;
    if (std::optional<ArmTrajectory> arm = model_(record.values, outcome.failure)) {
      outcome.residuals = cost_.Residuals(*arm);
      if (!outcome.residuals->allFinite()) {
        outcome.residuals.reset();
        outcome.failure = "the cost is not finite";
      } else {
        record.cost = outcome.residuals->squaredNorm();
        for (int term = 0; term < FitCost::kTermCount; ++term) {
          record.term_costs[term] =
              outcome.residuals->segment(cost_.Offset(term), cost_.Offset(term + 1) - cost_.Offset(term)).squaredNorm();
        }
      }
    }
    record.failure = outcome.failure;
    log.push_back(record);
    const std::lock_guard lock(mutex_);
    ++progress_.evaluations;
    if (record.cost && (!progress_.best_cost || *record.cost < *progress_.best_cost)) progress_.best_cost = record.cost;
    if (options_.progress) options_.progress(progress_);
    return outcome;
  }
  void StartDone() {
    const std::lock_guard lock(mutex_);
    ++progress_.starts_done;
    if (options_.progress) options_.progress(progress_);
  }

 private:
  const FitModel& model_;
  const ParameterSpace& space_;
  const FitCost& cost_;
  const FitOptions& options_;
  std::mutex mutex_;
  FitProgress progress_;
};

// The residuals for Ceres, with central differences (one-sided at a bound)
// for the Jacobian. Ceres asks for the residuals of an accepted step again
// with the Jacobian, and for that Jacobian twice: the last point's are kept.
class SimulatedResiduals : public ceres::CostFunction {
 public:
  SimulatedResiduals(Evaluator& evaluator, int start, int residuals, int size, double step,
                     std::vector<FitEvaluation>& log)
      : evaluator_(evaluator), start_(start), step_(step), log_(log) {
    set_num_residuals(residuals);
    mutable_parameter_block_sizes()->push_back(size);
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const int n = parameter_block_sizes()[0];
    const Eigen::VectorXd z = Eigen::Map<const Eigen::VectorXd>(parameters[0], n);
    const std::optional<Eigen::VectorXd> r = At(z, "search");
    if (!r) return false;
    Eigen::Map<Eigen::VectorXd>(residuals, num_residuals()) = *r;
    if (jacobians == nullptr || jacobians[0] == nullptr) return true;
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> jacobian(jacobians[0],
                                                                                                num_residuals(), n);
    if (last_jacobian_) {  // Ceres asks twice at an accepted point
      jacobian = *last_jacobian_;
      return true;
    }
    for (int j = 0; j < n; ++j) {
      Eigen::VectorXd plus = z, minus = z;
      plus(j) = std::min(1.0, z(j) + step_);
      minus(j) = std::max(0.0, z(j) - step_);
      const Evaluator::Outcome up = evaluator_.Evaluate(plus, "derivative", start_, log_);
      const Evaluator::Outcome down = evaluator_.Evaluate(minus, "derivative", start_, log_);
      if (!up.residuals || !down.residuals) return false;
      jacobian.col(j) = (*up.residuals - *down.residuals) / (plus(j) - minus(j));
    }
    last_jacobian_ = jacobian;
    return true;
  }

  // The residuals at z, evaluated or kept from the last call.
  std::optional<Eigen::VectorXd> At(const Eigen::VectorXd& z, const char* kind) const {
    if (last_z_ && *last_z_ == z) return last_residuals_;
    const Evaluator::Outcome outcome = evaluator_.Evaluate(z, kind, start_, log_);
    last_z_ = z;
    last_residuals_ = outcome.residuals;
    last_jacobian_.reset();
    return last_residuals_;
  }

 private:
  Evaluator& evaluator_;
  int start_;
  double step_;
  std::vector<FitEvaluation>& log_;
  mutable std::optional<Eigen::VectorXd> last_z_;
  mutable std::optional<Eigen::VectorXd> last_residuals_;
  mutable std::optional<Eigen::MatrixXd> last_jacobian_;  // at last_z_
};

// The video's bend-speed profile, or the reason it has none.
SpeedProfile VideoProfile(const BendTrack& bend, const ComparisonOptions& options) {
  std::optional<SpeedProfile> profile = ExtractProfile(bend, options);
  if (!profile) {
    throw InputError("", "the video has no bend movement to fit (" +
                             (bend.reason.empty() ? std::string("no bend segment of 3 or more frames") : bend.reason) +
                             ")");
  }
  return *profile;
}

}  // namespace

double MovementStartTime(const ArmTrajectory& video, const BendTrack& bend, const ComparisonOptions& options) {
  const double onset_s = VideoProfile(bend, options).onset_s;
  double start_s = video.frames.front().t_s;
  for (const ArmFrame& frame : video.frames) {
    if (frame.t_s <= onset_s + 1e-9) start_s = frame.t_s;
  }
  return start_s;
}

double StartFrameTime(const ArmTrajectory& video, double start_s) {
  return video.frames[StartFrameIndex(video, start_s)].t_s;
}

Scenario ScenarioFromVideo(const ArmTrajectory& video, double start_s, Scenario rest,
                           const LowPassOptions& base_filter) {
  const std::size_t k0 = static_cast<std::size_t>(StartFrameIndex(video, start_s));
  const ArmFrame& first = video.frames[k0];
  if (k0 + 1 >= video.frames.size()) {
    throw InputError("", "the video has no frame after the start time " + FormatNumber(first.t_s) + " s to fit");
  }
  rest.initial.curvature.clear();
  for (std::size_t j = 0; j < video.s_m.size(); ++j)
    rest.initial.curvature.emplace_back(video.s_m[j], first.kappa_per_m[j]);
  rest.initial.base_angle_rad = first.theta_rad.front();
  // The measured base, low-passed like the bend speed: a base angle that the
  // reconstruction reads a few hundredths of a radian apart in consecutive
  // frames would otherwise whip the clamp at radians per second. The
  // smoothed increments are added to the start frame's own values, so the
  // simulation starts from the video's arm as it is.
  std::vector<double> t, angle, x, y;
  for (std::size_t k = k0; k < video.frames.size(); ++k) {
    const ArmFrame& frame = video.frames[k];
    t.push_back(frame.t_s - first.t_s);
    angle.push_back(frame.theta_rad.front());
    x.push_back(frame.x_m.front() - first.x_m.front());
    y.push_back(frame.y_m.front() - first.y_m.front());
  }
  const double interval_s = MedianStep(t);
  for (std::vector<double>* series : {&angle, &x, &y}) {
    try {
      const std::vector<double> smooth = LowPassZeroPhase(*series, 1 / interval_s, base_filter);
      for (std::size_t k = 1; k < series->size(); ++k) (*series)[k] = (*series)[0] + (smooth[k] - smooth[0]);
    } catch (const InputError&) {
      // A frame rate too low for the filter: the measured values as they are.
    }
  }
  BaseMotion motion;
  for (std::size_t k = 0; k < t.size(); ++k) {
    motion.angle.emplace_back(t[k], angle[k]);
    motion.position.emplace_back(t[k], x[k], y[k]);
  }
  rest.base_motion = motion;
  rest.time.duration_s = video.frames.back().t_s - first.t_s;
  rest.time.output_interval_s = interval_s;
  return rest;
}

void FitCostOptions::Check(const OptionsCheck& check) const {
  const OptionsCheck w = check.Member("weights");
  w.NonNegative("path", weights.path)
      .NonNegative("profile", weights.profile)
      .NonNegative("kappa", weights.kappa)
      .NonNegative("centerline", weights.centerline);
  const double total = weights.path + weights.profile + weights.kappa + weights.centerline;
  check.Require(total > 0, "weights", total, "a positive sum");
  comparison.Check(check.Member("comparison"));
  bend.Check(check.Member("bend"));
}

void FitOptions::Check(const OptionsCheck& check) const {
  // The upper bounds are plausible sizes (each start is a search of many
  // simulations): beyond them a request is a slip that would run for days.
  check.Within("starts", starts, 1, 1000)
      .NonNegative("jobs", jobs)
      .Within("max_iterations", max_iterations, 1, 100000)
      .Between("derivative_step", derivative_step, 0, 0.5)
      .Within("profile_points", profile_points, 2, 10000);
}

const char* FitCost::TermName(int term) {
  switch (term) {
    case kPath:
      return "path";
    case kProfile:
      return "profile";
    case kKappa:
      return "kappa";
    default:
      return "centerline";
  }
}

FitCost::FitCost(const ArmTrajectory& video_arm, const BendTrack& video_bend, double start_s,
                 const FitCostOptions& options)
    : video_(&video_arm), options_(options) {
  options.Check();
  const SpeedProfile profile = VideoProfile(video_bend, options.comparison);
  const int k0 = StartFrameIndex(video_arm, start_s);
  start_s_ = video_arm.frames[k0].t_s;
  base_origin_m_ = {video_arm.frames[k0].x_m.front(), video_arm.frames[k0].y_m.front()};
  length_m_ = video_arm.s_m.back() - video_arm.s_m.front();
  begin_s_ = std::max(profile.onset_s, start_s_);
  end_s_ = profile.onset_s + profile.duration_s;
  if (!(end_s_ > begin_s_)) {
    throw InputError("", "the video's movement (" + FormatNumber(profile.onset_s) + " to " + FormatNumber(end_s_) +
                             " s) ends before the start time " + FormatNumber(start_s_) + " s");
  }
  const double slack = 1e-9;
  for (std::size_t i = 0; i < video_bend.t_s.size(); ++i) {
    const double t = video_bend.t_s[i];
    if (video_bend.segment[i] != video_bend.main_segment || t < begin_s_ - slack || t > end_s_ + slack) continue;
    path_t_.push_back(t);
    path_s_.push_back(video_bend.s_m[i]);
  }
  double kappa_squares = 0;
  for (std::size_t k = 0; k < video_arm.frames.size(); ++k) {
    const double t = video_arm.frames[k].t_s;
    if (t < begin_s_ - slack || t > end_s_ + slack) continue;
    frames_.push_back(static_cast<int>(k));
    profile_t_.push_back(t);
    for (double kappa : video_arm.frames[k].kappa_per_m) kappa_squares += kappa * kappa;
  }
  if (options.weights.profile > 0) {
    const std::optional<std::vector<double>> speed =
        NormalisedSpeed(video_arm, BendPointPerFrame(video_bend, video_arm), 0.0);
    if (!speed) {
      throw InputError(
          "", "the video's bend-point speed cannot be low-passed (" +
                  MaterialSpeedAt(video_arm, std::vector<double>(video_arm.frames.size(), 0.0), options.bend.filter)
                      .reason +
                  "): leave the profile out of --cost");
    }
    profile_ = *speed;
  }
  const double nodes = static_cast<double>(video_arm.s_m.size());
  const double rms = std::sqrt(kappa_squares / std::max(1.0, nodes * static_cast<double>(frames_.size())));
  kappa_scale_per_m_ = rms > 0 ? rms : 1 / length_m_;
  const FitCostWeights& w = options.weights;
  const int field = static_cast<int>(frames_.size() * video_arm.s_m.size());
  const int sizes[kTermCount] = {w.path > 0 ? static_cast<int>(path_t_.size()) : 0,
                                 w.profile > 0 ? static_cast<int>(profile_t_.size()) : 0, w.kappa > 0 ? field : 0,
                                 w.centerline > 0 ? 2 * field : 0};
  for (int term = 0; term < kTermCount; ++term) offsets_[term + 1] = offsets_[term] + sizes[term];
}

double FitCost::BendPointAt(const BendTrack& bend, double t_s) const {
  if (bend.t_s.empty() || t_s > bend.t_s.back() + 1e-9) return length_m_;  // left through the tip, or none
  return InterpolateLinear(bend.t_s, bend.s_m, t_s);
}

std::vector<double> FitCost::BendPointPerFrame(const BendTrack& bend, const ArmTrajectory& arm) const {
  std::vector<double> s;
  for (const ArmFrame& frame : arm.frames) s.push_back(BendPointAt(bend, frame.t_s));
  return s;
}

std::optional<std::vector<double>> FitCost::NormalisedSpeed(ArmTrajectory arm, const std::vector<double>& s_m,
                                                            double shift_s) const {
  // Velocities by central differences of positions on both sides, as a video
  // has them: a simulation's exact ones start from rest where the video's
  // first difference already moves.
  for (ArmFrame& frame : arm.frames) {
    frame.vx_m_per_s.clear();
    frame.vy_m_per_s.clear();
  }
  const PointSpeedSeries series = MaterialSpeedAt(arm, s_m, options_.bend.filter);
  if (series.speed_filtered_m_per_s.empty()) return std::nullopt;
  std::vector<double> t = series.t_s;
  for (double& value : t) value += shift_s;
  std::vector<double> speed;
  double peak = 0;
  for (double at : profile_t_) {
    speed.push_back(InterpolateLinear(t, series.speed_filtered_m_per_s, at));
    peak = std::max(peak, speed.back());
  }
  if (peak > 0) {
    for (double& value : speed) value /= peak;
  }
  return speed;
}

std::vector<double> FitCost::PathOf(const BendTrack& simulated_bend) const {
  std::vector<double> path;
  for (double t : path_t_) path.push_back(BendPointAt(simulated_bend, t - start_s_));
  return path;
}

std::vector<double> FitCost::SimulatedPath(const ArmTrajectory& simulated) const {
  return PathOf(TrackBend(simulated, options_.bend));
}

Eigen::VectorXd FitCost::Residuals(const ArmTrajectory& simulated) const {
  Eigen::VectorXd r(ResidualCount());
  const FitCostWeights& w = options_.weights;
  auto scale = [&](int term, double weight) {
    return std::sqrt(weight / std::max(1, offsets_[term + 1] - offsets_[term]));
  };
  const BendTrack bend = TrackBend(simulated, options_.bend);
  if (Offset(kPath + 1) > Offset(kPath)) {
    const std::vector<double> path = PathOf(bend);
    const double a = scale(kPath, w.path) / length_m_;
    for (std::size_t i = 0; i < path.size(); ++i) r(Offset(kPath) + static_cast<int>(i)) = a * (path[i] - path_s_[i]);
  }
  if (Offset(kProfile + 1) > Offset(kProfile)) {
    const std::vector<double> s_m = BendPointPerFrame(bend, simulated);
    // A record too short for the filter has no profile: zeros.
    const std::vector<double> speed =
        NormalisedSpeed(simulated, s_m, start_s_).value_or(std::vector<double>(profile_.size(), 0.0));
    const double a = scale(kProfile, w.profile);
    for (std::size_t i = 0; i < profile_.size(); ++i) {
      r(Offset(kProfile) + static_cast<int>(i)) = a * (speed[i] - profile_[i]);
    }
  }
  const bool kappa = Offset(kKappa + 1) > Offset(kKappa), centerline = Offset(kCenterline + 1) > Offset(kCenterline);
  if (kappa || centerline) {
    const FrameSampler sampler(simulated);
    const double a_kappa = kappa ? scale(kKappa, w.kappa) / kappa_scale_per_m_ : 0.0;
    const double a_position = centerline ? scale(kCenterline, w.centerline) / length_m_ : 0.0;
    const int field = static_cast<int>(frames_.size() * video_->s_m.size());
    int ik = Offset(kKappa), ic = Offset(kCenterline);
    for (int k : frames_) {
      const ArmFrame& frame = video_->frames[static_cast<std::size_t>(k)];
      const double t_sim = frame.t_s - start_s_;
      for (std::size_t j = 0; j < video_->s_m.size(); ++j) {
        const double s = video_->s_m[j];
        if (kappa) r(ik++) = a_kappa * (sampler.At(&ArmFrame::kappa_per_m, t_sim, s) - frame.kappa_per_m[j]);
        if (centerline) {
          // The x field, then the y field.
          r(ic) = a_position * (sampler.At(&ArmFrame::x_m, t_sim, s) + base_origin_m_.x() - frame.x_m[j]);
          r(ic + field) = a_position * (sampler.At(&ArmFrame::y_m, t_sim, s) + base_origin_m_.y() - frame.y_m[j]);
          ++ic;
        }
      }
    }
  }
  return r;
}

FitResult FitParameters(const FitModel& model, const std::vector<FitParameter>& parameters, const FitCost& cost,
                        const FitOptions& options) {
  options.Check();
  if (parameters.empty()) throw InputError("fit", "no parameter to fit");
  for (const FitParameter& p : parameters) {
    const std::string where = "fit parameter " + p.name;
    if (p.size() == 0 || p.upper.size() != p.size() || p.initial.size() != p.size()) {
      throw InputError(where, "bounds and initial value must have the same, positive size");
    }
    for (int c = 0; c < p.size(); ++c) {
      if (!(std::isfinite(p.lower(c)) && std::isfinite(p.upper(c)) && p.lower(c) < p.upper(c))) {
        throw InputError(where, "the lower bound must be below the upper one, got [" + FormatNumber(p.lower(c)) + ", " +
                                    FormatNumber(p.upper(c)) + "]");
      }
    }
  }
  const ParameterSpace space(parameters);
  const int n = space.size();
  const int jobs = options.jobs > 0 ? options.jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  Evaluator evaluator(model, space, cost, options);

  // Start points: the initial values, then uniform draws.
  std::vector<Eigen::VectorXd> start_points{space.Unit([&] {
    std::vector<Eigen::VectorXd> initial;
    for (const FitParameter& p : parameters) initial.push_back(p.initial);
    return initial;
  }())};
  std::mt19937_64 rng(options.seed);
  while (static_cast<int>(start_points.size()) < options.starts) {
    Eigen::VectorXd z(n);
    for (int j = 0; j < n; ++j) z(j) = UnitDraw(rng);
    start_points.push_back(z);
  }

  FitResult result;
  Eigen::VectorXd z_best;
  result.starts.resize(start_points.size());
  std::vector<std::vector<FitEvaluation>> logs(start_points.size());
  ParallelFor(static_cast<int>(start_points.size()), jobs, [&](int s) {
    const std::size_t i = static_cast<std::size_t>(s);
    const int index = s;
    Eigen::VectorXd z = start_points[i];
    auto* residuals =
        new SimulatedResiduals(evaluator, index, cost.ResidualCount(), n, options.derivative_step, logs[i]);
    ceres::Problem problem;  // owns `residuals`.
    problem.AddResidualBlock(residuals, nullptr, z.data());
    for (int j = 0; j < n; ++j) {
      problem.SetParameterLowerBound(z.data(), j, 0.0);
      problem.SetParameterUpperBound(z.data(), j, 1.0);
    }
    ceres::Solver::Options solver;
    solver.minimizer_type = ceres::TRUST_REGION;
    solver.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
    solver.linear_solver_type = ceres::DENSE_QR;
    solver.max_num_iterations = options.max_iterations;
    solver.num_threads = 1;
    solver.logging_type = ceres::SILENT;
    solver.function_tolerance = 1e-7;
    solver.parameter_tolerance = 1e-6;
    ceres::Solver::Summary summary;
    ceres::Solve(solver, &problem, &summary);
    FitStart& start = result.starts[i];
    start.initial = space.Values(start_points[i]);
    start.final = space.Values(z);
    start.unit_final = z;
    start.iterations = static_cast<int>(summary.iterations.size());
    start.termination = summary.message;
    if (std::optional<Eigen::VectorXd> r = residuals->At(z, "search")) start.cost = r->squaredNorm();
    evaluator.StartDone();
  });
  for (std::vector<FitEvaluation>& log : logs) {
    result.evaluations.insert(result.evaluations.end(), log.begin(), log.end());
  }
  // The searches, best first.
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < result.starts.size(); ++i) {
    if (result.starts[i].cost) order.push_back(i);
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return *result.starts[a].cost < *result.starts[b].cost; });
  if (order.empty()) {
    std::string failure = "no evaluation";
    for (const FitEvaluation& e : result.evaluations) {
      if (!e.failure.empty()) {
        failure = e.failure;
        break;
      }
    }
    throw std::runtime_error("no simulation of the fit succeeded (first failure: " + failure + ")");
  }
  const FitStart& best = result.starts[order.front()];
  z_best = best.unit_final;
  result.best = best.final;
  result.cost = *best.cost;

  // The residuals and Jacobian at the optimum (central differences, in
  // parallel), then the Gauss-Newton covariance.
  std::vector<Eigen::VectorXd> probes{z_best};
  for (int j = 0; j < n; ++j) {
    Eigen::VectorXd plus = z_best, minus = z_best;
    plus(j) = std::min(1.0, z_best(j) + options.derivative_step);
    minus(j) = std::max(0.0, z_best(j) - options.derivative_step);
    probes.push_back(plus);
    probes.push_back(minus);
  }
  std::vector<Evaluator::Outcome> outcomes(probes.size());
  std::vector<std::vector<FitEvaluation>> probe_logs(probes.size());
  ParallelFor(static_cast<int>(probes.size()), jobs, [&](int i) {
    const std::size_t k = static_cast<std::size_t>(i);
    outcomes[k] = evaluator.Evaluate(probes[k], "derivative", -1, probe_logs[k]);
  });
  for (const std::vector<FitEvaluation>& log : probe_logs) {
    result.evaluations.insert(result.evaluations.end(), log.begin(), log.end());
  }
  const Eigen::VectorXd span = space.Span();
  result.covariance = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd sigma = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity());
  if (outcomes[0].residuals) {
    const Eigen::VectorXd& r = *outcomes[0].residuals;
    for (int term = 0; term < FitCost::kTermCount; ++term) {
      const int begin = cost.Offset(term), size = cost.Offset(term + 1) - begin;
      result.term_costs[term] = r.segment(begin, size).squaredNorm();
      if (size == 0) continue;
      const int frames = cost.FieldFrames(), nodes = cost.FieldNodes();
      if (term == FitCost::kKappa) {
        result.effective_residuals += EffectiveCount(r.segment(begin, size), frames, nodes);
      } else if (term == FitCost::kCenterline) {
        for (int axis = 0; axis < 2; ++axis) {
          result.effective_residuals += EffectiveCount(r.segment(begin + axis * size / 2, size / 2), frames, nodes);
        }
      } else {
        result.effective_residuals += EffectiveCount(r.segment(begin, size), size, 1);
      }
    }
    bool derivatives = true;
    Eigen::MatrixXd jacobian(r.size(), n);
    for (int j = 0; j < n && derivatives; ++j) {
      const Evaluator::Outcome& up = outcomes[static_cast<std::size_t>(1 + 2 * j)];
      const Evaluator::Outcome& down = outcomes[static_cast<std::size_t>(2 + 2 * j)];
      derivatives = up.residuals && down.residuals;
      if (!derivatives) break;
      const double dz = probes[static_cast<std::size_t>(1 + 2 * j)](j) - probes[static_cast<std::size_t>(2 + 2 * j)](j);
      jacobian.col(j) = (*up.residuals - *down.residuals) / dz;
    }
    if (derivatives) {
      // In bound units, where "flat" means the same for every component;
      // then scaled to the parameters' own units.
      const double s2 = r.squaredNorm() / std::max(1.0, result.effective_residuals - n);
      result.region_threshold = r.squaredNorm() + 4 * s2;
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(jacobian.transpose() * jacobian);
      const double largest = eigen.eigenvalues().maxCoeff();
      Eigen::MatrixXd unit_covariance = Eigen::MatrixXd::Zero(n, n);
      Eigen::VectorXd unconstrained = Eigen::VectorXd::Zero(n);
      for (int k = 0; k < n; ++k) {
        const double lambda = eigen.eigenvalues()(k);
        const Eigen::VectorXd v = eigen.eigenvectors().col(k);
        if (largest > 0 && lambda > 1e-12 * largest) {
          unit_covariance += s2 / lambda * v * v.transpose();
        } else {  // numerically singular: the data do not determine this direction.
          unconstrained += v.cwiseAbs();
        }
      }
      result.covariance = span.asDiagonal() * unit_covariance * span.asDiagonal();
      for (int j = 0; j < n; ++j) {
        sigma(j) =
            unconstrained(j) > 1e-3 ? std::numeric_limits<double>::infinity() : std::sqrt(result.covariance(j, j));
      }
    }
  }
  int j = 0;
  for (const FitParameter& p : parameters) {
    const Eigen::VectorXd s = sigma.segment(j, p.size());
    const Eigen::VectorXd& b = result.best[result.sigma.size()];
    result.sigma.push_back(s);
    result.interval_lower.push_back((b - 2 * s).cwiseMax(p.lower));
    result.interval_upper.push_back((b + 2 * s).cwiseMin(p.upper));
    j += p.size();
  }

  // The cost along each component through the optimum.
  std::vector<std::pair<int, int>> components;
  for (std::size_t p = 0; p < parameters.size(); ++p) {
    for (int c = 0; c < parameters[p].size(); ++c) components.emplace_back(static_cast<int>(p), c);
  }
  std::vector<Eigen::VectorXd> points;
  std::vector<std::size_t> owner;
  int flat = 0;
  for (std::size_t k = 0; k < components.size(); ++k, ++flat) {
    CostProfile profile;
    profile.parameter = components[k].first;
    profile.component = components[k].second;
    std::vector<double> unit;
    for (int i = 0; i < options.profile_points; ++i)
      unit.push_back(static_cast<double>(i) / (options.profile_points - 1));
    unit.push_back(z_best(flat));
    std::sort(unit.begin(), unit.end());
    unit.erase(std::unique(unit.begin(), unit.end()), unit.end());
    for (double u : unit) {
      Eigen::VectorXd z = z_best;
      z(flat) = u;
      points.push_back(z);
      owner.push_back(k);
      const FitParameter& p = parameters[static_cast<std::size_t>(profile.parameter)];
      profile.values.push_back(p.lower(profile.component) +
                               u * (p.upper(profile.component) - p.lower(profile.component)));
    }
    result.profiles.push_back(profile);
  }
  std::vector<std::vector<FitEvaluation>> profile_logs(points.size());
  std::vector<std::optional<double>> profile_costs(points.size());
  ParallelFor(static_cast<int>(points.size()), jobs, [&](int i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const Evaluator::Outcome outcome = evaluator.Evaluate(points[k], "profile", -1, profile_logs[k]);
    if (outcome.residuals) profile_costs[k] = outcome.residuals->squaredNorm();
  });
  for (std::size_t k = 0; k < points.size(); ++k) {
    result.profiles[owner[k]].costs.push_back(profile_costs[k]);
    result.evaluations.insert(result.evaluations.end(), profile_logs[k].begin(), profile_logs[k].end());
  }

  // Every evaluated point within 4 s^2 of the best cost lies in the
  // likelihood-ratio 2-sigma region: the intervals reach it too, so a cost
  // that is flat along some direction (a target out of reach, whose distance
  // the movement barely shows) widens them however curved it is near the best.
  if (result.region_threshold) {
    for (const FitEvaluation& e : result.evaluations) {
      if (!e.cost || *e.cost > *result.region_threshold) continue;
      for (std::size_t i = 0; i < parameters.size(); ++i) {
        result.interval_lower[i] = result.interval_lower[i].cwiseMin(e.values[i]);
        result.interval_upper[i] = result.interval_upper[i].cwiseMax(e.values[i]);
      }
    }
  }
  return result;
}

}  // namespace octoarm::compare
