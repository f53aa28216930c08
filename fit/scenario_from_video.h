#pragma once
// The scenario a video starts (docs/fit.md, "The scenario a video starts"):
// the start frame's arm and the measured base motion after it, and the
// start itself, the last frame before the video's movement.

#include "compare/compare.h"
#include "core/analysis/bend.h"
#include "core/analysis/signal.h"
#include "core/scenario.h"
#include "core/trajectory.h"

namespace octoarm::fit {

// `rest` started from the video's frame at `start_s` (the first frame at or
// after it): the initial curvature is that frame's kappa(s) and its base
// angle initial.base_angle; the base motion prescribes the measured
// theta(0, t) and r(0, t) of every later frame (relative to that frame's
// base, so it starts at the origin), low-passed by `base_filter` (zero
// phase; as measured when the frame rate is too low for it); the duration
// reaches the last frame
// and frames are output at the video's frame interval. Simulation time 0 is
// video time `start_s` of that frame. Throws InputError when no frame is at
// or after start_s.
Scenario ScenarioFromVideo(const ArmTrajectory& video, double start_s, Scenario rest,
                           const LowPassOptions& base_filter = {});

// The video's time of the frame ScenarioFromVideo starts from.
double StartFrameTime(const ArmTrajectory& video, double start_s);

// The time of the last frame at or before the onset of the video's movement
// (its bend-speed profile's threshold crossing, compare.h). Throws
// InputError when the video has no bend movement.
double MovementStartTime(const ArmTrajectory& video, const BendTrack& bend,
                         const compare::ComparisonOptions& options = {});

// The index of the frame StartFrameTime names; throws InputError when no
// frame is at or after start_s.
int StartFrameIndex(const ArmTrajectory& video, double start_s);

// The video's bend-speed profile; throws InputError saying why the video
// has no movement to fit.
compare::SpeedProfile VideoMovement(const BendTrack& bend, const compare::ComparisonOptions& options);

}  // namespace octoarm::fit
