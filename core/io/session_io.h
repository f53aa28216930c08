#pragma once
// Session folders and marker files (SPEC.md): strict validation of
// session.json, and markers.csv in the simple layout (`frame,marker,x_px,y_px`)
// or the DeepLabCut layout (scorer/bodyparts/coords header rows).

#include <string>

#include <nlohmann/json.hpp>

#include "core/session.h"

namespace octoarm::io {

inline constexpr char kSessionSchema[] = "octoarm.session/1";

// Reads SESSION/session.json, checks every field and that the files it names
// exist. Throws InputError naming the file and the JSON path.
Session LoadSession(const std::string& folder);

// Reads a marker file in either layout. Throws InputError naming the file and line.
MarkerTable LoadMarkers(const std::string& path);

// The resolved session, in the file layout.
nlohmann::json SessionToJson(const Session& session);

}  // namespace octoarm::io
