#include "core/analysis/bend.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>

#include "core/check.h"
#include "core/polyline.h"
#include "core/statistics.h"

namespace octoarm {
namespace {

// Interior local maxima of |kappa| that make a bend of their own, as arc
// lengths: at least `floor` high and standing above the col towards any
// higher peak (topographic prominence) by at least `prominence_fraction`
// of the frame's highest one, which always counts. A wiggle on the flat
// top of one bend is not a second bend.
std::vector<double> LocalPeaks(const std::vector<double>& s, const std::vector<double>& kappa, double floor,
                               double prominence_fraction) {
  std::vector<double> peaks;
  const std::size_t n = kappa.size();
  double highest = 0.0;
  for (std::size_t i = 1; i + 1 < n; ++i) highest = std::max(highest, std::abs(kappa[i]));
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double k = std::abs(kappa[i]);
    if (k < std::abs(kappa[i - 1]) || k <= std::abs(kappa[i + 1])) continue;
    // The lowest |kappa| on the way to higher ground in one direction (-1:
    // there is none that way); the col is the higher of the two.
    auto col_towards = [&](long step) {
      double low = k;
      for (long j = static_cast<long>(i) + step; j >= 0 && j < static_cast<long>(n); j += step) {
        if (std::abs(kappa[j]) > k) return low;
        low = std::min(low, std::abs(kappa[j]));
      }
      return -1.0;
    };
    const double col = std::max(col_towards(-1), col_towards(+1));
    if (col < 0 || (k >= floor && k - col >= prominence_fraction * highest)) peaks.push_back(s[i]);
  }
  return peaks;
}

double Nearest(const std::vector<double>& candidates, double s) {
  double best = candidates.front();
  for (double c : candidates) {
    if (std::abs(c - s) < std::abs(best - s)) best = c;
  }
  return best;
}

// A least-squares line through the samples of a series around each one:
// its value and slope there. The window holds `half_window` samples on
// either side; near an end of the series it keeps its
// length and shifts inwards (Savitzky-Golay end handling), so the end
// frames are estimated from as many samples as the inner ones instead of
// the few one-sided ones, whose noise the zero-phase filter's end padding
// (odd reflection about the end sample) would carry into the profile. A
// series shorter than the window gets one line through all of it.
// half_window 0: each sample as it is, the slope a difference to the
// neighbours (central inside, one-sided at the ends).
struct LineFit {
  std::vector<double> value, slope;
};

LineFit LocalLineFit(const std::vector<double>& t, const std::vector<double>& v, std::size_t half_window) {
  const std::size_t n = v.size();
  LineFit fit{v, std::vector<double>(n, 0.0)};
  if (n < 2) return fit;
  const std::size_t length = std::min(n, 2 * half_window + 1);
  for (std::size_t j = 0; j < n; ++j) {
    if (half_window == 0) {
      // The neighbours only: the sample stays, the slope is their difference.
      const std::size_t lo = j == 0 ? 0 : j - 1, hi = j + 1 == n ? n - 1 : j + 1;
      fit.slope[j] = t[hi] > t[lo] ? (v[hi] - v[lo]) / (t[hi] - t[lo]) : 0.0;
      continue;
    }
    const std::size_t a = std::min(j > half_window ? j - half_window : 0, n - length);
    const std::size_t b = a + length - 1;
    double mean_t = 0, mean_v = 0;
    for (std::size_t i = a; i <= b; ++i) mean_t += t[i], mean_v += v[i];
    mean_t /= static_cast<double>(length);
    mean_v /= static_cast<double>(length);
    double stt = 0, stv = 0;
    for (std::size_t i = a; i <= b; ++i) {
      stt += (t[i] - mean_t) * (t[i] - mean_t);
      stv += (t[i] - mean_t) * (v[i] - mean_v);
    }
    fit.slope[j] = stt > 0 ? stv / stt : 0.0;
    fit.value[j] = mean_v + fit.slope[j] * (t[j] - mean_t);
  }
  return fit;
}

// The zero-phase low-pass of a series sampled at the frames' median step;
// nullopt (with the reason) when the frame rate is too low for the cutoff.
std::optional<std::vector<double>> FilterSeries(const std::vector<double>& t, const std::vector<double>& v,
                                                const LowPassOptions& filter, std::string* reason) {
  if (v.size() < 2) return v;
  const double rate = 1.0 / MedianStep(t);
  if (!(filter.cutoff_hz < rate / 2)) {
    *reason = "a " + FormatNumber(filter.cutoff_hz) + " Hz low-pass needs more than " +
              FormatNumber(2 * filter.cutoff_hz) + " frames per second, got " + FormatNumber(rate);
    return std::nullopt;
  }
  return LowPassZeroPhase(v, rate, filter);
}

// Material velocity at arc length s in `frame`, one of `frames`: its own
// vx/vy when present, else the central difference between the frames
// before and after it (the frame itself at either end of the series).
Eigen::Vector2d MaterialVelocity(const std::vector<double>& grid, const ArmFrame& before, const ArmFrame& frame,
                                 const ArmFrame& after, std::size_t frames, double s) {
  if (!frame.vx_m_per_s.empty()) {
    return {InterpolateLinear(grid, frame.vx_m_per_s, s), InterpolateLinear(grid, frame.vy_m_per_s, s)};
  }
  if (frames < 2) return Eigen::Vector2d::Zero();
  const double dt = after.t_s - before.t_s;
  return {(InterpolateLinear(grid, after.x_m, s) - InterpolateLinear(grid, before.x_m, s)) / dt,
          (InterpolateLinear(grid, after.y_m, s) - InterpolateLinear(grid, before.y_m, s)) / dt};
}

// Replays `arm` calling visit(k, before, frame, after) with each frame and
// its neighbours as MaterialVelocity takes them. The two frames kept hold
// what MaterialVelocity reads only.
template <typename Visit>
void ForEachWithNeighbours(const ArmFrames& arm, const Visit& visit) {
  const std::size_t n = arm.frames.size();
  std::array<ArmFrame, 2> kept;  // frame j in kept[j % 2].
  arm.frames.ForEach([&](std::size_t m, const ArmFrame& frame) {
    if (m >= 1) {
      const ArmFrame& previous = kept[(m - 1) % 2];
      visit(m - 1, m >= 2 ? kept[m % 2] : previous, previous, frame);
    }
    ArmFrame& slot = kept[m % 2];
    slot.t_s = frame.t_s;
    slot.x_m = frame.x_m;
    slot.y_m = frame.y_m;
    slot.vx_m_per_s = frame.vx_m_per_s;
    slot.vy_m_per_s = frame.vy_m_per_s;
  });
  if (n == 0) return;
  const ArmFrame& last = kept[(n - 1) % 2];
  visit(n - 1, n >= 2 ? kept[n % 2] : last, last, last);
}

}  // namespace

namespace {

// The peak's height: the value of the parabola through node `best` and its
// neighbours at its vertex (clamped to half a spacing either side).
double PeakHeight(const std::vector<double>& kappa, std::size_t best) {
  const double left = std::abs(kappa[best - 1]), mid = std::abs(kappa[best]), right = std::abs(kappa[best + 1]);
  const double curvature = left - 2 * mid + right;
  // Vertex of the parabola through the three samples, in units of the local spacing.
  const double offset = std::clamp(curvature < 0 ? 0.5 * (left - right) / curvature : 0.0, -0.5, 0.5);
  return mid - 0.25 * (left - right) * offset;
}

// One end of a peak's region, walking from its maximum by `step` nodes.
struct RegionEnd {
  std::size_t node;
  bool crossing;  // the region ends between `node` and the next one out, where the threshold is crossed.
};

// The bend point of the peak whose maximum is node `best`: the centroid of
// the cap of sign(kappa[best]) * kappa above `region_fraction` of
// |kappa[best]|, over the contiguous region around `best` where it stands at
// or above that threshold, kappa linear between nodes. The region ends where
// kappa falls below the threshold (at the linear crossing), at an end node
// of the arm, or at the col (the lowest node) before a node higher than the
// maximum (a higher peak the core rule passed over).
CurvaturePeak PeakAt(const std::vector<double>& s_m, const std::vector<double>& kappa, std::size_t best,
                     double region_fraction) {
  const double sign = kappa[best] < 0 ? -1.0 : 1.0;
  const double threshold = region_fraction * std::abs(kappa[best]);
  const auto above = [&](std::size_t i) { return sign * kappa[i] - threshold; };
  const auto end_towards = [&](int step) {
    std::size_t end = best, col = best;
    for (std::size_t j = best + step; j < kappa.size(); j += step) {  // wraps past 0 to a huge j.
      if (above(j) < 0) return RegionEnd{end, true};
      if (above(j) > above(best)) return RegionEnd{col, false};
      end = j;
      if (above(j) < above(col)) col = j;
    }
    return RegionEnd{end, false};
  };
  const RegionEnd lo = end_towards(-1), hi = end_towards(+1);
  // The cap's corners: the crossings and the nodes between them.
  std::vector<std::pair<double, double>> cap;  // (s, height above the threshold)
  const auto crossing = [&](std::size_t inside, std::size_t outside) {
    const double w = above(inside) / (above(inside) - above(outside));
    return std::pair{s_m[inside] + w * (s_m[outside] - s_m[inside]), 0.0};
  };
  if (lo.crossing) cap.push_back(crossing(lo.node, lo.node - 1));
  for (std::size_t i = lo.node; i <= hi.node; ++i) cap.push_back({s_m[i], above(i)});
  if (hi.crossing) cap.push_back(crossing(hi.node, hi.node + 1));
  // Area and first moment of the piecewise linear cap, exact per piece.
  double area = 0.0, moment = 0.0;
  for (std::size_t j = 1; j < cap.size(); ++j) {
    const auto [u, a] = cap[j - 1];
    const auto [v, b] = cap[j];
    area += 0.5 * (v - u) * (a + b);
    moment += (v - u) / 6 * (u * (2 * a + b) + v * (a + 2 * b));
  }
  return {area > 0 ? moment / area : s_m[best], sign * PeakHeight(kappa, best), best};
}

// The highest interior local maximum of |kappa| at least `edge_fraction` of
// the arm's length from either end.
std::optional<std::size_t> HighestCoreMaximum(const std::vector<double>& s_m, const std::vector<double>& kappa,
                                              double edge_fraction) {
  const std::size_t n = kappa.size();
  const double margin = edge_fraction * (s_m.back() - s_m.front());
  std::optional<std::size_t> best;
  for (std::size_t i = 1; i + 1 < n; ++i) {
    if (s_m[i] < s_m.front() + margin || s_m[i] > s_m.back() - margin) continue;
    const double k = std::abs(kappa[i]);
    if (k < std::abs(kappa[i - 1]) || k <= std::abs(kappa[i + 1]) || k == 0.0) continue;
    if (!best || k > std::abs(kappa[*best])) best = i;
  }
  return best;
}

// The largest |kappa| among interior nodes; nullopt when it sits at an end node.
std::optional<std::size_t> InteriorMaximum(const std::vector<double>& kappa) {
  const std::size_t n = kappa.size();
  if (n < 3) return std::nullopt;
  std::size_t best = 0;
  for (std::size_t i = 1; i < n; ++i) {
    if (std::abs(kappa[i]) > std::abs(kappa[best])) best = i;
  }
  if (best == 0 || best == n - 1) return std::nullopt;
  return best;
}

// FrameBendPeak with the frame's core maximum already found.
std::optional<CurvaturePeak> BendPeakGivenCore(const std::vector<double>& s_m, const std::vector<double>& kappa,
                                               std::optional<std::size_t> core, double min_core_kappa_per_m,
                                               double region_fraction) {
  if (!core || std::abs(kappa[*core]) < min_core_kappa_per_m) core = InteriorMaximum(kappa);
  if (!core) return std::nullopt;
  return PeakAt(s_m, kappa, *core, region_fraction);
}

}  // namespace

std::optional<CurvaturePeak> InteriorCurvaturePeak(const std::vector<double>& s_m, const std::vector<double>& kappa,
                                                   const BendOptions& options) {
  options.Check();
  const std::optional<std::size_t> best = InteriorMaximum(kappa);
  if (!best) return std::nullopt;
  return PeakAt(s_m, kappa, *best, options.peak_region_fraction);
}

std::optional<CurvaturePeak> FrameBendPeak(const std::vector<double>& s_m, const std::vector<double>& kappa,
                                           double min_core_kappa_per_m, const BendOptions& options) {
  options.Check();
  if (kappa.size() < 3) return std::nullopt;
  return BendPeakGivenCore(s_m, kappa, HighestCoreMaximum(s_m, kappa, options.edge_fraction), min_core_kappa_per_m,
                           options.peak_region_fraction);
}

void BendOptions::Check(const OptionsCheck& check) const {
  check.NonNegative("line_fit_half_window_periods", line_fit_half_window_periods)
      .Within("min_peak_fraction", min_peak_fraction, 0, 1)
      .Require(edge_fraction >= 0 && edge_fraction < 0.5, "edge_fraction", edge_fraction, "in [0, 0.5)")
      .Between("onset_fraction", onset_fraction, 0, 1)
      .Between("peak_region_fraction", peak_region_fraction, 0, 1);
}

namespace {

// Each frame's bend (FrameBendPeak), and the largest of the series: the
// scale for "is there a bend".
struct FramePeaks {
  std::vector<char> has_peak;
  std::vector<double> s, kappa;
  std::vector<double> node_s;  // the grid node of the peak's maximum: what the local maxima are matched to.
  double largest = 0.0;
};
FramePeaks FindFramePeaks(const ArmFrames& arm, const BendOptions& options) {
  const std::vector<double>& grid = arm.s_m;
  const std::size_t frames = arm.frames.size();
  // Each frame's core maximum, and the scale of a real bend: the largest of them.
  std::vector<std::optional<std::size_t>> core(frames);
  double largest_core = 0.0;
  arm.frames.ForEach([&](std::size_t k, const ArmFrame& frame) {
    const std::vector<double>& kappa = frame.kappa_per_m;
    if (kappa.size() < 3) return;
    core[k] = HighestCoreMaximum(grid, kappa, options.edge_fraction);
    if (core[k]) largest_core = std::max(largest_core, std::abs(kappa[*core[k]]));
  });
  FramePeaks peaks{std::vector<char>(frames, 0), std::vector<double>(frames, 0.0), std::vector<double>(frames, 0.0),
                   std::vector<double>(frames, 0.0)};
  arm.frames.ForEach([&](std::size_t k, const ArmFrame& frame) {
    const std::vector<double>& kappa = frame.kappa_per_m;
    if (kappa.size() < 3) return;
    const std::optional<CurvaturePeak> peak =
        BendPeakGivenCore(grid, kappa, core[k], options.min_peak_fraction * largest_core, options.peak_region_fraction);
    if (!peak) return;
    peaks.has_peak[k] = 1;
    peaks.s[k] = peak->s_m;
    peaks.kappa[k] = peak->kappa_per_m;
    peaks.node_s[k] = grid[peak->node];
    peaks.largest = std::max(peaks.largest, std::abs(peak->kappa_per_m));
  });
  return peaks;
}

// Where a frame's bend sits: what its segment's line fits take.
struct PeakPlace {
  double t_s = 0.0;
  double x_m = 0.0, y_m = 0.0;            // the peak's lab position.
  double base_x_m = 0.0, base_y_m = 0.0;  // the frame's base (s = 0).
};

// The segment of every frame (-1: no bend): frame k+1 continues frame k when
// each peak is the other frame's local maximum nearest to it (mutual nearest
// neighbours); and where the bend of each frame in a segment sits. Returns
// the number of segments.
int AssignSegments(const ArmFrames& arm, const FramePeaks& peaks, const BendOptions& options,
                   std::vector<int>& segment_of, std::vector<PeakPlace>& places) {
  const std::vector<double>& grid = arm.s_m;
  const std::size_t frames = arm.frames.size();
  const double floor = options.min_peak_fraction * peaks.largest;
  segment_of.assign(frames, -1);
  places.assign(frames, {});
  int segments = 0;
  const double tolerance = 1.0001 * (grid.back() - grid.front()) / static_cast<double>(grid.size() - 1);
  std::vector<double> bends, previous_bends;  // this frame's and the previous frame's bends (LocalPeaks).
  arm.frames.ForEach([&](std::size_t k, const ArmFrame& frame) {
    bends = LocalPeaks(grid, frame.kappa_per_m, floor, options.min_peak_fraction);
    if (peaks.has_peak[k] && std::abs(peaks.kappa[k]) >= floor) {
      bool continues = false;
      if (k > 0 && segment_of[k - 1] >= 0 && !bends.empty() && !previous_bends.empty()) {
        const double forward = Nearest(bends, peaks.node_s[k - 1]);
        const double backward = Nearest(previous_bends, peaks.node_s[k]);
        continues =
            std::abs(forward - peaks.node_s[k]) <= tolerance && std::abs(backward - peaks.node_s[k - 1]) <= tolerance;
      }
      segment_of[k] = continues ? segment_of[k - 1] : segments++;
      const Eigen::Vector2d place = PointAtArclength(grid, frame, peaks.s[k]);
      places[k] = {frame.t_s, place.x(), place.y(), frame.x_m.front(), frame.y_m.front()};
    }
    std::swap(bends, previous_bends);
  });
  return segments;
}

// One segment's bend point (line fit of the peaks), speeds and low-passes.
struct SegmentTrack {
  std::vector<double> t, s_peak, kappa, speed, material, relative_speed, relative_material;
  LineFit s, x, y;
  std::vector<double> filtered, material_filtered, relative_filtered, relative_material_filtered;
};

// A segment's line fits and bend point speeds; the material speeds are
// left for SetMaterialSpeeds (sized, zero).
SegmentTrack FitSegment(const FramePeaks& peaks, const std::vector<PeakPlace>& places,
                        const std::vector<std::size_t>& members, const BendOptions& options) {
  SegmentTrack track;
  std::vector<double> x_peak, y_peak, x_relative, y_relative;
  for (std::size_t k : members) {
    const PeakPlace& place = places[k];
    track.t.push_back(place.t_s);
    track.s_peak.push_back(peaks.s[k]);
    x_peak.push_back(place.x_m);
    y_peak.push_back(place.y_m);
    x_relative.push_back(x_peak.back() - place.base_x_m);
    y_relative.push_back(y_peak.back() - place.base_y_m);
    track.kappa.push_back(peaks.kappa[k]);
  }
  // The window in frames: the nearest whole number to the half-width over
  // the frame step (3 at 30 frames/s and at 29.97).
  const std::size_t window = static_cast<std::size_t>(
      std::lround(options.line_fit_half_window_periods / options.filter.cutoff_hz / MedianStep(track.t)));
  track.s = LocalLineFit(track.t, track.s_peak, window);
  track.x = LocalLineFit(track.t, x_peak, window);
  track.y = LocalLineFit(track.t, y_peak, window);
  const LineFit x_base = LocalLineFit(track.t, x_relative, window), y_base = LocalLineFit(track.t, y_relative, window);
  for (std::size_t j = 0; j < track.t.size(); ++j) {
    track.speed.push_back(std::hypot(track.x.slope[j], track.y.slope[j]));
    track.relative_speed.push_back(std::hypot(x_base.slope[j], y_base.slope[j]));
  }
  track.material.assign(track.t.size(), 0.0);
  track.relative_material.assign(track.t.size(), 0.0);
  return track;
}

// The material speed at each segment frame's bend point, lab and base-relative:
// one pass over the frames for all segments. position[k]: frame k's place
// in its segment; segments[id] unset for a segment too short to track.
void SetMaterialSpeeds(const ArmFrames& arm, const std::vector<int>& segment_of,
                       const std::vector<std::size_t>& position, std::vector<std::optional<SegmentTrack>>& segments) {
  const std::vector<double>& grid = arm.s_m;
  const std::size_t n = arm.frames.size();
  ForEachWithNeighbours(arm, [&](std::size_t k, const ArmFrame& before, const ArmFrame& frame, const ArmFrame& after) {
    if (segment_of[k] < 0 || !segments[segment_of[k]]) return;
    SegmentTrack& track = *segments[segment_of[k]];
    const std::size_t j = position[k];
    const Eigen::Vector2d material = MaterialVelocity(grid, before, frame, after, n, track.s.value[j]);
    track.material[j] = material.norm();
    track.relative_material[j] = (material - MaterialVelocity(grid, before, frame, after, n, grid.front())).norm();
  });
}

// The segment's speeds low-passed; false (with the reason) when the frame
// rate is too low for the filter.
bool FilterSegment(const BendOptions& options, SegmentTrack& track, std::string* reason) {
  // Every series filtered alike; one that cannot be means none can (the frame rate).
  for (auto [series, filtered] : {std::pair{&track.speed, &track.filtered},
                                  {&track.material, &track.material_filtered},
                                  {&track.relative_speed, &track.relative_filtered},
                                  {&track.relative_material, &track.relative_material_filtered}}) {
    std::optional<std::vector<double>> low_pass = FilterSeries(track.t, *series, options.filter, reason);
    if (!low_pass) return false;
    *filtered = std::move(*low_pass);
  }
  return true;
}

// The main segment's peak of the filtered speed, and the movement's onset
// and end around it.
void SetMainSegment(const SegmentTrack& segment, int id, double onset_fraction, BendTrack& track) {
  const std::vector<double>& filtered = segment.filtered;
  const std::size_t peak =
      static_cast<std::size_t>(std::max_element(filtered.begin(), filtered.end()) - filtered.begin());
  track.main_segment = id;
  track.peak_speed_m_per_s = filtered[peak];
  track.peak_time_s = segment.t[peak];
  const double threshold = onset_fraction * filtered[peak];
  std::size_t onset = peak, end = peak;
  while (onset > 0 && filtered[onset - 1] >= threshold) --onset;
  while (end + 1 < filtered.size() && filtered[end + 1] >= threshold) ++end;
  track.onset_time_s = segment.t[onset];
  track.end_time_s = segment.t[end];
}

void AppendSegment(const SegmentTrack& segment, int id, BendTrack& track) {
  for (std::size_t j = 0; j < segment.t.size(); ++j) {
    track.t_s.push_back(segment.t[j]);
    track.s_m.push_back(segment.s.value[j]);
    track.s_peak_m.push_back(segment.s_peak[j]);
    track.x_m.push_back(segment.x.value[j]);
    track.y_m.push_back(segment.y.value[j]);
    track.kappa_per_m.push_back(segment.kappa[j]);
    track.segment.push_back(id);
    track.speed_m_per_s.push_back(segment.speed[j]);
    track.speed_filtered_m_per_s.push_back(segment.filtered[j]);
    track.arclength_speed_m_per_s.push_back(segment.s.slope[j]);
    track.material_speed_m_per_s.push_back(segment.material[j]);
    track.material_speed_filtered_m_per_s.push_back(segment.material_filtered[j]);
    track.base_relative_speed_m_per_s.push_back(segment.relative_speed[j]);
    track.base_relative_speed_filtered_m_per_s.push_back(segment.relative_filtered[j]);
    track.base_relative_material_speed_m_per_s.push_back(segment.relative_material[j]);
    track.base_relative_material_speed_filtered_m_per_s.push_back(segment.relative_material_filtered[j]);
  }
}

}  // namespace

BendTrack TrackBend(const ArmFrames& arm, const BendOptions& options) {
  options.Check();
  BendTrack track;
  const FramePeaks peaks = FindFramePeaks(arm, options);
  if (peaks.largest == 0.0) {
    track.reason = "no frame has an interior curvature peak";
    return track;
  }
  std::vector<int> segment_of;
  std::vector<PeakPlace> places;
  const int segments = AssignSegments(arm, peaks, options, segment_of, places);
  std::vector<std::vector<std::size_t>> members(segments);
  std::vector<std::size_t> position(segment_of.size(), 0);
  for (std::size_t k = 0; k < segment_of.size(); ++k) {
    if (segment_of[k] < 0) continue;
    position[k] = members[segment_of[k]].size();
    members[segment_of[k]].push_back(k);
  }
  // Speeds within each segment of at least two frames; the main segment has the most.
  std::vector<std::optional<SegmentTrack>> fitted(segments);
  for (int id = 0; id < segments; ++id) {
    if (members[id].size() >= 2) fitted[id] = FitSegment(peaks, places, members[id], options);
  }
  SetMaterialSpeeds(arm, segment_of, position, fitted);
  int next_id = 0;
  std::size_t main_length = 0;
  for (int id = 0; id < segments; ++id) {
    if (!fitted[id]) continue;
    SegmentTrack& segment = *fitted[id];
    if (!FilterSegment(options, segment, &track.reason)) {
      BendTrack unfiltered;
      unfiltered.reason = track.reason;
      unfiltered.skipped = true;
      return unfiltered;
    }
    if (members[id].size() > main_length) {
      main_length = members[id].size();
      SetMainSegment(segment, next_id, options.onset_fraction, track);
    }
    AppendSegment(segment, next_id++, track);
  }
  if (track.main_segment < 0) track.reason = "no bend lasts two frames";
  return track;
}

BendTrack TrackBend(const ArmTrajectory& trajectory, const BendOptions& options) {
  return TrackBend(ArmFrames::Of(trajectory), options);
}

BendTrack TrackFilmedBend(const ArmTrajectory& trajectory, const std::vector<double>& times_s,
                          const BendOptions& options) {
  return TrackBend(FilmedAt(trajectory, times_s), options);
}

PointSpeedSeries MaterialSpeedAt(const ArmTrajectory& trajectory, const std::vector<double>& s_m,
                                 const LowPassOptions& filter) {
  PointSpeedSeries series;
  const std::vector<ArmFrame>& frames = trajectory.frames;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    series.t_s.push_back(trajectory.frames[k].t_s);
    series.s_m.push_back(s_m[k]);
    const std::size_t before = k == 0 ? 0 : k - 1, after = k + 1 == frames.size() ? frames.size() - 1 : k + 1;
    series.speed_m_per_s.push_back(
        MaterialVelocity(trajectory.s_m, frames[before], frames[k], frames[after], frames.size(), s_m[k]).norm());
  }
  std::optional<std::vector<double>> filtered = FilterSeries(series.t_s, series.speed_m_per_s, filter, &series.reason);
  if (filtered) series.speed_filtered_m_per_s = std::move(*filtered);
  return series;
}

}  // namespace octoarm
