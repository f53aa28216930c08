#include "core/io/tables.h"

#include <charconv>
#include <cstring>
#include <memory>
#include <string>
#include <string_view>

#include "core/io/number_text.h"
#include "core/io/output_writer.h"
#include "core/io/tracking_io.h"

namespace octoarm::io {
namespace {

namespace fs = std::filesystem;

// A number cell into `out` (at least 32 chars): `digits` significant digits,
// or with 0 the shortest text that reads back exactly.
char* FormatNumber(double value, int digits, char* out) {
  return digits > 0 ? FormatSignificant(value, digits, out) : std::to_chars(out, out + 32, value).ptr;
}

void AppendNumber(std::string& row, double value, int digits) {
  char buffer[32];
  row.append(buffer, FormatNumber(value, digits, buffer));
}

// The shortest text that reads back as the cell's value; empty for null.
void AppendCell(std::string& row, const nlohmann::json& value, int digits) {
  if (value.is_number_integer()) {
    row += std::to_string(value.get<long long>());
  } else if (value.is_number()) {
    AppendNumber(row, value.get<double>(), digits);
  } else if (value.is_boolean()) {
    row += value.get<bool>() ? "1" : "0";
  } else if (value.is_string()) {
    row += value.get<std::string>();
  }
}

// A table written as it is made (AtomicFile): a table has a row per node per frame.
struct Table {
  Table(const fs::path& table_path, int significant_digits)
      : path(table_path), file(table_path), digits(significant_digits) {}
  fs::path path;
  AtomicFile file;
  std::string& text = file.text;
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
    file.Spill();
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
bool HasBendSeries(const nlohmann::json& bend) {
  return bend.is_object() && bend.contains("t") && bend["t"].is_array();
}

void BendTable(const nlohmann::json& bend, Table* table) {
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
}

// Cells formatted on the stack and appended to a table in pieces: one
// append per cell would cost more than the formatting.
class PendingText {
 public:
  explicit PendingText(Table& table) : table_(table) {}
  ~PendingText() { Flush(); }
  PendingText(const PendingText&) = delete;
  PendingText& operator=(const PendingText&) = delete;
  void Text(std::string_view text) {
    Room(text.size());
    std::memcpy(end_, text.data(), text.size());
    end_ += text.size();
  }
  void Char(char c) {
    Room(1);
    *end_++ = c;
  }
  void Number(double value) {
    Room(32);
    end_ = FormatNumber(value, table_.digits, end_);
  }
  // An array's entry i, or an empty cell past its end.
  void NumberAt(const std::vector<double>& values, std::size_t i) {
    if (i < values.size()) Number(values[i]);
  }
  void Flush() {
    table_.text.append(buffer_, end_);
    end_ = buffer_;
    table_.file.Spill();
  }

 private:
  void Room(std::size_t bytes) {
    if (end_ + bytes > buffer_ + sizeof buffer_) Flush();
  }
  Table& table_;
  char buffer_[1 << 14];
  char* end_ = buffer_;
};

// Per node of every frame: the curvature, and the centerline.
void ArmTables(const ArmFrames& arm, const std::vector<int>* frame_index, Table* kappa, Table* centerline) {
  // The first frame says whether there is a control couple: a `u` column.
  bool controlled = false, headed = false;
  auto header = [&] {
    std::vector<std::string> key =
        frame_index ? std::vector<std::string>{"frame", "t", "s"} : std::vector<std::string>{"t", "s"};
    std::vector<std::string> kappa_columns = key, centerline_columns = key;
    kappa_columns.push_back("kappa");
    for (const char* c : {"x", "y", "theta"}) centerline_columns.push_back(c);
    if (controlled) centerline_columns.push_back("u");
    kappa->Header(kappa_columns);
    centerline->Header(centerline_columns);
    headed = true;
  };
  // The key columns repeat on every row of a frame: their text is made once.
  std::vector<std::string> s_text;
  for (double s : arm.s_m) {
    std::string text;
    AppendNumber(text, s, kappa->digits);
    s_text.push_back(text + ',');
  }
  // Rows wait on the stack until flushed, so the header made at the first frame comes first.
  PendingText kappa_rows(*kappa), centerline_rows(*centerline);
  arm.frames.ForEach([&](std::size_t k, const ArmFrame& frame) {
    if (!headed) {
      controlled = !frame.u.empty();
      header();
    }
    std::string frame_key;
    if (frame_index) frame_key = std::to_string((*frame_index)[k]) + ',';
    AppendNumber(frame_key, frame.t_s, kappa->digits);
    frame_key += ',';
    for (std::size_t i = 0; i < arm.s_m.size(); ++i) {
      for (PendingText* rows : {&kappa_rows, &centerline_rows}) {
        rows->Text(frame_key);
        rows->Text(s_text[i]);
      }
      kappa_rows.NumberAt(frame.kappa_per_m, i);
      kappa_rows.Char('\n');
      centerline_rows.NumberAt(frame.x_m, i);
      centerline_rows.Char(',');
      centerline_rows.NumberAt(frame.y_m, i);
      centerline_rows.Char(',');
      centerline_rows.NumberAt(frame.theta_rad, i);
      if (controlled) {
        centerline_rows.Char(',');
        centerline_rows.NumberAt(frame.u, i);
      }
      centerline_rows.Char('\n');
    }
  });
  if (!headed) header();
}

// tracking.json: each frame's centerline points and marks, pixels and metres.
void TrackingHeaders(Table* centerline, Table* marks) {
  centerline->Header({"frame", "t", "ok", "point", "x_px", "y_px", "x", "y"});
  marks->Header({"frame", "t", "marker", "x_px", "y_px", "x", "y", "likelihood"});
}

// One frame's rows of the tracking tables.
void TrackingRows(const nlohmann::json& frame, Table* centerline, Table* marks) {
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

}  // namespace

std::vector<fs::path> WriteTables(const fs::path& json_path, const nlohmann::json& body, int significant_digits,
                                  const ArmFrames* arm, const std::vector<int>* frame_index,
                                  const FrameSequence<TrackedFrame>* track) {
  const fs::path folder = json_path.parent_path();
  const std::string stem = json_path.stem().string();
  // Committed together once all are made, so a failure leaves none new.
  std::vector<std::unique_ptr<Table>> tables;
  auto table = [&](const std::string& suffix) {
    return tables.emplace_back(std::make_unique<Table>(folder / (stem + suffix), significant_digits)).get();
  };
  if (track) {
    Table* centerline = table("_centerline.csv");
    Table* marks = table("_marks.csv");
    TrackingHeaders(centerline, marks);
    // A frame at a time: a long recording's frames never exist as one JSON tree.
    track->ForEach(
        [&](std::size_t, const TrackedFrame& frame) { TrackingRows(TrackedFrameToJson(frame), centerline, marks); });
  }
  if (body.contains("bend") && HasBendSeries(body["bend"])) BendTable(body["bend"], table("_bend.csv"));
  if (arm) ArmTables(*arm, frame_index, table("_kappa.csv"), table("_centerline.csv"));
  std::vector<fs::path> written;
  for (const std::unique_ptr<Table>& t : tables) {
    t->file.Commit();
    written.push_back(t->path);
  }
  return written;
}

}  // namespace octoarm::io
