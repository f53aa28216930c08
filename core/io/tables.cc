#include "core/io/tables.h"

#include <charconv>
#include <string>

#include "core/io/output_writer.h"

namespace octoarm::io {
namespace {

namespace fs = std::filesystem;

// The shortest text that reads back as the cell's value; empty for null.
void AppendCell(std::string& row, const nlohmann::json& value, int digits) {
  if (value.is_number_integer()) {
    row += std::to_string(value.get<long long>());
  } else if (value.is_number()) {
    char buffer[32];
    const auto [end, error] = digits > 0 ? std::to_chars(buffer, buffer + sizeof buffer, value.get<double>(),
                                                         std::chars_format::general, digits)
                                         : std::to_chars(buffer, buffer + sizeof buffer, value.get<double>());
    row.append(buffer, end);
  } else if (value.is_boolean()) {
    row += value.get<bool>() ? "1" : "0";
  } else if (value.is_string()) {
    row += value.get<std::string>();
  }
}

struct Table {
  std::string text;
  int digits = 0;  // significant digits of non-integer numbers; 0: shortest exact.
  bool row_started = false;
  void Header(const std::vector<std::string>& columns) {
    for (std::size_t c = 0; c < columns.size(); ++c) text += (c ? "," : "") + columns[c];
    text += '\n';
  }
  // Cells are appended in place: a table has a row per node per frame.
  Table& Cell(const nlohmann::json& value) {
    if (row_started) text += ',';
    row_started = true;
    AppendCell(text, value, digits);
    return *this;
  }
  void EndRow() {
    text += '\n';
    row_started = false;
  }
  void Row(const std::vector<nlohmann::json>& cells) {
    for (const nlohmann::json& cell : cells) Cell(cell);
    EndRow();
  }
};

const nlohmann::json& At(const nlohmann::json& array, std::size_t i) {
  static const nlohmann::json null;
  return array.is_array() && i < array.size() ? array[i] : null;
}

// The bend track's arrays, one row per bend sample.
bool BendTable(const nlohmann::json& bend, Table* table) {
  if (!bend.is_object() || !bend.contains("t") || !bend["t"].is_array()) return false;
  std::vector<std::string> columns = {"t", "s", "x", "y", "s_peak", "kappa", "segment", "main"};
  for (const char* speed : {"speed", "speed_filtered", "arclength_speed", "material_speed", "material_speed_filtered",
                            "speed_base_relative", "speed_base_relative_filtered", "material_speed_base_relative",
                            "material_speed_base_relative_filtered"}) {
    if (bend.contains(speed)) columns.push_back(speed);
  }
  table->Header(columns);
  const nlohmann::json& main = bend.value("main_segment", nlohmann::json());
  for (std::size_t i = 0; i < bend["t"].size(); ++i) {
    std::vector<nlohmann::json> cells;
    for (const std::string& column : columns) {
      if (column == "main") {
        cells.push_back(!main.is_null() && At(bend["segment"], i) == main);
      } else {
        cells.push_back(At(bend[column], i));
      }
    }
    table->Row(cells);
  }
  return true;
}

// Per node of every frame: the curvature, and the centerline.
bool ArmTables(const nlohmann::json& body, Table* kappa, Table* centerline) {
  if (!body.contains("s") || !body.contains("frames") || !body["frames"].is_array()) return false;
  const nlohmann::json& s = body["s"];
  const nlohmann::json& frames = body["frames"];
  const bool indexed = !frames.empty() && frames[0].contains("index");
  const bool controlled = !frames.empty() && frames[0].contains("u");
  std::vector<std::string> key =
      indexed ? std::vector<std::string>{"frame", "t", "s"} : std::vector<std::string>{"t", "s"};
  std::vector<std::string> kappa_columns = key, centerline_columns = key;
  kappa_columns.push_back("kappa");
  for (const char* c : {"x", "y", "theta"}) centerline_columns.push_back(c);
  if (controlled) centerline_columns.push_back("u");
  kappa->Header(kappa_columns);
  centerline->Header(centerline_columns);
  const std::size_t rows = frames.size() * s.size();
  kappa->text.reserve(rows * 48);
  centerline->text.reserve(rows * (controlled ? 110 : 90));
  for (const nlohmann::json& frame : frames) {
    const nlohmann::json &k = frame["kappa"], &x = frame["x"], &y = frame["y"], &theta = frame["theta"];
    const nlohmann::json& u = controlled ? frame["u"] : frame["t"];
    for (std::size_t i = 0; i < s.size(); ++i) {
      for (Table* table : {kappa, centerline}) {
        if (indexed) table->Cell(frame["index"]);
        table->Cell(frame["t"]).Cell(s[i]);
      }
      kappa->Cell(At(k, i)).EndRow();
      centerline->Cell(At(x, i)).Cell(At(y, i)).Cell(At(theta, i));
      if (controlled) centerline->Cell(At(u, i));
      centerline->EndRow();
    }
  }
  return true;
}

// tracking.json: each frame's centerline points and marks, pixels and metres.
bool TrackingTables(const nlohmann::json& body, Table* centerline, Table* marks) {
  if (!body.contains("frames") || !body["frames"].is_array() || !body.contains("fps")) return false;
  centerline->Header({"frame", "t", "ok", "point", "x_px", "y_px", "x", "y"});
  marks->Header({"frame", "t", "marker", "x_px", "y_px", "x", "y", "likelihood"});
  for (const nlohmann::json& frame : body["frames"]) {
    const nlohmann::json& px = frame.value("centerline_px", nlohmann::json::array());
    const nlohmann::json& m = frame.value("centerline", nlohmann::json::array());
    for (std::size_t k = 0; k < px.size(); ++k) {
      centerline->Row({frame["index"], frame["t"], frame.value("ok", false), static_cast<long long>(k), px[k][0],
                       px[k][1], At(At(m, k), 0), At(At(m, k), 1)});
    }
    const nlohmann::json& marks_px = frame.value("markers_px", nlohmann::json::array());
    const nlohmann::json& marks_m = frame.value("markers", nlohmann::json::array());
    for (std::size_t k = 0; k < marks_px.size(); ++k) {
      const nlohmann::json& metres = At(marks_m, k);
      marks->Row({frame["index"], frame["t"], marks_px[k]["marker"], marks_px[k]["x"], marks_px[k]["y"],
                  metres.is_object() ? metres["x"] : nlohmann::json(),
                  metres.is_object() ? metres["y"] : nlohmann::json(),
                  marks_px[k].value("likelihood", nlohmann::json())});
    }
  }
  return true;
}

}  // namespace

std::vector<fs::path> WriteTables(const fs::path& json_path, const nlohmann::json& body, int significant_digits) {
  const fs::path folder = json_path.parent_path();
  const std::string stem = json_path.stem().string();
  std::vector<std::pair<fs::path, Table>> tables;
  Table a, b;
  a.digits = b.digits = significant_digits;
  if (body.contains("fps") && !body.contains("s")) {  // tracking.json
    if (TrackingTables(body, &a, &b)) {
      tables.emplace_back(folder / (stem + "_centerline.csv"), std::move(a));
      tables.emplace_back(folder / (stem + "_marks.csv"), std::move(b));
    }
  } else {
    if (body.contains("bend") && BendTable(body["bend"], &a))
      tables.emplace_back(folder / (stem + "_bend.csv"), std::move(a));
    Table kappa, centerline;
    kappa.digits = centerline.digits = significant_digits;
    if (ArmTables(body, &kappa, &centerline)) {
      tables.emplace_back(folder / (stem + "_kappa.csv"), std::move(kappa));
      tables.emplace_back(folder / (stem + "_centerline.csv"), std::move(centerline));
    }
  }
  std::vector<fs::path> written;
  for (const auto& [path, table] : tables) {
    WriteFileAtomic(path, table.text);
    written.push_back(path);
  }
  return written;
}

}  // namespace octoarm::io
