#pragma once
// report.html: one self-contained page (Vega-Lite plots and the library
// inlined, nothing fetched) that shows a person how the video's bend movement
// compares with the simulation's: the speed profiles with their bell fits,
// kappa(s, t) of both arms with the bend's path, video frames with what was
// tracked beside the simulated arm, a time slider over both, and the numbers.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "compare/compare.h"
#include "core/analysis/bend.h"
#include "core/scenario.h"
#include "core/stage_summary.h"
#include "core/trajectory.h"

namespace octoarm::compare {

// The report's section on a fit of scenario parameters to the video, as
// numbers: the parameters with their intervals, the cost along each one,
// and the bend paths.
struct FitReport {
  std::string cost_terms;  // e.g. "path x 1, profile x 1".
  std::string start_rule;  // how the video time of simulation t = 0 was chosen.
  double cost = 0;
  int evaluations = 0, starts = 0;
  std::string uncertainty_method;
  struct Component {
    std::string name;  // "control.mu_tilde", "target.position[0]".
    double best = 0;
    std::optional<double> sigma;  // unset: the data do not determine it.
    double interval_lower = 0, interval_upper = 0, bound_lower = 0, bound_upper = 0;
    std::vector<double> values;  // the cost through the optimum along this component.
    std::vector<std::optional<double>> costs;
  };
  std::vector<Component> components;
  std::vector<double> path_t_s, video_path_s_m, simulated_path_s_m;
};

// One video frame of the report: the tracked centerline, the reconstructed
// arm and the marks drawn on it (the app draws them; compare sees no image).
struct ReportFrame {
  double t_s = 0;           // video time.
  std::string jpeg_base64;  // the frame as JPEG, base64.
};

// The kymograph draws every this-many-th of `frames` frames: at most about 120 columns.
std::size_t KymographStride(std::size_t frames);

struct ReportInputs {
  std::string title;  // e.g. the session's name.
  const ComparisonResult* comparison = nullptr;
  // The reconstruction (may be null): every frame, or of a long recording
  // the frames its kymograph draws (every KymographStride(frames)-th) with
  // the largest |kappa| of all frames in experiment_kappa_max (0: from the frames given).
  const ArmTrajectory* experiment_arm = nullptr;
  double experiment_kappa_max = 0;
  const ArmTrajectory* simulation_arm = nullptr;  // the simulation (may be null).
  // Both bend tracks (may be null): the bend's path on the kymographs and in the lab frame.
  const BendTrack* experiment_bend = nullptr;
  const BendTrack* simulation_bend = nullptr;
  // Frames in time order over the movement (empty: no frames shown). The
  // slider steps through them; six of them are shown side by side.
  std::vector<ReportFrame> frames;
  // What the simulated arm is drawn with beside each frame (compare/figures.h).
  RodParameters rod;
  std::vector<Obstacle> obstacles;
  std::optional<TargetParameters> target;
  // The video time of the simulation's t = 0 (a fitted simulation starts at
  // the video's movement): the simulated speed is drawn shifted by it.
  double simulation_start_s = 0;
  const FitReport* fit = nullptr;  // set: the simulation is a fit, shown with its parameters.
  // The stages that made the inputs, from their own summaries.
  std::vector<StageSummary> stages;
  // Rows of the "how this was made" table: (what, value), shown as given.
  std::vector<std::pair<std::string, std::string>> provenance;
};

std::string RenderReportHtml(const ReportInputs& inputs);

// One line of a plot: dash is an SVG stroke-dasharray, empty = solid.
struct PlotSeries {
  std::string label, color, dash;
  std::vector<double> x, y;
};
// A line plot as a Vega-Lite container (compare/vega.h), axes scaled to the
// data; with `equal_axes` one unit is as long on both (paths in the plane).
std::string LinePlot(const std::string& title, const std::string& x_label, const std::string& y_label,
                     const std::vector<PlotSeries>& series, bool equal_axes = false);

// `text` with the characters HTML gives a meaning to escaped.
std::string EscapeHtml(const std::string& text);

// A page of figures in sections, each panel with its caption and links to
// the files behind it; self-contained like the report.
struct Panel {
  std::string title, caption;
  std::vector<std::string> svgs;                           // inline SVG or LinePlot, side by side.
  std::vector<std::pair<std::string, std::string>> links;  // (label, relative path).
};
struct PanelSection {
  std::string heading, note;
  std::vector<Panel> panels;
};
struct PanelPage {
  std::string title, note;
  std::vector<PanelSection> sections;
  std::vector<std::pair<std::string, std::string>> provenance;  // (what, value).
};
std::string RenderPanelPageHtml(const PanelPage& page);

// A page of one plot and a table of numbers (a sweep), self-contained like the report.
struct TablePage {
  std::string title, note;
  std::string x_label, y_label;
  std::vector<PlotSeries> series;
  std::vector<std::string> more_plots;  // further plots (LinePlot).
  std::vector<std::string> columns;
  std::vector<std::vector<std::optional<double>>> rows;  // unset: no value ("-").
};
std::string RenderTablePageHtml(const TablePage& page);

// One row of index.html: a session, a link to its report, its numbers or why it failed.
struct IndexRow {
  std::string session;
  std::string report_link;  // relative path; empty when the run failed.
  std::string error;        // empty when it succeeded.
  // Tracked and reconstructed, but not compared (e.g. one frame has no bend
  // speed): why. Empty when compared or failed.
  std::string not_compared;
  ComparisonMetrics metrics;
  double experiment_peak_speed_m_per_s = 0.0;
  double simulation_peak_speed_m_per_s = 0.0;
  // Both sides' profiles (empty unless compared), for a small plot per row.
  SpeedProfile experiment_profile, simulation_profile;
};
// `sections` (a sweep's plot) follow the table.
std::string RenderIndexHtml(const std::string& title, const std::vector<IndexRow>& rows,
                            const std::vector<PanelSection>& sections = {});

}  // namespace octoarm::compare
