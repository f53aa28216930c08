#pragma once
// The bend point of an arm over time (paper Sec. VI-B): per frame the
// curvature peak (the centroid of its top, CurvaturePeak), the bend point
// as a short line fit of those peaks in time, its position and lab-frame
// speed, and the 1 Hz zero-phase low-pass of that speed. Shared by simulation (simulation.json)
// and reconstruction (reconstruction.json) so both sides are measured alike.
//
// The bend point is a geometric point: it can move faster than any material
// point, and it jumps when the bend leaves the tip, dissolves, or another
// bend takes over. A jump is never differentiated into a speed: the track
// splits into segments there, and speeds are computed within segments only.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "core/analysis/signal.h"
#include "core/check.h"
#include "core/trajectory.h"

namespace octoarm {

struct BendOptions {
  LowPassOptions filter;  // 1 Hz, 2nd order (the paper; the authors' filtfilt).
  // A frame has a bend when its interior curvature peak is at least this
  // fraction of the largest peak of the whole series (scale-free, so it
  // holds for any arm and any units of curvature). The same fraction tells
  // a second bend from a wiggle: another local maximum must stand above the
  // col between it and a higher one by this fraction of the frame's peak.
  double min_peak_fraction = 0.25;
  // The clamp and the free end bend the arm in ways of their own (a base
  // that turns puts a curvature spike at s = 0; a whipping tip one at
  // s = L). A frame's bend is its highest interior local maximum of
  // |kappa| farther than this fraction of the arm's length from either end,
  // when that reaches min_peak_fraction of the series' largest such peak;
  // only a frame without one takes its highest interior peak anywhere.
  double edge_fraction = 0.05;
  // Onset and end of the movement: where the filtered speed of the main
  // segment first rises above / last falls below this fraction of its peak.
  double onset_fraction = 0.1;
  // The bend point's position and velocity in each frame: the value and
  // slope of a line fitted to the frames' curvature peaks over this
  // fraction of the filter's cutoff period on either side, in whole frames
  // (0.1 at 1 Hz: +-0.1 s, +-3 frames at 30 frames/s; the window keeps its
  // length and shifts inwards at a segment's ends). Its smoothing lies far
  // above the cutoff, so the filtered profile keeps its shape, while a
  // frame's peak, which noise moves along a flat-topped bend, counts one in
  // seven, and the ends of a segment do not hang on one or two frames.
  // Below half a frame: the frames' own peaks and differences to the
  // neighbours.
  double line_fit_half_window_periods = 0.1;
  // Where a frame's curvature peak sits: the centroid of the peak's cap,
  // sign(kappa) kappa less this fraction of the largest |kappa|, over the
  // contiguous region around the maximum where that is >= 0 (kappa linear
  // between nodes; CurvaturePeak). A bend's curvature is flat-topped (about
  // 30 1/m over 2 cm, widened by a reconstruction's smoothing): its maximum,
  // and a parabola through it, sit wherever noise and the smoothing's skew
  // put them on the top, while the centroid of a whole peak does not move
  // under a symmetric smoothing, and the weight, zero at the region's ends,
  // lets a node enter or leave it without a step. Half the height keeps the
  // top and the shoulders, not the clamp's curvature or a neighbouring bend,
  // which lower fractions reach; higher ones approach the maximum and its
  // bias (docs/reconstruction.md, "The bend track"). In (0, 1).
  double peak_region_fraction = 0.5;

  // Throws InputError naming the field.
  void Check(const OptionsCheck& check = OptionsCheck("bend options")) const;
};

// One value per frame that has a bend and belongs to a segment of two or
// more frames, in time order.
struct BendTrack {
  std::vector<double> t_s;
  std::vector<double> s_m;       // arc length of the bend point (line fit, see BendOptions).
  std::vector<double> s_peak_m;  // the frame's own curvature peak (CurvaturePeak::s_m).
  // The bend point's lab position: the line fit of the peaks' lab positions,
  // so it may lie off the frame's centerline by the fit's residual.
  std::vector<double> x_m, y_m;
  std::vector<double> kappa_per_m;              // the frame's peak curvature (CurvaturePeak::kappa_per_m).
  std::vector<int> segment;                     // 0, 1, ...: a new id wherever the peak jumps.
  std::vector<double> speed_m_per_s;            // |d(x, y)/dt| of the bend point.
  std::vector<double> speed_filtered_m_per_s;   // zero-phase low-pass, per segment.
  std::vector<double> arclength_speed_m_per_s;  // ds/dt of the bend point.
  std::vector<double> material_speed_m_per_s;   // |r_t| of the material point at s_m.
  std::vector<double> material_speed_filtered_m_per_s;
  // The same two speeds with the base's translation removed: of (x, y) -
  // (x, y)(s = 0), and |r_t(s_m) - r_t(0)|. Equal to the lab ones while the
  // base stays put; what a comparison of a moving arm with a clamped one uses.
  std::vector<double> base_relative_speed_m_per_s;
  std::vector<double> base_relative_speed_filtered_m_per_s;
  std::vector<double> base_relative_material_speed_m_per_s;
  std::vector<double> base_relative_material_speed_filtered_m_per_s;

  // The main segment (most frames) and its filtered profile; files write
  // these as null when there is none.
  int main_segment = -1;  // -1: no bend was found; `reason` says why.
  double peak_speed_m_per_s = 0.0;
  double peak_time_s = 0.0;
  double onset_time_s = 0.0;
  double end_time_s = 0.0;
  std::string reason;  // why there is no main segment; empty when there is one.
  // The analysis could not run on these frames (their rate is too low for
  // the filter), as opposed to finding no bend in them.
  bool skipped = false;
};

// Tracks the bend over `trajectory`. Material velocities come from the
// frames' vx/vy when present, else from central differences in time. No
// bend, or a frame rate too low for the filter, is an outcome: an empty
// track with its `reason`. Throws InputError for bad options only.
// The frames are replayed a few times, one alive at a time (memory: a few
// numbers per frame).
BendTrack TrackBend(const ArmFrames& arm, const BendOptions& options = {});
BendTrack TrackBend(const ArmTrajectory& trajectory, const BendOptions& options = {});

// The bend as a video of `trajectory` filmed at `times_s` measures it: the
// frames FilmedAt those times (positions only), then TrackBend. synth
// measures truth.json so, and compare measures a simulation so, at the
// video's frame times: one measurement for the video, its truth and the
// model.
BendTrack TrackFilmedBend(const ArmTrajectory& trajectory, const std::vector<double>& times_s,
                          const BendOptions& options = {});

// The speed of the material point at arc length `s_m[k]` in frame k (for
// the simulation: s_bar, the authors' "bend velocity"), and its low-pass.
struct PointSpeedSeries {
  std::vector<double> t_s, s_m, speed_m_per_s;
  std::vector<double> speed_filtered_m_per_s;  // empty when the frame rate is too low for the filter...
  std::string reason;                          // ...and why.
};
PointSpeedSeries MaterialSpeedAt(const ArmTrajectory& trajectory, const std::vector<double>& s_m,
                                 const LowPassOptions& filter = {});

// A frame's curvature peak. Its place is the centroid of its cap (the
// region and weights of BendOptions::peak_region_fraction): on a symmetric
// peak its centre, on a skewed one the cap's centroid, which lies off the
// maximum towards the longer flank. A region cut by an end of the arm (a
// bend leaving the tip) is the part on the arm, so its centroid trails
// the maximum there.
struct CurvaturePeak {
  double s_m = 0.0;  // the centroid [m].
  // The peak's curvature, signed: the parabola through the maximum node and
  // its neighbours at its vertex (the height, not kappa at s_m).
  double kappa_per_m = 0.0;
  std::size_t node = 0;  // the grid node of the largest |kappa|.
};

// A frame's bend by the rule of BendOptions::edge_fraction: the peak of the
// highest interior local maximum of |kappa| in the arm's core, when it
// reaches `min_core_kappa_per_m`; else of the largest |kappa| among interior
// nodes; nullopt when that sits at an end node. Throws InputError for bad
// options.
std::optional<CurvaturePeak> FrameBendPeak(const std::vector<double>& s_m, const std::vector<double>& kappa,
                                           double min_core_kappa_per_m, const BendOptions& options = {});

// The peak of the largest |kappa| among interior nodes (no edge rule);
// nullopt when the largest |kappa| sits at an end node (no interior peak).
std::optional<CurvaturePeak> InteriorCurvaturePeak(const std::vector<double>& s_m, const std::vector<double>& kappa,
                                                   const BendOptions& options = {});

}  // namespace octoarm
