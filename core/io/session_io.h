#pragma once
// Session folders and marker files (SPEC.md): strict validation of
// session.json, and markers.csv in the simple layout (`frame,marker,x_px,y_px`)
// or the DeepLabCut layout (scorer/bodyparts/coords header rows).

#include <Eigen/Core>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/session.h"

namespace octoarm::io {

inline constexpr char kSessionSchema[] = "octoarm.session/1";

// Reads SESSION/session.json, checks every field and that the files it names
// exist. Throws InputError naming the file and the JSON path.
Session LoadSession(const std::string& folder);

// Reads a marker file in either layout. Throws InputError naming the file and line.
MarkerTable LoadMarkers(const std::string& path);

// The warning for marker ids of `marks` beyond the session's
// marker_arclengths (when it lists any): their marks guide the tracking but
// stay out of the reconstruction. Empty when every id has its arc length.
std::string MarkersWithoutArclength(const Session& session, const MarkerTable& marks);

// The resolved session, in the file layout; unset fields are null.
nlohmann::json SessionToJson(const Session& session);

// Writes FOLDER/session.json atomically as a person writes one: paths as
// given (relative to the folder), unset optional fields left out. Written
// last by whoever makes a session: its presence means the folder is complete.
void WriteSessionFile(const std::filesystem::path& folder, const Session& session);

// The marks of a marker file: per frame, per marker id, a position or
// nothing (a missing mark).
using MarkGrid = std::vector<std::vector<std::optional<Eigen::Vector2d>>>;
enum class MarkerLayout { kSimple, kDeepLabCut };
// markers.csv in either layout, positions to 1e-4 px. The simple layout
// writes a missing mark as a row with empty x_px, y_px; DeepLabCut's as
// empty x, y and likelihood cells (likelihood 1 where marked).
std::string MarkersCsv(const MarkGrid& marks, MarkerLayout layout);

}  // namespace octoarm::io
