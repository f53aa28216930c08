#include "reconstruction/testing/synthetic_track.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace octoarm::reconstruction::testing {
namespace {

// The exact arm of one frame: theta(s) in closed form (integral of the
// Gaussian), x(s) by Simpson's rule on a fine grid.
class ExactArm {
 public:
  ExactArm(const TravellingBendOptions& o, double center_m, double base_angle_rad)
      : o_(o), center_m_(center_m), base_angle_rad_(base_angle_rad) {
    const int fine = 4096;
    ds_ = o.arm_length_m / fine;
    x_.assign(fine + 1, 0.0);
    y_.assign(fine + 1, 0.0);
    for (int i = 0; i < fine; ++i) {
      const double s0 = i * ds_, s1 = s0 + 0.5 * ds_, s2 = s0 + ds_;
      x_[i + 1] = x_[i] + ds_ / 6 * (std::cos(Theta(s0)) + 4 * std::cos(Theta(s1)) + std::cos(Theta(s2)));
      y_[i + 1] = y_[i] + ds_ / 6 * (std::sin(Theta(s0)) + 4 * std::sin(Theta(s1)) + std::sin(Theta(s2)));
    }
  }
  double Kappa(double s) const {
    const double z = (s - center_m_) / o_.bend_width_m;
    return o_.peak_kappa_per_m * std::exp(-0.5 * z * z);
  }
  double Theta(double s) const {
    const double a = o_.bend_width_m * std::sqrt(2.0);
    return base_angle_rad_ + o_.peak_kappa_per_m * o_.bend_width_m * std::sqrt(std::numbers::pi / 2) *
                                 (std::erf((s - center_m_) / a) - std::erf(-center_m_ / a));
  }
  // Position at s: the fine grid's Simpson nodes plus a short exact step.
  Eigen::Vector2d Position(double s) const {
    s = std::clamp(s, 0.0, o_.arm_length_m);
    const int i = std::min(static_cast<int>(s / ds_), static_cast<int>(x_.size()) - 2);
    const double s0 = i * ds_, d = s - s0;
    const double mid = Theta(s0 + 0.5 * d);
    return {x_[i] + d * std::cos(mid), y_[i] + d * std::sin(mid)};
  }

 private:
  const TravellingBendOptions& o_;
  double center_m_;
  double base_angle_rad_;
  double ds_;
  std::vector<double> x_, y_;
};

// The minimum-jerk progress of the motion at t, 0 before it, 1 after it.
double MotionProgress(const TravellingBendOptions& o, double t_s) {
  const double tau = std::clamp((t_s - o.rest_before_s) / o.travel_s, 0.0, 1.0);
  return tau * tau * tau * (10 - 15 * tau + 6 * tau * tau);
}

// The normal displacement of each tracked point [px] (TravellingBendOptions::
// centerline_wobble_px); empty without a wobble, which then draws nothing
// from `rng`.
std::vector<double> Wobble(const TravellingBendOptions& o, double tracked_m, std::mt19937& rng) {
  if (!(o.centerline_wobble_px > 0) || o.centerline_points < 2) return {};
  std::normal_distribution<double> gauss(0.0, 1.0);
  const int n = o.centerline_points;
  std::vector<double> white(n), smooth(n, 0.0);
  for (double& w : white) w = gauss(rng);
  const double spacing = tracked_m / (n - 1);
  double squares = 0.0;
  for (int j = 0; j < n; ++j) {
    for (int k = 0; k < n; ++k) {
      const double u = (j - k) * spacing / o.centerline_wobble_length_m;
      smooth[j] += std::exp(-0.5 * u * u) * white[k];
    }
    squares += smooth[j] * smooth[j];
  }
  const double scale = squares > 0 ? o.centerline_wobble_px / std::sqrt(squares / n) : 0.0;
  for (double& d : smooth) d *= scale;
  return smooth;
}

}  // namespace

double TravellingBendCenter(const TravellingBendOptions& o, double t_s) {
  return o.start_center_m + (o.end_center_m - o.start_center_m) * MotionProgress(o, t_s);
}

SyntheticTrack MakeTravellingBendTrack(const TravellingBendOptions& o) {
  SyntheticTrack out;
  out.marker_arclengths_m = o.marker_arclengths_m;
  out.track.fps = o.fps;
  const int frames = static_cast<int>(std::lround((o.rest_before_s + o.travel_s + o.rest_after_s) * o.fps)) + 1;
  const int outlier_frame = o.outlier_frame >= 0 ? o.outlier_frame : frames / 2;
  const int n = o.truth_elements;
  out.truth.s_m.resize(n + 1);
  for (int k = 0; k <= n; ++k) out.truth.s_m[k] = o.arm_length_m * k / n;

  std::mt19937 rng(o.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double mpp = o.meters_per_pixel;

  for (int f = 0; f < frames; ++f) {
    const double t = f / o.fps;
    const ExactArm arm(o, TravellingBendCenter(o, t), o.base_angle_rad + o.base_turn_rad * MotionProgress(o, t));

    ArmFrame truth;
    truth.t_s = t;
    for (double s : out.truth.s_m) {
      const Eigen::Vector2d p = arm.Position(s);
      truth.x_m.push_back(p.x());
      truth.y_m.push_back(p.y());
      truth.theta_rad.push_back(arm.Theta(s));
      truth.kappa_per_m.push_back(arm.Kappa(s));
    }
    out.truth.frames.push_back(truth);

    TrackedFrame frame;
    frame.index = f;
    frame.t_s = t;
    frame.ok = true;
    const bool invalid = std::find(o.invalid_frames.begin(), o.invalid_frames.end(), f) != o.invalid_frames.end();
    const double tracked_m = o.centerline_length_fraction * o.arm_length_m;
    const std::vector<double> wobble_px = Wobble(o, tracked_m, rng);
    for (int j = 0; j < o.centerline_points; ++j) {
      const double s = tracked_m * j / (o.centerline_points - 1);
      Eigen::Vector2d p = arm.Position(s) + o.centerline_noise_px * mpp * Eigen::Vector2d(gauss(rng), gauss(rng));
      if (!wobble_px.empty())
        p += wobble_px[j] * mpp * Eigen::Vector2d(-std::sin(arm.Theta(s)), std::cos(arm.Theta(s)));
      // A frame flagged not ok carries garbage: fitting it would be wrong.
      if (invalid) p += Eigen::Vector2d(0.05, -0.08);
      frame.centerline_m.push_back(p);
      frame.centerline_px.push_back(p / mpp);
    }
    for (std::size_t id = 0; id < o.marker_arclengths_m.size(); ++id) {
      const bool outlier = f == outlier_frame && static_cast<int>(id) == o.outlier_marker;
      if (!outlier && uniform(rng) < o.mark_missing_fraction) continue;
      FrameMark mark;
      mark.marker = static_cast<int>(id);
      mark.position_m =
          arm.Position(o.marker_arclengths_m[id]) + o.mark_noise_px * mpp * Eigen::Vector2d(gauss(rng), gauss(rng));
      if (outlier) mark.position_m.x() += o.outlier_offset_px * mpp;
      if (invalid) mark.position_m += Eigen::Vector2d(0.05, -0.08);
      mark.position_px = mark.position_m / mpp;
      frame.marks.push_back(mark);
    }
    if (invalid) {
      frame.ok = false;
      frame.reason = "synthetic: flagged not ok";
    }
    out.track.frames.push_back(frame);
  }
  return out;
}

FrameMark MarkAt(int marker, const Eigen::Vector2d& position_m) {
  FrameMark mark;
  mark.marker = marker;
  mark.position_m = position_m;
  return mark;
}

}  // namespace octoarm::reconstruction::testing
