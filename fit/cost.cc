#include "fit/cost.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "core/polyline.h"
#include "fit/scenario_from_video.h"

namespace octoarm::fit {
namespace {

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

}  // namespace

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
  const compare::SpeedProfile profile = VideoMovement(video_bend, options.comparison);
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

}  // namespace octoarm::fit
