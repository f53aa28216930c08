#include "core/io/calibration_io.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <climits>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "core/check.h"
#include "core/error.h"
#include "core/io/csv_fields.h"

namespace octoarm::io {
namespace {

std::string TypeName(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
    case toml::node_type::floating_point:
      return "a number";
    case toml::node_type::boolean:
      return "a boolean";
    default:
      return "a date or time";
  }
}

// A TOML value at a path ("cam_0.matrix[1]") of a file, with typed
// accessors that throw InputError naming both.
class TomlValue {
 public:
  TomlValue(const toml::node& node, const std::string& file, std::string path)
      : node_(&node), file_(&file), path_(std::move(path)) {}

  [[noreturn]] void Fail(const std::string& message) const { throw InputError(*file_ + ": " + path_, message); }

  double Number() const {
    if (const auto* integer = node_->as_integer()) return static_cast<double>(integer->get());
    const auto* floating = node_->as_floating_point();
    if (!floating) Fail("expected a number, got " + TypeName(*node_));
    if (!std::isfinite(floating->get())) Fail("must be finite, got " + FormatNumber(floating->get()));
    return floating->get();
  }
  int PositiveInteger() const {
    const auto* integer = node_->as_integer();
    if (!integer) Fail("expected a positive integer, got " + TypeName(*node_));
    if (integer->get() <= 0 || integer->get() > INT_MAX) {
      Fail("expected a positive integer, got " + std::to_string(integer->get()));
    }
    return static_cast<int>(integer->get());
  }
  bool Boolean() const {
    const auto* boolean = node_->as_boolean();
    if (!boolean) Fail("expected true or false, got " + TypeName(*node_));
    return boolean->get();
  }
  std::string String() const {
    const auto* string = node_->as_string();
    if (!string) Fail("expected a string, got " + TypeName(*node_));
    return string->get();
  }
  // The elements of an array, which must hold `size` of them (`rule` says
  // what when not: "must be 3x3, got 2 rows").
  std::vector<TomlValue> Array(std::size_t size, const std::string& rule, const char* elements) const {
    const auto* array = node_->as_array();
    if (!array) Fail("expected an array, got " + TypeName(*node_));
    if (array->size() != size) Fail(rule + ", got " + std::to_string(array->size()) + " " + elements);
    std::vector<TomlValue> values;
    for (std::size_t i = 0; i < array->size(); ++i) {
      values.emplace_back(*array->get(i), *file_, path_ + "[" + std::to_string(i) + "]");
    }
    return values;
  }
  Eigen::Vector3d Vector3() const {
    const std::vector<TomlValue> values = Array(3, "must have 3 entries", "entries");
    return {values[0].Number(), values[1].Number(), values[2].Number()};
  }

  const toml::node& node() const { return *node_; }
  const std::string& file() const { return *file_; }
  const std::string& path() const { return path_; }

 private:
  const toml::node* node_;
  const std::string* file_;
  std::string path_;
};

// A TOML table whose keys are asked for one by one; Finish() refuses the rest.
class TomlTable {
 public:
  explicit TomlTable(const TomlValue& value) : value_(value) {
    table_ = value.node().as_table();
    if (!table_) value.Fail("expected a table, got " + TypeName(value.node()));
  }
  std::optional<TomlValue> Optional(const std::string& key) {
    asked_keys_.push_back(key);
    const toml::node* node = table_->get(key);
    if (!node) return std::nullopt;
    return TomlValue(*node, value_.file(), value_.path() + "." + key);
  }
  TomlValue Required(const std::string& key) {
    std::optional<TomlValue> value = Optional(key);
    if (!value) throw InputError(value_.file() + ": " + value_.path() + "." + key, "required field is missing");
    return *value;
  }
  void Finish() const {
    for (const auto& [key, node] : *table_) {
      if (std::find(asked_keys_.begin(), asked_keys_.end(), key.str()) != asked_keys_.end()) continue;
      std::string known;
      for (const std::string& asked : asked_keys_) known += (known.empty() ? "" : ", ") + asked;
      throw InputError(value_.file() + ": " + value_.path() + "." + std::string(key.str()),
                       "unknown key (known here: " + known + ")");
    }
  }

 private:
  TomlValue value_;
  const toml::table* table_ = nullptr;
  std::vector<std::string> asked_keys_;
};

// K = [[fx, 0, cx], [0, fy, cy], [0, 0, 1]]: the other entries must be as written.
void ReadCameraMatrix(const TomlValue& value, Intrinsics& intrinsics) {
  std::vector<std::vector<TomlValue>> entries;
  double k[3][3];
  for (const TomlValue& row : value.Array(3, "must be 3x3", "rows")) {
    entries.push_back(row.Array(3, "must be 3x3", "entries in the row"));
    for (int c = 0; c < 3; ++c) k[entries.size() - 1][c] = entries.back()[c].Number();
  }
  constexpr int kFixed[5][3] = {{0, 1, 0}, {1, 0, 0}, {2, 0, 0}, {2, 1, 0}, {2, 2, 1}};
  for (const auto& [r, c, expected] : kFixed) {
    if (k[r][c] != expected) {
      entries[r][c].Fail("must be " + std::to_string(expected) +
                         " in a camera matrix [[fx, 0, cx], [0, fy, cy], [0, 0, 1]], got " + FormatNumber(k[r][c]));
    }
  }
  intrinsics.fx = k[0][0];
  intrinsics.cx = k[0][2];
  intrinsics.fy = k[1][1];
  intrinsics.cy = k[1][2];
}

PerspectiveCamera ReadAniposeCamera(const TomlValue& value, double units_per_meter) {
  TomlTable table(value);
  const TomlValue name_value = table.Required("name");
  const std::string name = name_value.String();
  if (name.empty()) name_value.Fail("empty camera name");
  // Before the distortions: a fisheye camera's 4 coefficients are not the error to report.
  if (const std::optional<TomlValue> fisheye = table.Optional("fisheye"); fisheye && fisheye->Boolean()) {
    fisheye->Fail("the fisheye lens model is not supported (pinhole cameras only)");
  }
  Intrinsics intrinsics;
  const std::vector<TomlValue> size = table.Required("size").Array(2, "must be [width, height]", "entries");
  intrinsics.width = size[0].PositiveInteger();
  intrinsics.height = size[1].PositiveInteger();
  ReadCameraMatrix(table.Required("matrix"), intrinsics);
  const std::vector<TomlValue> coefficients =
      table.Required("distortions")
          .Array(5, "must hold OpenCV's 5 pinhole coefficients [k1, k2, p1, p2, k3]", "coefficients");
  const Distortion distortion{coefficients[0].Number(), coefficients[1].Number(), coefficients[2].Number(),
                              coefficients[3].Number(), coefficients[4].Number()};
  const Eigen::Vector3d rodrigues = table.Required("rotation").Vector3();
  const Eigen::Vector3d translation = table.Required("translation").Vector3() / units_per_meter;
  table.Finish();
  try {
    return PerspectiveCamera::FromRodrigues(name, intrinsics, distortion, rodrigues, translation);
  } catch (const InputError& error) {
    value.Fail(error.what());
  }
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void CheckUnits(double units_per_meter) { OptionsCheck("calibration").Positive("units_per_meter", units_per_meter); }

}  // namespace

std::vector<PerspectiveCamera> ReadAniposeCalibration(const std::string& path, double units_per_meter) {
  CheckUnits(units_per_meter);
  const std::string text = ReadText(path);
  toml::table document;
  try {
    document = toml::parse(text, path);
  } catch (const toml::parse_error& error) {
    throw InputError(path + ":" + std::to_string(error.source().begin.line),
                     "not TOML: " + std::string(error.description()));
  }
  std::vector<PerspectiveCamera> cameras;
  for (const auto& [key, node] : document) {
    if (key.str() == "metadata") continue;
    const TomlValue value(node, path, std::string(key.str()));
    if (!node.is_table()) value.Fail("expected a camera table, got " + TypeName(node));
    cameras.push_back(ReadAniposeCamera(value, units_per_meter));
    for (std::size_t i = 0; i + 1 < cameras.size(); ++i) {
      if (cameras[i].name() == cameras.back().name()) {
        TomlValue(node, path, value.path() + ".name")
            .Fail("\"" + cameras.back().name() + "\" names another camera too");
      }
    }
  }
  if (cameras.empty()) throw InputError(path, "no camera tables ([cam_0], [cam_1], ...)");
  return cameras;
}

std::vector<DltCamera> ReadDltCoefficients(const std::string& path, double units_per_meter) {
  CheckUnits(units_per_meter);
  const std::vector<std::string> lines = ReadLines(path);
  struct Row {
    std::size_t line;  // 1-based
    std::vector<std::string> cells;
  };
  std::vector<Row> rows;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].find_first_not_of(" \t\r") == std::string::npos) continue;
    rows.push_back({i + 1, SplitCsv(lines[i])});
  }
  constexpr std::size_t kRows = 11;
  if (rows.size() != kRows && rows.size() != kRows + 1) {
    throw InputError(path, "expected 11 rows of coefficients (L1 to L11), after an optional header row, got " +
                               std::to_string(rows.size()) + " rows");
  }
  const bool header = rows.size() == kRows + 1;
  const std::size_t columns = rows[0].cells.size();
  for (const Row& row : rows) {
    if (row.cells.size() != columns) {
      throw InputError(path + ":" + std::to_string(row.line),
                       "expected " + std::to_string(columns) + " columns (as in line " + std::to_string(rows[0].line) +
                           "), got " + std::to_string(row.cells.size()));
    }
  }
  std::vector<DltCamera> cameras(columns);
  for (std::size_t c = 0; c < columns; ++c) {
    const std::string column = "column " + std::to_string(c + 1);
    cameras[c].name = header ? rows[0].cells[c] : "cam_" + std::to_string(c);
    if (std::all_of(rows.begin() + (header ? 1 : 0), rows.end(),
                    [&](const Row& row) { return row.cells[c].empty(); })) {
      throw InputError(path, column + " is empty");
    }
    if (cameras[c].name.empty())
      throw InputError(path + ":" + std::to_string(rows[0].line), column + ": empty camera name");
    for (std::size_t other = 0; other < c; ++other) {
      if (cameras[other].name == cameras[c].name) {
        throw InputError(
            path + ":" + std::to_string(rows[0].line),
            column + ": camera name \"" + cameras[c].name + "\" is also column " + std::to_string(other + 1) + "'s");
      }
    }
    for (std::size_t l = 0; l < kRows; ++l) {
      const Row& row = rows[l + (header ? 1 : 0)];
      const std::string& cell = row.cells[c];
      double& coefficient = cameras[c].coefficients[static_cast<Eigen::Index>(l)];
      if (cell.empty() || !ParseFiniteNumber(cell, coefficient)) {
        throw InputError(path + ":" + std::to_string(row.line),
                         column + " (" + cameras[c].name + "), L" + std::to_string(l + 1) +
                             ": expected a number, got " + (cell.empty() ? "an empty cell" : "'" + cell + "'"));
      }
    }
    // X_unit = units_per_meter X_m: the coefficients of X, Y and Z scale by it, L4 and L8 do not.
    for (int l : {0, 1, 2, 4, 5, 6, 8, 9, 10}) cameras[c].coefficients[l] *= units_per_meter;
  }
  return cameras;
}

CameraCalibration LoadCameraCalibration(const std::string& path, double units_per_meter) {
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  CameraCalibration calibration;
  if (extension == ".toml") {
    calibration.perspective = ReadAniposeCalibration(path, units_per_meter);
  } else if (extension == ".csv") {
    calibration.dlt = ReadDltCoefficients(path, units_per_meter);
  } else {
    throw InputError(
        path, "unknown calibration format '" + extension + "': expected .toml (anipose) or .csv (DLT coefficients)");
  }
  return calibration;
}

}  // namespace octoarm::io
