#include "fit/scenario_from_video.h"

#include <string>
#include <vector>

#include "core/check.h"
#include "core/error.h"
#include "core/statistics.h"

namespace octoarm::fit {

int StartFrameIndex(const ArmTrajectory& video, double start_s) {
  for (std::size_t k = 0; k < video.frames.size(); ++k) {
    if (video.frames[k].t_s >= start_s - 1e-9) return static_cast<int>(k);
  }
  throw InputError("", "no reconstructed frame at or after the start time " + FormatNumber(start_s) + " s");
}

compare::SpeedProfile VideoMovement(const BendTrack& bend, const compare::ComparisonOptions& options) {
  std::optional<compare::SpeedProfile> profile = compare::ExtractProfile(bend, options);
  if (!profile) {
    throw InputError("", "the video has no bend movement to fit (" +
                             (bend.reason.empty() ? std::string("no bend segment of 3 or more frames") : bend.reason) +
                             ")");
  }
  return *profile;
}

double MovementStartTime(const ArmTrajectory& video, const BendTrack& bend, const compare::ComparisonOptions& options) {
  const double onset_s = VideoMovement(bend, options).onset_s;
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

}  // namespace octoarm::fit
