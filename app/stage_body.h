#pragma once
// What a stage's output file is made of: its fields as a JSON tree, and its
// frames (the arm over time, or the tracked centerlines) written straight
// from the stage's result, so that a long run's frames never exist as one
// JSON tree.

#include <nlohmann/json.hpp>
#include <vector>

#include "core/centerline.h"
#include "core/io/trajectory_io.h"
#include "core/trajectory.h"

namespace octoarm::app {

struct StageBody {
  StageBody() = default;
  // A body of fields only (comparison.json).
  StageBody(nlohmann::json body) : fields(std::move(body)) {}  // NOLINT(google-explicit-constructor)

  nlohmann::json fields = nlohmann::json::object();
  const ArmTrajectory* arm = nullptr;             // unset: no `s` and `frames`.
  std::vector<io::FrameMember> frame_members;     // beside each frame's own members.
  const std::vector<int>* frame_index = nullptr;  // the tables' `frame` column.
  const CenterlineTrack* track = nullptr;         // tracking.json's `frames`.
};

}  // namespace octoarm::app
