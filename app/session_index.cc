#include "app/session_index.h"

#include <fmt/format.h>

#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "app/cli.h"
#include "core/error.h"
#include "core/io/json_reader.h"
#include "core/io/output_writer.h"
#include "core/io/trajectory_io.h"

namespace fs = std::filesystem;

namespace octoarm::app {

std::string NotComparedReason(const BendTrack& experiment) {
  if (experiment.main_segment >= 0) return "";
  return "the video has no bend speed (" + experiment.reason + ")";
}

namespace {

std::vector<double> Numbers(io::JsonObject& object, const std::string& key) {
  std::vector<double> numbers;
  for (const io::JsonValue& value : object.Required(key).Array()) numbers.push_back(value.Number());
  return numbers;
}

compare::SpeedProfile ReadProfile(io::JsonValue value) {
  io::JsonObject object(value);
  compare::SpeedProfile profile;
  profile.t_norm = Numbers(object, "t_norm");
  profile.speed_norm = Numbers(object, "speed_norm");
  profile.peak_speed_m_per_s = object.Required("peak_speed").Number();
  return profile;
}

}  // namespace

compare::IndexRow ReadIndexRow(const fs::path& folder, const std::string& name, const std::string& link_prefix) {
  compare::IndexRow row;
  row.session = name;
  try {
    const fs::path reconstruction = folder / "reconstruction.json";
    if (fs::exists(reconstruction)) {
      row.not_compared = NotComparedReason(io::LoadBend(reconstruction.string()));
      if (!row.not_compared.empty()) return row;
    }
    const fs::path file = folder / "comparison.json";
    if (!fs::exists(file)) throw InputError(file.string(), "missing: the session was not compared");
    const nlohmann::json document = io::ReadJsonFile(file.string(), file.string());
    const io::JsonSource source{file.string(), {}};
    io::JsonObject comparison(io::JsonValue(document, source, ""));
    row.experiment_profile = ReadProfile(comparison.Required("experiment"));
    row.simulation_profile = ReadProfile(comparison.Required("simulation"));
    io::JsonObject metrics(comparison.Required("metrics"));
    row.metrics.correlation = metrics.Required("correlation").Number();
    row.metrics.nrmse = metrics.Required("nrmse").Number();
    row.metrics.peak_time_shift = metrics.Required("peak_time_shift").Number();
    row.metrics.peak_time_shift_s = metrics.Required("peak_time_shift_s").Number();
    row.metrics.peak_speed_ratio = metrics.Required("peak_speed_ratio").Number();
    row.experiment_peak_speed_m_per_s = row.experiment_profile.peak_speed_m_per_s;
    row.simulation_peak_speed_m_per_s = row.simulation_profile.peak_speed_m_per_s;
    row.report_link = link_prefix + "/report.html";
  } catch (const std::exception& e) {
    row.error = e.what();
  }
  return row;
}

namespace {

// sweep.csv as a plot: the first swept field along x, one line per value of
// the others; the swept fields are the columns before `diverged`.
compare::PanelSection SweepSection(const fs::path& csv, const std::string& figure) {
  std::ifstream in(csv);
  std::vector<std::vector<std::string>> table;
  for (std::string line; std::getline(in, line);) table.push_back(SplitList(line));
  if (table.empty()) throw InputError(csv.string(), "empty (no header)");
  const std::vector<std::string>& header = table[0];
  std::size_t swept = 0;
  while (swept < header.size() && header[swept] != "diverged") ++swept;
  if (swept == 0 || swept == header.size())
    throw InputError(csv.string(), "expected the swept fields, then diverged and the summary's figures");
  std::size_t y_column = 0;
  while (y_column < header.size() && header[y_column] != figure) ++y_column;
  if (y_column == header.size())
    throw InputError(csv.string(), "no column '" + figure +
                                       "' to plot (the header: " + fmt::format("{}", fmt::join(header, ",")) + ")");
  static const char* const kColors[] = {"#1f6fb4", "#d2552a", "#2a9d4b", "#8e44ad", "#b8860b", "#555555"};
  std::map<std::string, compare::PlotSeries> lines;
  std::vector<std::string> order;
  for (std::size_t r = 1; r < table.size(); ++r) {
    const std::vector<std::string>& row = table[r];
    if (row.size() != header.size())
      throw InputError(csv.string() + ":" + std::to_string(r + 1),
                       fmt::format("{} cells, the header has {}", row.size(), header.size()));
    std::string label;
    for (std::size_t c = 1; c < swept; ++c) label += (label.empty() ? "" : ", ") + header[c] + " = " + row[c];
    const std::optional<double> x = ParseNumber(row[0]), y = ParseNumber(row[y_column]);
    if (!x) throw InputError(csv.string() + ":" + std::to_string(r + 1), header[0] + ": not a number to plot along");
    if (!lines.contains(label)) {
      compare::PlotSeries& series = lines[label];
      series.label = label.empty() ? figure : label;
      series.color = kColors[order.size() % std::size(kColors)];
      order.push_back(label);
    }
    if (y) lines[label].x.push_back(*x), lines[label].y.push_back(*y);
  }
  std::vector<compare::PlotSeries> series;
  for (const std::string& label : order) series.push_back(lines[label]);
  compare::Panel panel;
  panel.title = figure + " over " + header[0];
  panel.caption = fmt::format("{} points; one line per value of the other swept fields, a diverged point left out.",
                              table.size() - 1);
  panel.svgs = {compare::LinePlot(figure + " over " + header[0], header[0], figure, series)};
  panel.links = {{"sweep.csv", "sweep.csv"}};
  return {"Sweep", "Every point's summary figures are in sweep.csv.", {panel}};
}

}  // namespace

fs::path WriteIndex(const fs::path& out, const std::vector<compare::IndexRow>& rows, const std::string& sweep_figure) {
  std::vector<compare::PanelSection> sections;
  if (fs::exists(out / "sweep.csv")) sections.push_back(SweepSection(out / "sweep.csv", sweep_figure));
  const fs::path page = out / "index.html";
  io::WriteFileAtomic(
      page, compare::RenderIndexHtml("octoarm: " + std::to_string(rows.size()) + " sessions", rows, sections));
  return page;
}

}  // namespace octoarm::app
