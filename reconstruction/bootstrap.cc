#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>

#include "core/polyline.h"
#include "core/random.h"
#include "reconstruction/reconstruction.h"

namespace octoarm::reconstruction {
namespace {

// A tracked point as the fit sees it: its nearest point on the fitted arm,
// the arm's tangent there, and the point's offset along tangent and normal.
struct FittedPoint {
  Eigen::Vector2d nearest, tangent;
  double along = 0.0, across = 0.0;
};

std::vector<FittedPoint> FittedPoints(const std::vector<Eigen::Vector2d>& points, const ArmFrame& arm) {
  Eigen::Matrix2Xd nodes(2, static_cast<Eigen::Index>(arm.x_m.size()));
  for (std::size_t i = 0; i < arm.x_m.size(); ++i) nodes.col(static_cast<Eigen::Index>(i)) << arm.x_m[i], arm.y_m[i];
  std::vector<FittedPoint> fitted;
  fitted.reserve(points.size());
  for (const Eigen::Vector2d& p : points) {
    const PolylineProjection projection = ProjectOntoPolyline(p, nodes);
    const Eigen::Index i = std::min<Eigen::Index>(projection.segment, nodes.cols() - 2);
    const Eigen::Vector2d tangent = (nodes.col(i + 1) - nodes.col(i)).normalized();
    const Eigen::Vector2d offset = p - projection.nearest;
    fitted.push_back(
        {projection.nearest, tangent, offset.dot(tangent), offset.y() * tangent.x() - offset.x() * tangent.y()});
  }
  return fitted;
}

// to += w from, element by element (equal sizes).
void AddScaled(std::vector<double>& to, const std::vector<double>& from, double w) {
  for (std::size_t i = 0; i < to.size(); ++i) to[i] += w * from[i];
}

// The fitted arm's frame-to-frame jitter: at each frame with two fitted
// frames at equal steps on either side, the fourth difference in time of
// every node's position, angle and curvature over sqrt(70), which has the
// variance and the shape along the arm of an error independent from frame
// to frame, while a smooth movement's share is (frame interval / its time
// scale)^4. It holds for the five frames of its stencil, from
// `first_s` to `last_s`.
struct JitterField {
  double first_s = 0.0, last_s = 0.0;
  std::vector<double> x_m, y_m, theta_rad, kappa_per_m;
};
std::vector<JitterField> Jitter(const ArmTrajectory& fitted) {
  static constexpr double kWeights[5] = {1, -4, 6, -4, 1};
  std::vector<JitterField> fields;
  const std::vector<ArmFrame>& f = fitted.frames;
  for (std::size_t t = 2; t + 2 < f.size(); ++t) {
    const double step = f[t].t_s - f[t - 1].t_s;
    bool even = true;
    for (std::size_t k = t - 2; k <= t + 2; ++k) {
      even = even && f[k].x_m.size() == f[t].x_m.size() && f[k].theta_rad.size() == f[t].theta_rad.size() &&
             f[k].kappa_per_m.size() == f[t].kappa_per_m.size();
      if (k < t + 2) even = even && std::abs(f[k + 1].t_s - f[k].t_s - step) <= 1e-6 * step;
    }
    if (!even) continue;
    JitterField field{f[t - 2].t_s,
                      f[t + 2].t_s,
                      std::vector<double>(f[t].x_m.size()),
                      std::vector<double>(f[t].y_m.size()),
                      std::vector<double>(f[t].theta_rad.size()),
                      std::vector<double>(f[t].kappa_per_m.size())};
    for (int d = 0; d < 5; ++d) {
      const ArmFrame& frame = f[t - 2 + static_cast<std::size_t>(d)];
      const double w = kWeights[d] / std::sqrt(70.0);
      AddScaled(field.x_m, frame.x_m, w);
      AddScaled(field.y_m, frame.y_m, w);
      AddScaled(field.theta_rad, frame.theta_rad, w);
      AddScaled(field.kappa_per_m, frame.kappa_per_m, w);
    }
    fields.push_back(std::move(field));
  }
  return fields;
}

// A jitter field for the frame at t_s, drawn among those whose stencil
// holds the frame (the tracking error grows and shrinks with the arm's
// speed and shape), or the nearest when none does.
const JitterField& JitterAt(const std::vector<JitterField>& fields, double t_s, std::mt19937_64& rng) {
  const double slack = 1e-9 + 1e-6 * std::abs(t_s);
  std::size_t first = fields.size(), count = 0, nearest = 0;
  double nearest_distance = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const double distance = std::max({0.0, fields[i].first_s - t_s, t_s - fields[i].last_s});
    if (distance <= slack) {
      if (count++ == 0) first = i;
    } else if (distance < nearest_distance) {
      nearest_distance = distance;
      nearest = i;
    }
  }
  // The fields are in time order: those holding t_s are consecutive.
  if (count == 0) return fields[nearest];
  return fields[first + std::min(count - 1, static_cast<std::size_t>(UnitDraw(rng) * static_cast<double>(count)))];
}

}  // namespace

BootstrapNoise BootstrapNoiseOf(const ReconstructionSummary& summary) {
  BootstrapNoise noise;
  noise.centerline_m = std::max(summary.centerline_noise_m.value_or(0.0), summary.fit_noise_m.value_or(0.0));
  if (summary.chi_c_points && summary.chi_c_hat_trace && *summary.chi_c_points > 0) {
    noise.residual_dof_fraction = 1.0 - *summary.chi_c_hat_trace / *summary.chi_c_points;
  }
  noise.mark_m = summary.mark_noise_m.value_or(0.0);
  return noise;
}

std::vector<BendTrack> BootstrapBendTracks(const CenterlineTrack& track, const ArmTrajectory& fitted,
                                           const RodParameters& rod, const std::vector<double>& marker_arclengths_m,
                                           const ReconstructionOptions& options, const BootstrapNoise& noise,
                                           int replicates, std::uint64_t seed,
                                           const std::function<void(int, int)>& progress) {
  ReconstructionOptions replicate_options = options;
  replicate_options.log_summary = false;
  std::map<long long, const ArmFrame*> fitted_at;
  for (const ArmFrame& frame : fitted.frames) fitted_at[std::llround(frame.t_s * 1e6)] = &frame;
  // The frames the fit used, each tracked point at its fitted place with
  // its residual, and each mark's fitted place.
  std::vector<std::size_t> used;
  std::vector<std::vector<FittedPoint>> points;
  std::vector<std::vector<Eigen::Vector2d>> mark_places;
  for (std::size_t i = 0; i < track.frames.size(); ++i) {
    const TrackedFrame& frame = track.frames[i];
    const auto arm = fitted_at.find(std::llround(frame.t_s * 1e6));
    if (!frame.ok || frame.centerline_m.size() < 2 || arm == fitted_at.end() || arm->second->x_m.size() < 2) continue;
    used.push_back(i);
    points.push_back(FittedPoints(frame.centerline_m, *arm->second));
    std::vector<Eigen::Vector2d> places;
    for (const FrameMark& mark : frame.marks) {
      const bool known = mark.marker >= 0 && static_cast<std::size_t>(mark.marker) < marker_arclengths_m.size();
      places.push_back(known ? PointAtArclength(fitted.s_m, *arm->second, marker_arclengths_m[mark.marker])
                             : mark.position_m);
    }
    mark_places.push_back(std::move(places));
  }
  const std::size_t frames = used.size();
  const double residual_spread = 1.0 / std::sqrt(std::clamp(noise.residual_dof_fraction, 1e-3, 1.0));
  const std::vector<JitterField> jitter = Jitter(fitted);
  std::vector<BendTrack> bends;
  bends.reserve(static_cast<std::size_t>(std::max(0, replicates)));
  for (int r = 0; r < replicates; ++r) {
    // One generator per replicate: replicate r is the same whatever else is drawn.
    std::mt19937_64 rng(seed + static_cast<std::uint64_t>(r));
    // The residuals of the frame `shift` later (circularly): the part of
    // the tracking error the fit does not take for the arm, with its shape
    // along the arm and from frame to frame.
    const std::size_t shift = frames > 1 ? 1 + static_cast<std::size_t>(UnitDraw(rng) * (frames - 1)) : 0;
    CenterlineTrack replicate = track;
    for (std::size_t k = 0; k < frames; ++k) {
      TrackedFrame& frame = replicate.frames[used[k]];
      const std::vector<FittedPoint>& at = points[k];
      const std::vector<FittedPoint>& from = points[(k + shift) % frames];
      for (std::size_t j = 0; j < at.size(); ++j) {
        const std::size_t source =
            at.size() > 1 ? static_cast<std::size_t>(std::lround(static_cast<double>(j) * (from.size() - 1) /
                                                                 static_cast<double>(at.size() - 1)))
                          : 0;
        const Eigen::Vector2d normal(-at[j].tangent.y(), at[j].tangent.x());
        frame.centerline_m[j] =
            at[j].nearest + residual_spread * (from[source].along * at[j].tangent + from[source].across * normal);
      }
      for (std::size_t m = 0; m < frame.marks.size(); ++m) {
        frame.marks[m].position_m =
            mark_places[k][m] + noise.mark_m * Eigen::Vector2d(GaussianDraw(rng), GaussianDraw(rng));
      }
    }
    // The part the fit takes for the arm, on its output: each frame moved
    // by a jitter field that holds it, signed at random.
    replicate_options.prior_draw = PriorDraw{rng(), noise.centerline_m};
    ArmTrajectory arm =
        Reconstruct(replicate, rod, marker_arclengths_m, std::nullopt, replicate_options).arm.Trajectory();
    for (ArmFrame& frame : arm.frames) {
      if (jitter.empty()) break;
      const JitterField& field = JitterAt(jitter, frame.t_s, rng);
      const double sign = UnitDraw(rng) < 0.5 ? -1.0 : 1.0;
      if (field.x_m.size() != frame.x_m.size() || field.theta_rad.size() != frame.theta_rad.size() ||
          field.kappa_per_m.size() != frame.kappa_per_m.size()) {
        continue;
      }
      AddScaled(frame.x_m, field.x_m, sign);
      AddScaled(frame.y_m, field.y_m, sign);
      AddScaled(frame.theta_rad, field.theta_rad, sign);
      AddScaled(frame.kappa_per_m, field.kappa_per_m, sign);
    }
    bends.push_back(TrackBend(arm, options.bend));
    if (progress) progress(r + 1, replicates);
  }
  return bends;
}

}  // namespace octoarm::reconstruction
