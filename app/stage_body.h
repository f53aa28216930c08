#pragma once
// What a stage's output file is made of: its fields as a JSON tree, and the
// arm over time (`s` and `frames`) written straight from the trajectory, so
// that a long run's frames never exist as a JSON tree.

#include <nlohmann/json.hpp>
#include <vector>

#include "core/io/trajectory_io.h"
#include "core/trajectory.h"

namespace octoarm::app {

struct StageBody {
  StageBody() = default;
  // A body of fields only (tracking.json, comparison.json).
  StageBody(nlohmann::json body) : fields(std::move(body)) {}  // NOLINT(google-explicit-constructor)

  nlohmann::json fields = nlohmann::json::object();
  const ArmTrajectory* arm = nullptr;             // unset: no `s` and `frames`.
  std::vector<io::FrameMember> frame_members;     // beside each frame's own members.
  const std::vector<int>* frame_index = nullptr;  // the tables' `frame` column.
};

}  // namespace octoarm::app
