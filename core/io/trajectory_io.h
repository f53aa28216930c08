#pragma once
// JSON layout of arm trajectories and bend tracks, shared by
// simulation.json and reconstruction.json (SPEC.md, "Outputs").

#include <cstddef>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/analysis/bend.h"
#include "core/io/output_writer.h"
#include "core/trajectory.h"

namespace octoarm::io {

// A member of every frame beside the arm's own (a reconstruction's index,
// say): its key, and what appends the JSON text of its value in frame k
// (non-integer numbers with the frames' significant digits).
struct FrameMember {
  std::string key;
  std::function<void(std::size_t frame, int significant_digits, std::string& out)> append;
};

// Appends the `frames` array as JSON text to `out`, straight from the
// frames as they are replayed, one at a time (a long recording's frames never exist as
// a JSON tree, nor as one text): each frame's t, x, y,
// theta, kappa; u, muscle_top, muscle_bottom when a control couple is
// present; s_bar and target when a target is present; and `extra`; keys in
// order and numbers as io::WriteJsonOutput writes them with
// `significant_digits`. Throws std::runtime_error naming frames[k].field[i]
// at a non-finite number.
void WriteFramesJson(const FrameSequence<ArmFrame>& frames, int significant_digits,
                     const std::vector<FrameMember>& extra, TextSink& out);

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
// The same, handing each frame and its position to `visit` as soon as it is
// parsed (a long recording's frames are never held whole); returns `s`.
std::vector<double> ReadTrajectoryFrames(const std::string& path,
                                         const std::function<void(ArmFrame&&, std::size_t)>& visit);

}  // namespace octoarm::io
