#pragma once
// tracking.json (SPEC.md): the tracked centerlines written by `octoarm
// track` and read back by `octoarm reconstruct`.

#include <nlohmann/json.hpp>
#include <string>

#include "core/centerline.h"

namespace octoarm::io {

// `fps` and `frames` (each: index, t, ok, reason when not ok, base_px and
// base_source (the frame's base and how it was found), centerline_px,
// centerline (metres, lab frame), markers_px and markers (metres), each mark
// {marker, x, y, likelihood}).
nlohmann::json TrackToJson(const CenterlineTrack& track);

// Reads a tracking.json back; throws InputError naming the file and JSON path.
CenterlineTrack LoadTrack(const std::string& path);

}  // namespace octoarm::io
