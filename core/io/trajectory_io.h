#pragma once
// JSON layout of arm trajectories and bend tracks, shared by
// simulation.json and reconstruction.json (SPEC.md, "Outputs").

#include <nlohmann/json.hpp>
#include <string>

#include "core/analysis/bend.h"
#include "core/trajectory.h"

namespace octoarm::io {

// `s` and `frames` (each: t, x, y, theta, kappa; u, muscle_top,
// muscle_bottom when a control couple is present; s_bar and target when a
// target is present).
nlohmann::json TrajectoryToJson(const ArmTrajectory& trajectory);

// `bend`: t, s, x, y, kappa, segment, speed, speed_filtered,
// arclength_speed, material_speed, material_speed_filtered, and the main
// segment's peak_speed, peak_time, onset_time, end_time.
nlohmann::json BendToJson(const BendTrack& bend);

// Reads the `bend` object of a simulation.json or reconstruction.json.
// Throws InputError naming the file and JSON path.
BendTrack LoadBend(const std::string& path);

// Reads `s` and `frames` back from a simulation.json or reconstruction.json.
// Throws InputError naming the file and JSON path.
ArmTrajectory LoadTrajectory(const std::string& path);

}  // namespace octoarm::io
