#pragma once
// Figures of the paper's kind: the arm at a few instants with its muscle
// activation, the target and the obstacles (Figs. 3 and 4a), as inline SVG
// (a tapered outline with the muscle coloured along one edge per element is
// a drawing, not a chart), and the curvature at those instants (a Vega-Lite
// plot, report.h's LinePlot).

#include <optional>
#include <string>
#include <vector>

#include "compare/report.h"
#include "core/scenario.h"
#include "core/trajectory.h"

namespace octoarm::compare {

// What one arm figure shows.
struct ArmScene {
  std::string title;
  const ArmTrajectory* arm = nullptr;
  RodParameters rod;  // the radius gamma(s) of the drawn outline.
  std::vector<Obstacle> obstacles;
  std::optional<TargetParameters> target;  // a point (where it is at each instant) or a direction.
  std::vector<double> times_s;             // the instants; each drawn at the nearest frame.
  // Further instants whose arms, not drawn, widen the bounds: snapshots of
  // one movement drawn one instant each then share their axes.
  std::vector<double> bounds_times_s;
};

// `count` instants evenly over the trajectory, first and last frame included.
std::vector<double> EvenInstants(const ArmTrajectory& arm, int count);

// The arm's outline at each instant, faint to solid in time, the couple u
// drawn in red along the side it bends the arm toward (kappa = -u / EI: the
// contracting longitudinal muscle, Remark 1), the target at each instant and
// the obstacles; equal axes in metres.
std::string ArmSnapshotsSvg(const ArmScene& scene);

// kappa(s) at the scene's instants, one line each.
std::string CurvatureSnapshotsPlot(const ArmScene& scene);

}  // namespace octoarm::compare
