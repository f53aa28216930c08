#pragma once
// tracking.json (SPEC.md): the tracked centerlines written by `octoarm
// track` and read back by `octoarm reconstruct`.

#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "core/centerline.h"
#include "core/frame_sequence.h"
#include "core/io/output_writer.h"

namespace octoarm::io {

// `fps` and `frames` (each: index, t, ok, reason when not ok, base_px and
// base_source (the frame's base and how it was found), centerline_px,
// centerline (metres, lab frame), markers_px and markers (metres), each mark
// {marker, x, y, likelihood}).
nlohmann::json TrackToJson(const CenterlineTrack& track);
// One frame of `frames`.
nlohmann::json TrackedFrameToJson(const TrackedFrame& frame);
// Appends the `frames` array to `out` a frame at a time (a long recording's
// frames never exist as one JSON tree or text), as WriteJsonOutput writes it.
void WriteTrackFramesJson(const FrameSequence<TrackedFrame>& frames, TextSink& out);

// Reads a tracking.json back; throws InputError naming the file and JSON path.
CenterlineTrack LoadTrack(const std::string& path);
// The same, handing each frame to `frame` as soon as it is parsed (a long
// recording's track is never held whole, e.g. kept in a TrackedFrameSpool);
// returns the track's fps. The file's other fields are checked after its
// last frame.
double ReadTrackFrames(const std::string& path, const std::function<void(TrackedFrame&&)>& frame);

}  // namespace octoarm::io
