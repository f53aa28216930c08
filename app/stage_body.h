#pragma once
// What a stage's output file is made of: its fields as a JSON tree, and its
// frames (the arm over time, or the tracked centerlines) written straight
// from the stage's result, so that a long run's frames never exist as one
// JSON tree.

#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "core/centerline.h"
#include "core/frame_sequence.h"
#include "core/io/trajectory_io.h"
#include "core/trajectory.h"

namespace octoarm::app {

struct StageBody {
  StageBody() = default;
  // A body of fields only (comparison.json).
  StageBody(nlohmann::json body) : fields(std::move(body)) {}  // NOLINT(google-explicit-constructor)

  nlohmann::json fields = nlohmann::json::object();
  std::optional<ArmFrames> arm;                      // unset: no `frames` of the arm.
  std::vector<io::FrameMember> frame_members;        // beside each frame's own members.
  const std::vector<int>* frame_index = nullptr;     // the tables' `frame` column.
  std::optional<FrameSequence<TrackedFrame>> track;  // tracking.json's `frames`.
};

}  // namespace octoarm::app
