#include "core/io/session_io.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "core/error.h"
#include "core/io/csv_fields.h"
#include "core/io/json_reader.h"
#include "core/io/output_writer.h"
#include "core/limits.h"

namespace fs = std::filesystem;

namespace octoarm::io {
namespace {

// A path named by session.json, resolved against the session folder; it must exist.
std::string ResolveExisting(const JsonValue& value, const fs::path& folder) {
  const std::string written = value.String();
  if (written.empty()) value.Fail("empty path");
  const fs::path resolved = fs::path(written).is_absolute() ? fs::path(written) : folder / written;
  // A printf pattern (img_%04d.png) names files that tracking enumerates; its folder must exist.
  if (written.find('%') != std::string::npos) {
    if (!fs::is_directory(resolved.parent_path())) {
      value.Fail("folder of the image pattern not found: " + resolved.parent_path().string());
    }
    return resolved.string();
  }
  if (!fs::exists(resolved)) value.Fail("file not found: " + resolved.string());
  return resolved.string();
}

double PositiveNumber(const JsonValue& value) {
  const double number = value.Number();
  CheckPositive(value, number);
  return number;
}

// A positive number no larger than `limit` (a plausible range, core/limits.h).
double PositiveAtMost(const JsonValue& value, double limit, const char* unit) {
  const double number = PositiveNumber(value);
  if (number > limit) {
    value.Fail("must be <= " + FormatNumber(limit) + " " + unit + ", got " + FormatNumber(number));
  }
  return number;
}

// The last run of digits in an image path: "labeled-data/arm/img0012.png" -> 12.
bool TrailingNumber(const std::string& text, int& value) {
  const auto last_digit = text.find_last_of("0123456789");
  if (last_digit == std::string::npos) return false;
  const auto before = text.find_last_not_of("0123456789", last_digit);
  const std::size_t first = before == std::string::npos ? 0 : before + 1;
  return ParseNumber(text.substr(first, last_digit - first + 1), value);
}

bool IsMissing(const std::string& text) { return text.empty() || text == "nan" || text == "NaN" || text == "NAN"; }

void Finalise(MarkerTable& table, const std::string& path) {
  std::sort(table.marks.begin(), table.marks.end(),
            [](const Mark& a, const Mark& b) { return a.frame != b.frame ? a.frame < b.frame : a.marker < b.marker; });
  for (std::size_t i = 1; i < table.marks.size(); ++i) {
    if (table.marks[i].frame == table.marks[i - 1].frame && table.marks[i].marker == table.marks[i - 1].marker) {
      throw InputError(path, "marker " + std::to_string(table.marks[i].marker) + " is marked twice in frame " +
                                 std::to_string(table.marks[i].frame));
    }
  }
}

MarkerTable ParseSimpleMarkers(const std::vector<std::string>& lines, const std::string& path) {
  const std::vector<std::string> header = SplitCsv(lines[0]);
  const std::vector<std::string> expected = {"frame", "marker", "x_px", "y_px"};
  if (header != expected) {
    throw InputError(path + ":1", "expected the header frame,marker,x_px,y_px (or a DeepLabCut CSV)");
  }
  MarkerTable table;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::string where = path + ":" + std::to_string(i + 1);
    if (lines[i].find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::vector<std::string> fields = SplitCsv(lines[i]);
    if (fields.size() != 4) {
      throw InputError(where, "expected 4 fields (frame,marker,x_px,y_px), got " + std::to_string(fields.size()));
    }
    Mark mark;
    if (!ParseNumber(fields[0], mark.frame) || mark.frame < 0 || mark.frame > kMaxFrameIndex) {
      throw InputError(
          where, "frame: expected an integer in [0, " + std::to_string(kMaxFrameIndex) + "], got '" + fields[0] + "'");
    }
    if (!ParseNumber(fields[1], mark.marker) || mark.marker < 0 || mark.marker >= kMaxMarkers) {
      throw InputError(where, "marker: expected an integer id in [0, " + std::to_string(kMaxMarkers - 1) + "], got '" +
                                  fields[1] + "'");
    }
    // An empty coordinate means the sucker was not visible in that frame.
    if (IsMissing(fields[2]) && IsMissing(fields[3])) continue;
    for (int axis = 0; axis < 2; ++axis) {
      const std::string& text = fields[2 + axis];
      double value = 0;
      if (!ParseFiniteNumber(text, value)) {
        throw InputError(where, std::string(axis == 0 ? "x_px" : "y_px") + ": expected a number, got '" + text + "'");
      }
      mark.position_px[axis] = value;
    }
    table.marker_count = std::max(table.marker_count, mark.marker + 1);
    table.marks.push_back(mark);
  }
  Finalise(table, path);
  return table;
}

// The DeepLabCut CSV: rows "scorer", "bodyparts", "coords" (x, y, likelihood
// per body part), then one row per frame whose first column is the frame
// index or an image path ending in the frame number.
MarkerTable ParseDeepLabCutMarkers(const std::vector<std::string>& lines, const std::string& path) {
  if (lines.size() < 3) throw InputError(path, "DeepLabCut CSV needs the scorer, bodyparts and coords rows");
  const std::vector<std::string> bodyparts = SplitCsv(lines[1]);
  const std::vector<std::string> coords = SplitCsv(lines[2]);
  if (bodyparts.empty() || bodyparts[0] != "bodyparts") throw InputError(path + ":2", "expected the bodyparts row");
  if (coords.empty() || coords[0] != "coords") throw InputError(path + ":3", "expected the coords row");
  if (coords.size() != bodyparts.size()) {
    throw InputError(path + ":3", "the coords row has " + std::to_string(coords.size()) +
                                      " columns, the bodyparts row " + std::to_string(bodyparts.size()));
  }
  // Newer DeepLabCut files lead with several index columns: skip until the first coordinate.
  std::size_t first_column = 1;
  while (first_column < coords.size() && coords[first_column] != "x") ++first_column;
  MarkerTable table;
  struct Column {
    int marker;
    int axis;  // 0 x, 1 y, 2 likelihood
  };
  std::vector<Column> columns(coords.size(), Column{-1, -1});
  std::map<std::string, int> ids;
  for (std::size_t c = first_column; c < coords.size(); ++c) {
    const std::string& name = bodyparts[c];
    if (!ids.count(name)) {
      ids[name] = static_cast<int>(table.names.size());
      table.names.push_back(name);
    }
    const int axis = coords[c] == "x" ? 0 : coords[c] == "y" ? 1 : coords[c] == "likelihood" ? 2 : -1;
    if (axis < 0) throw InputError(path + ":3", "unknown coordinate '" + coords[c] + "' (expected x, y, likelihood)");
    columns[c] = {ids[name], axis};
  }
  table.marker_count = static_cast<int>(table.names.size());
  if (table.marker_count > kMaxMarkers) {
    throw InputError(path + ":2", std::to_string(table.marker_count) + " body parts, more than the " +
                                      std::to_string(kMaxMarkers) + " allowed");
  }
  for (std::size_t i = 3; i < lines.size(); ++i) {
    const std::string where = path + ":" + std::to_string(i + 1);
    if (lines[i].find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::vector<std::string> fields = SplitCsv(lines[i]);
    if (fields.size() != coords.size()) {
      throw InputError(where,
                       "expected " + std::to_string(coords.size()) + " fields, got " + std::to_string(fields.size()));
    }
    int frame = 0;
    if (!ParseNumber(fields[0], frame)) {
      const std::string& index = fields[first_column - 1];
      if (!TrailingNumber(index, frame)) throw InputError(where, "cannot read a frame number from '" + index + "'");
    }
    if (frame < 0 || frame > kMaxFrameIndex) {
      throw InputError(where, "frame: expected an integer in [0, " + std::to_string(kMaxFrameIndex) + "], got " +
                                  std::to_string(frame));
    }
    std::vector<Mark> row(table.names.size());
    std::vector<int> seen(table.names.size(), 0);
    for (std::size_t c = first_column; c < fields.size(); ++c) {
      const Column column = columns[c];
      if (IsMissing(fields[c])) continue;
      double value = 0;
      if (!ParseFiniteNumber(fields[c], value)) {
        throw InputError(where,
                         table.names[column.marker] + " " + coords[c] + ": expected a number, got '" + fields[c] + "'");
      }
      Mark& mark = row[column.marker];
      if (column.axis < 2) {
        mark.position_px[column.axis] = value;
        seen[column.marker] |= 1 << column.axis;
      } else {
        mark.likelihood = value;
      }
    }
    for (std::size_t m = 0; m < row.size(); ++m) {
      if (seen[m] != 3) continue;  // x or y missing: not marked in this frame.
      row[m].frame = frame;
      row[m].marker = static_cast<int>(m);
      table.marks.push_back(row[m]);
    }
  }
  Finalise(table, path);
  return table;
}

}  // namespace

std::string MarkersWithoutArclength(const Session& session, const MarkerTable& marks) {
  const int with_arclength = static_cast<int>(session.marker_arclengths_m.size());
  if (with_arclength == 0 || marks.marker_count <= with_arclength) return "";
  const std::string file = session.folder.empty() ? "session.json" : session.folder + "/session.json";
  return session.markers.value_or("markers") + ": marker ids " + std::to_string(with_arclength) + " to " +
         std::to_string(marks.marker_count - 1) + " have no entry in " + file + " marker_arclengths (" +
         std::to_string(with_arclength) + " given): the reconstruction leaves their marks out";
}

MarkerTable LoadMarkers(const std::string& path) {
  const std::vector<std::string> lines = ReadLines(path);
  const std::vector<std::string> first = SplitCsv(lines[0]);
  if (!first.empty() && first[0] == "scorer") return ParseDeepLabCutMarkers(lines, path);
  return ParseSimpleMarkers(lines, path);
}

Session LoadSession(const std::string& folder) {
  if (!fs::is_directory(folder)) throw InputError(folder, "not a session folder (no such directory)");
  const std::string file = (fs::path(folder) / "session.json").string();
  if (!fs::exists(file)) throw InputError(file, "file not found (every session folder needs a session.json)");
  const nlohmann::json document = ReadJsonFile(file, file);
  const JsonSource source{file, {}};
  JsonObject root(JsonValue(document, source, ""));
  const fs::path base = folder;

  Session session;
  session.folder = folder;
  const JsonValue schema = root.Required("schema");
  if (schema.String() != kSessionSchema) {
    schema.Fail("expected \"" + std::string(kSessionSchema) + "\", got \"" + schema.String() + "\"");
  }
  session.video = ResolveExisting(root.Required("video"), base);
  if (const auto fps = root.Optional("fps")) session.fps = PositiveAtMost(*fps, kMaxFps, "frames/s");
  session.meters_per_pixel = PositiveAtMost(root.Required("meters_per_pixel"), kMaxMetersPerPixel, "m/px");
  session.base_px = root.Required("base_px").Vector2();
  if (const auto direction = root.Optional("base_direction_px"); direction && !direction->IsNull()) {
    const Eigen::Vector2d d = direction->Vector2();
    if (d.norm() == 0) direction->Fail("must not be the zero vector");
    session.base_direction_px = d.normalized();
  }
  const std::optional<JsonValue> base_mode = root.Optional("base");
  if (base_mode) {
    const std::string mode = base_mode->OneOf({"auto", "fixed", "moves"});
    session.base = mode == "fixed" ? BaseMode::kFixed : mode == "moves" ? BaseMode::kMoves : BaseMode::kAuto;
  }
  session.arm_length_m = PositiveNumber(root.Required("arm_length"));
  if (const auto frames = root.Optional("frames")) {
    JsonObject range(*frames);
    if (const auto first = range.Optional("first")) {
      session.frames.first = first->Integer();
      if (session.frames.first < 0) first->Fail("must be >= 0, got " + std::to_string(session.frames.first));
    }
    if (const auto last = range.Optional("last")) {
      session.frames.last = last->Integer();
      if (session.frames.last != -1 && session.frames.last < session.frames.first) {
        last->Fail("must be -1 (the last frame) or >= frames.first " + std::to_string(session.frames.first) + ", got " +
                   std::to_string(session.frames.last));
      }
    }
    range.Finish();
  }
  if (const auto markers = root.Optional("markers"); markers && !markers->IsNull()) {
    session.markers = ResolveExisting(*markers, base);
  } else if (!markers && fs::exists(base / "markers.csv")) {
    // The folder layout of SPEC.md names markers.csv: use it when the field is omitted.
    session.markers = (base / "markers.csv").string();
  }
  if (const auto arclengths = root.Optional("marker_arclengths")) {
    for (const JsonValue& value : arclengths->Array()) {
      const double s = value.Number();
      if (s < 0 || s > session.arm_length_m) {
        value.Fail("must lie in [0, arm_length = " + FormatNumber(session.arm_length_m) + "], got " + FormatNumber(s));
      }
      if (!session.marker_arclengths_m.empty() && s <= session.marker_arclengths_m.back()) {
        value.Fail("arc lengths must increase from base to tip, got " + FormatNumber(s) + " after " +
                   FormatNumber(session.marker_arclengths_m.back()));
      }
      session.marker_arclengths_m.push_back(s);
    }
  }
  // "fixed" takes the base from base_px in every frame, a base mark from the mark: one source too many.
  if (session.base == BaseMode::kFixed && !session.marker_arclengths_m.empty() &&
      session.marker_arclengths_m.front() == 0) {
    base_mode->Fail(
        "\"fixed\" contradicts the base mark (marker 0 has arc length 0 in marker_arclengths); remove one of them");
  }
  if (const auto background = root.Optional("background"); background && !background->IsNull()) {
    session.background = ResolveExisting(*background, base);
  }
  if (const auto simulation = root.Optional("simulation"); simulation && !simulation->IsNull()) {
    session.simulation = ResolveExisting(*simulation, base);
  }
  root.Finish();
  return session;
}

nlohmann::json SessionToJson(const Session& session) {
  using nlohmann::json;
  auto vec = [](const Eigen::Vector2d& v) { return json::array({v.x(), v.y()}); };
  auto optional_string = [](const std::optional<std::string>& s) { return s ? json(*s) : json(nullptr); };
  json out;
  out["schema"] = kSessionSchema;
  out["video"] = session.video;
  out["fps"] = session.fps ? json(*session.fps) : json(nullptr);
  out["meters_per_pixel"] = session.meters_per_pixel;
  out["base_px"] = vec(session.base_px);
  out["base_direction_px"] = session.base_direction_px ? vec(*session.base_direction_px) : json(nullptr);
  out["base"] = BaseModeName(session.base);
  out["arm_length"] = session.arm_length_m;
  out["frames"] = {{"first", session.frames.first}, {"last", session.frames.last}};
  out["markers"] = optional_string(session.markers);
  out["marker_arclengths"] = session.marker_arclengths_m;
  out["background"] = optional_string(session.background);
  out["simulation"] = optional_string(session.simulation);
  return out;
}

void WriteSessionFile(const std::filesystem::path& folder, const Session& session) {
  nlohmann::json file = SessionToJson(session);
  for (auto it = file.begin(); it != file.end();) it = it->is_null() ? file.erase(it) : std::next(it);
  // An absent base is "auto": written only when the session says otherwise.
  if (session.base == BaseMode::kAuto) file.erase("base");
  CheckAllFinite(file);
  WriteFileAtomic(folder / "session.json", file.dump(2) + "\n");
}

namespace {

std::string FormatPixel(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.4f", value);
  return text;
}

}  // namespace

std::string MarkersCsv(const MarkGrid& marks, MarkerLayout layout) {
  std::string csv;
  const std::size_t markers = marks.empty() ? 0 : marks.front().size();
  if (layout == MarkerLayout::kDeepLabCut) {
    std::string scorer = "scorer", bodyparts = "bodyparts", coords = "coords";
    for (std::size_t m = 0; m < markers; ++m) {
      for (const char* axis : {"x", "y", "likelihood"}) {
        scorer += ",octoarm_synth";
        bodyparts += ",sucker" + std::to_string(m);
        coords += std::string(",") + axis;
      }
    }
    csv = scorer + "\n" + bodyparts + "\n" + coords + "\n";
    for (std::size_t k = 0; k < marks.size(); ++k) {
      csv += std::to_string(k);
      for (const std::optional<Eigen::Vector2d>& mark : marks[k]) {
        csv += mark ? "," + FormatPixel(mark->x()) + "," + FormatPixel(mark->y()) + ",1" : std::string(",,,");
      }
      csv += "\n";
    }
    return csv;
  }
  csv = "frame,marker,x_px,y_px\n";
  for (std::size_t k = 0; k < marks.size(); ++k) {
    for (std::size_t m = 0; m < marks[k].size(); ++m) {
      const std::optional<Eigen::Vector2d>& mark = marks[k][m];
      csv += std::to_string(k) + "," + std::to_string(m) + ",";
      csv += mark ? FormatPixel(mark->x()) + "," + FormatPixel(mark->y()) : std::string(",");
      csv += '\n';
    }
  }
  return csv;
}

}  // namespace octoarm::io
