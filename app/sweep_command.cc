// `octoarm sweep SCENARIO --sweep field=values ...`: the scenario simulated
// at every point of a grid over any of its fields, one row of sweep.csv per
// point (the swept fields, then the simulation's summary figures). Runs many
// points in one process; --points I:J runs a slice of the grid (a workflow's
// batch) and --gather joins the slices into the grid's sweep.csv.

#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>

#include "app/cli.h"
#include "app/commands.h"
#include "app/progress.h"
#include "app/scenario_file.h"
#include "app/stage_files.h"
#include "core/error.h"
#include "core/io/output_writer.h"
#include "core/log/logging.h"
#include "core/parallel.h"
#include "simulation/simulation.h"

namespace fs = std::filesystem;

namespace octoarm::app {
namespace {

// Summary fields that measure the machine, not the arm: left out so that a
// sweep's table is the same on every run.
bool IsTiming(const std::string& key) { return key == "wall_seconds" || key == "real_time_factor"; }

// A value's cell: the shortest text that reads back exactly; a bool as 0/1, null empty.
std::string Cell(const nlohmann::json& value) {
  if (value.is_null()) return "";
  if (value.is_boolean()) return value.get<bool>() ? "1" : "0";
  if (value.is_number_integer()) return fmt::format("{}", value.get<long long>());
  if (value.is_number()) return fmt::format("{}", value.get<double>());
  return value.get<std::string>();
}

// `name` with `value` as columns: a vector one per component, `name[k]`.
void AddCells(const std::string& name, const nlohmann::json& value, std::vector<std::string>& columns,
              std::vector<std::string>& cells) {
  if (value.is_array()) {
    for (std::size_t k = 0; k < value.size(); ++k) AddCells(fmt::format("{}[{}]", name, k), value[k], columns, cells);
    return;
  }
  columns.push_back(name);
  cells.push_back(Cell(value));
}

struct Grid {
  std::vector<SweepAxis> axes;
  std::size_t size() const {
    std::size_t n = 1;
    for (const SweepAxis& axis : axes) n *= axis.values.size();
    return n;
  }
  // The values of point i, the first axis varying slowest.
  std::vector<nlohmann::json> Point(std::size_t i) const {
    std::vector<nlohmann::json> values(axes.size());
    for (std::size_t a = axes.size(); a-- > 0;) {
      values[a] = axes[a].values[i % axes[a].values.size()];
      i /= axes[a].values.size();
    }
    return values;
  }
  // The scenario at point i: `overrides` (--set), then the point's values.
  Scenario ScenarioAt(const std::string& path, const std::vector<io::Override>& overrides, std::size_t i) const {
    std::vector<io::Override> with_point = overrides;
    const std::vector<nlohmann::json> values = Point(i);
    for (std::size_t a = 0; a < axes.size(); ++a) with_point.push_back({axes[a].field, values[a]});
    return LoadScenarioFile(path, with_point).scenario;
  }
  // The swept columns of point i, and their names.
  std::pair<std::vector<std::string>, std::vector<std::string>> SweptCells(std::size_t i) const {
    std::vector<std::string> columns, cells;
    const std::vector<nlohmann::json> values = Point(i);
    for (std::size_t a = 0; a < axes.size(); ++a) AddCells(axes[a].field, values[a], columns, cells);
    return {columns, cells};
  }
};

// Every value of an axis gives the same columns (vectors of one length, no
// separator inside a word).
void CheckAxis(const SweepAxis& axis) {
  const auto shape = [](const nlohmann::json& v) { return v.is_array() ? static_cast<int>(v.size()) : -1; };
  for (const nlohmann::json& value : axis.values) {
    if (shape(value) != shape(axis.values[0])) {
      throw InputError("--sweep " + axis.field, "every value must have the shape of the first ('" +
                                                    axis.values[0].dump() + "'), got '" + value.dump() + "'");
    }
    if (value.is_string() && value.get<std::string>().find_first_of(",\"\n") != std::string::npos) {
      throw InputError("--sweep " + axis.field, "a word without ',' or '\"', got '" + value.get<std::string>() + "'");
    }
  }
}

struct Row {
  std::vector<std::string> columns, cells;
};

// Point i of the grid, `scenario`, simulated: its swept cells, diverged,
// then the summary's figures.
Row SimulatePoint(const Scenario& scenario, const Grid& grid, std::size_t i) {
  const simulation::SimulationOptions options;
  const simulation::SimulationResult result = simulation::Simulate(scenario, options);
  if (result.summary.diverged) {
    log::Warning("sweep point {}: diverged at t = {:.6g} s ({})", i, result.summary.diverged_at_s,
                 result.summary.divergence_reason);
  }
  Row row;
  std::tie(row.columns, row.cells) = grid.SweptCells(i);
  AddCells("diverged", result.summary.diverged, row.columns, row.cells);
  const nlohmann::json summary = SimulationBody(scenario, options, result).fields["summary"];
  for (const auto& [key, value] : summary.items()) {
    if (!IsTiming(key)) AddCells(key, value, row.columns, row.cells);
  }
  return row;
}

std::string CsvLine(const std::vector<std::string>& cells) { return fmt::format("{}\n", fmt::join(cells, ",")); }

// Points [first, last) simulated on `jobs` threads, as sweep.csv text.
std::string RunPoints(const std::string& scenario_path, const std::vector<io::Override>& overrides, const Grid& grid,
                      std::size_t first, std::size_t last, int jobs, bool quiet) {
  // Every point's scenario first: a bad value fails before anything is simulated.
  std::vector<Scenario> scenarios;
  for (std::size_t i = first; i < last; ++i) scenarios.push_back(grid.ScenarioAt(scenario_path, overrides, i));
  log::Info("sweep {}: points {} to {} of {}", scenario_path, first, last - 1, grid.size());
  ProgressLine progress(!quiet);
  std::mutex progress_mutex;
  std::size_t done = 0;
  const std::vector<Row> rows = ParallelFor(last - first, jobs, [&](std::size_t k) {
    Row row = SimulatePoint(scenarios[k], grid, first + k);
    const std::lock_guard lock(progress_mutex);
    progress.Update(fmt::format("sweep: {} / {} points", ++done, last - first));
    return row;
  });
  progress.Finish();
  std::string csv = CsvLine(rows[0].columns);
  for (const Row& row : rows) csv += CsvLine(row.cells);
  return csv;
}

// The slices' rows in order, checked against the grid: one header, every
// point once, each row's swept cells those of its point.
std::string Gather(const std::vector<std::string>& parts, const Grid& grid) {
  std::string header, csv;
  std::size_t point = 0;
  for (const std::string& part : parts) {
    std::ifstream in(part);
    if (!in) throw InputError(part, "cannot be read");
    std::string line;
    if (!std::getline(in, line)) throw InputError(part, "empty (no header)");
    if (header.empty()) {
      header = line;
      csv = line + "\n";
    } else if (line != header) {
      throw InputError(part, "its header differs from " + parts[0] + "'s");
    }
    for (int number = 2; std::getline(in, line); ++number) {
      const std::string where = fmt::format("{}:{}", part, number);
      if (point >= grid.size())
        throw InputError(where, fmt::format("more rows than the grid's {} points", grid.size()));
      const auto [columns, cells] = grid.SweptCells(point);
      const std::vector<std::string> got = SplitList(line);
      if (got.size() < cells.size() || !std::equal(cells.begin(), cells.end(), got.begin())) {
        throw InputError(where, fmt::format("expected point {} ({}), got '{}'", point, fmt::join(cells, ","), line));
      }
      csv += line + "\n";
      ++point;
    }
  }
  if (point != grid.size())
    throw InputError("--gather", fmt::format("{} of the grid's {} points in the files given", point, grid.size()));
  return csv;
}

// "I:J" as [I, J) within [0, n].
std::pair<std::size_t, std::size_t> ParsePoints(const std::string& text, std::size_t n) {
  const std::vector<std::string> ends = SplitList(text, ':');
  const std::optional<double> first = ends.size() == 2 ? ParseNumber(ends[0]) : std::nullopt;
  const std::optional<double> last = ends.size() == 2 ? ParseNumber(ends[1]) : std::nullopt;
  if (!first || !last || *first != std::floor(*first) || *last != std::floor(*last) || *first < 0 || *last <= *first ||
      *last > static_cast<double>(n)) {
    throw InputError("--points " + text, fmt::format("expected I:J with 0 <= I < J <= {} (the grid's points)", n));
  }
  return {static_cast<std::size_t>(*first), static_cast<std::size_t>(*last)};
}

}  // namespace

int SweepMain(int argc, char** argv) {
  CLI::App app(
      "Simulate a scenario at every point of a grid over any of its fields (the first --sweep varying slowest) "
      "and write sweep.csv into --out: one row per point, the swept fields (a vector as field[0], field[1], ...), "
      "then diverged and the simulation's summary figures (docs/formats.md). --points runs a slice of the grid, "
      "--gather joins slices into the whole grid's sweep.csv.",
      "octoarm sweep");
  CommonOptions common;
  std::string scenario_path, points_text;
  std::vector<std::string> sweeps, overrides, parts;
  int jobs = WorkerCount(0);
  app.add_option("scenario", scenario_path, "scenario file (octoarm.scenario/1)")->required();
  app.add_option("--sweep", sweeps,
                 "a field and its values: field=v1,v2,..., field=first:last:step, or vectors separated by ';' "
                 "('target.position=[0.1,0.08];[0.12,0.06]'); repeatable, the grid is every combination")
      ->required();
  AddOverrideOption(app, overrides);
  CLI::Option* points_option =
      app.add_option("--points", points_text, "only the grid's points I to J-1, counted from 0 (a batch)");
  app.add_option("--gather", parts, "sweep.csv files of slices, in order: checked against the grid and joined")
      ->excludes(points_option);
  bool plan = false;
  app.add_flag("--plan", plan,
               "check every point's scenario and print {\"points\": N, \"simulated_seconds\": S} (the grid's "
               "size and simulated time, what a workflow batches by); nothing is simulated")
      ->excludes(points_option);
  app.add_option("--jobs", jobs, "points simulated in parallel (default: the machine's cores)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  SetUpCommand(app, common,
               "octoarm sweep data/scenarios/bend_formation.json --sweep control.mu_tilde=10,20,40 "
               "--sweep 'target.position=[0.1,0.08];[0.12,0.06]' --out runs/sweep");
  return RunCommand(app, common, argc, argv, [&] {
    Grid grid;
    for (const std::string& text : sweeps) {
      grid.axes.push_back(ParseSweep(text));
      CheckAxis(grid.axes.back());
    }
    if (plan) {
      double simulated_s = 0;
      const std::vector<io::Override> base = ParseOverrides(overrides);
      for (std::size_t i = 0; i < grid.size(); ++i)
        simulated_s += grid.ScenarioAt(scenario_path, base, i).time.duration_s;
      std::printf("%s\n", nlohmann::json{{"points", grid.size()}, {"simulated_seconds", simulated_s}}.dump().c_str());
      return kExitSuccess;
    }
    const fs::path out = fs::path(common.out) / "sweep.csv";
    std::string csv;
    if (!parts.empty()) {
      csv = Gather(parts, grid);
    } else {
      const auto [first, last] = points_text.empty() ? std::pair<std::size_t, std::size_t>{0, grid.size()}
                                                     : ParsePoints(points_text, grid.size());
      csv = RunPoints(scenario_path, ParseOverrides(overrides), grid, first, last, jobs, common.quiet);
    }
    fs::create_directories(common.out);
    io::WriteFileAtomic(out, csv);
    std::printf("%s\n", out.string().c_str());
    return kExitSuccess;
  });
}

}  // namespace octoarm::app
