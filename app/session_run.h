#pragma once
// The video side of a session for the commands: reading its inputs once,
// provenance records, and tracking with tracking.json and overlay.mp4
// written into the output folder. Shared by `track`, `reconstruct` (which
// tracks first when tracking.json is missing) and later `run`.

#include <filesystem>
#include <optional>
#include <vector>

#include "core/centerline.h"
#include "core/io/output_writer.h"
#include "core/scenario.h"
#include "core/session.h"

namespace octoarm::app {

struct SessionInputs {
  Session session;
  std::optional<MarkerTable> marks;
  std::vector<io::InputRecord> records;  // session.json, video, markers, background.
};

// Loads and validates SESSION (session.json, markers). Throws InputError.
SessionInputs LoadSessionInputs(const std::string& folder);

// Tracks the session, writes `out/tracking.json` (and `out/overlay.mp4`
// unless `overlay` is false) and returns the track.
CenterlineTrack TrackSession(const SessionInputs& inputs, const std::filesystem::path& out, bool overlay, bool quiet);

// The arm model for reconstruction: the rod of the session's scenario when
// `simulation` names a scenario file, else Table I; its length is the
// session's arm_length either way.
RodParameters SessionRod(const Session& session);

}  // namespace octoarm::app
