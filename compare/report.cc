#include "compare/report.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/version.h"

namespace octoarm::compare {
std::string EscapeHtml(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string LinePlotSvg(const std::string& title, const std::string& x_label, const std::string& y_label,
                        const std::vector<PlotSeries>& series, bool equal_axes) {
  const double width = 520, height = 300, left = 60, right = 20, top = 30, bottom = 45;
  double x0 = std::numeric_limits<double>::max(), x1 = -x0, y0 = 0, y1 = -x0;
  for (const PlotSeries& s : series) {
    for (double v : s.x) x0 = std::min(x0, v), x1 = std::max(x1, v);
    for (double v : s.y) y0 = std::min(y0, v), y1 = std::max(y1, v);
  }
  if (equal_axes) {
    y0 = std::numeric_limits<double>::max();
    for (const PlotSeries& s : series)
      for (double v : s.y) y0 = std::min(y0, v);
  }
  if (!(x1 > x0)) x1 = x0 + 1;
  if (!(y1 > y0)) y1 = y0 + 1;
  y1 += 0.05 * (y1 - y0);
  if (equal_axes) {
    // Widen the narrower range about its centre so both scales match.
    const double units_x = (x1 - x0) / (width - left - right), units_y = (y1 - y0) / (height - top - bottom);
    if (units_x > units_y) {
      const double grow = 0.5 * (units_x * (height - top - bottom) - (y1 - y0));
      y0 -= grow, y1 += grow;
    } else {
      const double grow = 0.5 * (units_y * (width - left - right) - (x1 - x0));
      x0 -= grow, x1 += grow;
    }
  }
  auto px = [&](double x) { return left + (x - x0) / (x1 - x0) * (width - left - right); };
  auto py = [&](double y) { return height - bottom - (y - y0) / (y1 - y0) * (height - top - bottom); };
  std::string svg =
      fmt::format(R"svg(<svg viewBox="0 0 {} {}" width="{}" height="{}" role="img">)svg", width, height, width, height);
  svg += fmt::format(R"svg(<text x="{}" y="18" class="title">{}</text>)svg", left, EscapeHtml(title));
  svg += fmt::format(R"svg(<rect x="{}" y="{}" width="{}" height="{}" class="frame"/>)svg", left, top,
                     width - left - right, height - top - bottom);
  for (int i = 0; i <= 4; ++i) {
    const double xv = x0 + i * (x1 - x0) / 4, yv = y0 + i * (y1 - y0) / 4;
    svg += fmt::format(R"svg(<text x="{:.1f}" y="{}" class="tick" text-anchor="middle">{:.3g}</text>)svg", px(xv),
                       height - bottom + 16, xv);
    svg += fmt::format(R"svg(<text x="{}" y="{:.1f}" class="tick" text-anchor="end">{:.3g}</text>)svg", left - 6,
                       py(yv) + 4, yv);
  }
  svg += fmt::format(R"svg(<text x="{:.1f}" y="{}" class="label" text-anchor="middle">{}</text>)svg",
                     (left + width - right) / 2, height - 8, EscapeHtml(x_label));
  svg += fmt::format(
      R"svg(<text x="14" y="{:.1f}" class="label" transform="rotate(-90 14 {:.1f})" text-anchor="middle">{}</text>)svg",
      (top + height - bottom) / 2, (top + height - bottom) / 2, EscapeHtml(y_label));
  double legend_y = top + 14;
  for (const PlotSeries& s : series) {
    std::string points;
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i)
      points += fmt::format("{:.1f},{:.1f} ", px(s.x[i]), py(s.y[i]));
    svg += fmt::format(R"svg(<polyline fill="none" stroke="{}" stroke-width="2" {} points="{}"/>)svg", s.color,
                       s.dash.empty() ? "" : "stroke-dasharray=\"" + s.dash + "\"", points);
    svg += fmt::format(
        R"svg(<line x1="{}" y1="{}" x2="{}" y2="{}" stroke="{}" stroke-width="2" {}/><text x="{}" y="{}" class="tick">{}</text>)svg",
        width - right - 170, legend_y - 4, width - right - 145, legend_y - 4, s.color,
        s.dash.empty() ? "" : "stroke-dasharray=\"" + s.dash + "\"", width - right - 140, legend_y,
        EscapeHtml(s.label));
    legend_y += 16;
  }
  return svg + "</svg>";
}

namespace {

// kappa(s, t) as a diverging colour map (blue negative, red positive).
std::string CurvatureMap(const std::string& title, const ArmTrajectory& arm) {
  const double width = 520, height = 260, left = 60, right = 20, top = 30, bottom = 45;
  if (arm.frames.empty() || arm.s_m.size() < 2) return "";
  double scale = 0;
  for (const ArmFrame& f : arm.frames) {
    for (double k : f.kappa_per_m) scale = std::max(scale, std::abs(k));
  }
  if (scale == 0) scale = 1;
  const std::size_t n_t = arm.frames.size(), n_s = arm.s_m.size();
  const double cell_w = (width - left - right) / n_t, cell_h = (height - top - bottom) / n_s;
  std::string svg =
      fmt::format(R"svg(<svg viewBox="0 0 {} {}" width="{}" height="{}" role="img">)svg", width, height, width, height);
  svg += fmt::format(R"svg(<text x="{}" y="18" class="title">{} (|kappa| up to {:.0f} 1/m)</text>)svg", left,
                     EscapeHtml(title), scale);
  // At most ~150 x 100 cells keeps the page light.
  const std::size_t step_t = std::max<std::size_t>(1, n_t / 150), step_s = std::max<std::size_t>(1, n_s / 100);
  for (std::size_t k = 0; k < n_t; k += step_t) {
    for (std::size_t i = 0; i < n_s; i += step_s) {
      const double v = std::clamp(arm.frames[k].kappa_per_m[i] / scale, -1.0, 1.0);
      const int r = v > 0 ? 255 : static_cast<int>(255 * (1 + v));
      const int b = v < 0 ? 255 : static_cast<int>(255 * (1 - v));
      const int g = static_cast<int>(255 * (1 - std::abs(v)));
      svg += fmt::format(R"svg(<rect x="{:.1f}" y="{:.1f}" width="{:.1f}" height="{:.1f}" fill="rgb({},{},{})"/>)svg",
                         left + k * cell_w, height - bottom - (i + step_s) * cell_h, cell_w * step_t + 0.5,
                         cell_h * step_s + 0.5, r, g, b);
    }
  }
  svg += fmt::format(
      R"svg(<text x="{}" y="{}" class="tick">t = {:.2f} s</text><text x="{}" y="{}" class="tick" text-anchor="end">{:.2f} s</text>)svg",
      left, height - bottom + 16, arm.frames.front().t_s, width - right, height - bottom + 16, arm.frames.back().t_s);
  svg += fmt::format(
      R"svg(<text x="{}" y="{}" class="tick" text-anchor="end">s = 0</text><text x="{}" y="{}" class="tick" text-anchor="end">{:.2f} m</text>)svg",
      left - 6, height - bottom, left - 6, top + 10, arm.s_m.back());
  svg += fmt::format(
      R"svg(<text x="{:.1f}" y="{}" class="label" text-anchor="middle">time (s); arc length s up the axis</text>)svg",
      (left + width - right) / 2, height - 8);
  return svg + "</svg>";
}

// "How this was made" (what, value rows and the version) and the end of the page.
std::string ProvenanceAndEnd(const std::vector<std::pair<std::string, std::string>>& provenance) {
  std::string html = "<h2>How this was made</h2><table>";
  for (const auto& [what, value] : provenance)
    html += "<tr><td>" + EscapeHtml(what) + "</td><td>" + EscapeHtml(value) + "</td></tr>";
  return html + fmt::format("<tr><td>octoarm</td><td>{}</td></tr></table></body></html>\n", Version());
}

std::vector<double> BellCurve(const BellFit& fit, const std::vector<double>& t) {
  std::vector<double> v;
  for (double x : t) v.push_back(fit.At(x));
  return v;
}

constexpr char kStyle[] = R"svg(<style>
body{font-family:sans-serif;margin:2em;max-width:1100px;color:#222}
h1{font-size:1.4em}h2{font-size:1.1em;margin-top:1.6em}
table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:4px 10px;text-align:left}
.title{font-size:13px;font-weight:bold}.tick{font-size:11px}.label{font-size:12px}
.frame{fill:none;stroke:#999}.plots{display:flex;flex-wrap:wrap;gap:16px}.bad{color:#b00}
</style>)svg";

std::string MetricsRows(const ComparisonResult& c) {
  const ComparisonMetrics& m = c.metrics;
  auto row = [](const std::string& what, const std::string& value, const std::string& why) {
    return "<tr><td>" + what + "</td><td>" + value + "</td><td>" + why + "</td></tr>";
  };
  std::string rows;
  rows += row("correlation of the normalised profiles", fmt::format("{:.3f}", m.correlation),
              "Pearson r on a common normalised-time grid");
  rows += row("NRMSE of the normalised profiles", fmt::format("{:.3f}", m.nrmse),
              "RMS difference, speeds scaled to their peaks");
  rows += row("peak time shift", fmt::format("{:+.3f} (normalised), {:+.3f} s", m.peak_time_shift, m.peak_time_shift_s),
              "simulation minus video, from each onset");
  rows += row("peak speed, video / simulation",
              fmt::format("{:.4f} / {:.4f} m/s (ratio {:.2f})", c.experiment.peak_speed_m_per_s,
                          c.simulation.peak_speed_m_per_s, m.peak_speed_ratio),
              "the compared speed, 1 Hz zero-phase low-pass");
  rows += row("movement duration, video / simulation",
              fmt::format("{:.2f} / {:.2f} s", c.experiment.duration_s, c.simulation.duration_s),
              "filtered speed above 10 % of its peak");
  rows +=
      row("bell fit R², video / simulation",
          fmt::format("{:.3f}{} / {:.3f}{}", c.experiment.bell_fit.r2, c.experiment.bell_fit.bell ? "" : " (no bell)",
                      c.simulation.bell_fit.r2, c.simulation.bell_fit.bell ? "" : " (no bell)"),
          "Gaussian fit over the movement");
  return rows;
}

std::string FitSection(const FitReport& fit) {
  std::string html = "<h2>Fit</h2><p>" +
                     EscapeHtml(fmt::format("The simulation is the best of {} local searches ({} simulations) over the "
                                            "parameters below; cost {:.4g} = {}. Simulation t = 0 is {}.",
                                            fit.starts, fit.evaluations, fit.cost, fit.cost_terms, fit.start_rule)) +
                     "</p>";
  html += "<table><tr><th>parameter</th><th>best</th><th>sigma</th><th>2-sigma interval</th><th>bounds</th></tr>";
  for (const FitReport::Component& c : fit.components) {
    html +=
        fmt::format("<tr><td>{}</td><td>{:.5g}</td><td>{}</td><td>[{:.5g}, {:.5g}]</td><td>[{:.5g}, {:.5g}]</td></tr>",
                    EscapeHtml(c.name), c.best, c.sigma ? fmt::format("{:.3g}", *c.sigma) : "not determined",
                    c.interval_lower, c.interval_upper, c.bound_lower, c.bound_upper);
  }
  html += "</table><p>" + EscapeHtml(fit.uncertainty_method) + "</p><div class=\"plots\">";
  html += LinePlotSvg("bend point path", "video time (s)", "arc length s of the bend point (m)",
                      {{"video", "#1f6fb4", "", fit.path_t_s, fit.video_path_s_m},
                       {"fitted simulation", "#d2552a", "", fit.path_t_s, fit.simulated_path_s_m}});
  for (const FitReport::Component& c : fit.components) {
    PlotSeries cost{"cost", "#444", "", {}, {}};
    for (std::size_t i = 0; i < c.values.size(); ++i) {
      if (!c.costs[i]) continue;  // a failed simulation: no point
      cost.x.push_back(c.values[i]);
      cost.y.push_back(*c.costs[i]);
    }
    const PlotSeries best{"best",
                          "#d2552a",
                          "4 3",
                          {c.best, c.best},
                          {0, cost.y.empty() ? 1.0 : *std::max_element(cost.y.begin(), cost.y.end())}};
    html += LinePlotSvg("cost along " + c.name + ", the others at their best", c.name, "cost", {cost, best});
  }
  return html + "</div>";
}

}  // namespace

std::string RenderReportHtml(const ReportInputs& inputs) {
  const ComparisonResult& c = *inputs.comparison;
  std::string html =
      "<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>octoarm: " + EscapeHtml(inputs.title) +
      "</title>" + kStyle + "</head><body>";
  html += "<h1>" + EscapeHtml(inputs.title) + ": bend movement, video against simulation</h1>";
  html += std::string(
              "<p>The bend point is the curvature peak of each arm, followed in time by a line fit over 0.2 s. "
              "Compared here: ") +
          (c.quantity == BendSpeed::kMaterial ? "the speed of the arm's material at the bend point"
                                              : "the speed of the bend point itself (a geometric point)") +
          (c.frame == SpeedFrame::kBaseRelative ? " relative to the arm's base (its translation removed)"
                                                : " in the lab frame") +
          ", low-passed at 1 Hz (2nd-order Butterworth, zero phase) as in Wang et al. 2022, Sec. VI-B. Profiles are "
          "compared after normalising speed by its peak and time by the movement's duration "
          "(Gutfreund et al. 1996).</p>";
  html += "<h2>Numbers</h2><table><tr><th>what</th><th>value</th><th>how</th></tr>" + MetricsRows(c) + "</table>";
  if (inputs.fit) html += FitSection(*inputs.fit);
  auto shifted = [&](std::vector<double> t) {
    for (double& value : t) value += inputs.simulation_start_s;
    return t;
  };
  html += "<h2>Bend speed</h2><div class=\"plots\">";
  html += LinePlotSvg("filtered bend speed", "time (s)", "speed (m/s)",
                      {{"video (reconstruction)", "#1f6fb4", "", c.experiment.t_s, c.experiment.speed_filtered_m_per_s},
                       {"simulation", "#d2552a", "", shifted(c.simulation.t_s), c.simulation.speed_filtered_m_per_s}});
  std::vector<double> tau;
  for (int i = 0; i <= 100; ++i) tau.push_back(i / 100.0);
  auto normalised_bell = [&](const SpeedProfile& p) {
    std::vector<double> t, v;
    for (double x : tau) t.push_back(p.onset_s + x * p.duration_s);
    v = BellCurve(p.bell_fit, t);
    for (double& value : v) value /= p.peak_speed_m_per_s;
    return v;
  };
  html += LinePlotSvg("normalised profiles and bell fits", "normalised time", "speed / peak",
                      {{"video", "#1f6fb4", "", c.experiment.t_norm, c.experiment.speed_norm},
                       {"simulation", "#d2552a", "", c.simulation.t_norm, c.simulation.speed_norm},
                       {"video bell fit", "#1f6fb4", "4 3", tau, normalised_bell(c.experiment)},
                       {"simulation bell fit", "#d2552a", "4 3", tau, normalised_bell(c.simulation)}});
  html += "</div><h2>Curvature kappa(s, t)</h2><div class=\"plots\">";
  if (inputs.experiment_arm) html += CurvatureMap("video (reconstruction)", *inputs.experiment_arm);
  if (inputs.simulation_arm) html += CurvatureMap("simulation", *inputs.simulation_arm);
  html += "</div>";
  if (!inputs.stages.empty()) {
    html += "<h2>Stages</h2><table><tr><th>stage</th><th>summary</th><th>figures</th><th>wall time</th></tr>";
    for (const StageSummary& stage : inputs.stages) {
      std::string figures;
      for (const auto& [name, value] : stage.figures) figures += EscapeHtml(name) + fmt::format(": {:.4g}<br>", value);
      html += "<tr><td" + std::string(stage.usable ? "" : " class=\"bad\"") + ">" + EscapeHtml(stage.stage) +
              "</td><td>" + EscapeHtml(stage.brief) + "</td><td>" + figures + "</td><td>" +
              fmt::format("{:.2f} s", stage.wall_seconds) + "</td></tr>";
    }
    html += "</table>";
  }
  return html + ProvenanceAndEnd(inputs.provenance);
}

std::string RenderTablePageHtml(const TablePage& page) {
  std::string html = "<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>" + EscapeHtml(page.title) +
                     "</title>" + kStyle + "</head><body><h1>" + EscapeHtml(page.title) + "</h1>";
  if (!page.note.empty()) html += "<p>" + EscapeHtml(page.note) + "</p>";
  if (!page.series.empty()) {
    html += "<div class=\"plots\">" + LinePlotSvg(page.title, page.x_label, page.y_label, page.series);
    for (const std::string& svg : page.more_plots) html += svg;
    html += "</div>";
  }
  html += "<table><tr>";
  for (const std::string& column : page.columns) html += "<th>" + EscapeHtml(column) + "</th>";
  html += "</tr>";
  for (const std::vector<std::optional<double>>& row : page.rows) {
    html += "<tr>";
    for (const std::optional<double>& value : row)
      html += "<td>" + (value ? fmt::format("{:.6g}", *value) : "-") + "</td>";
    html += "</tr>";
  }
  html += fmt::format("</table><p>octoarm {}</p></body></html>\n", Version());
  return html;
}

std::string RenderPanelPageHtml(const PanelPage& page) {
  std::string html = "<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>" + EscapeHtml(page.title) +
                     "</title>" + kStyle + "</head><body><h1>" + EscapeHtml(page.title) + "</h1>";
  if (!page.note.empty()) html += "<p>" + EscapeHtml(page.note) + "</p>";
  for (const PanelSection& section : page.sections) {
    html += "<h2>" + EscapeHtml(section.heading) + "</h2>";
    if (!section.note.empty()) html += "<p>" + EscapeHtml(section.note) + "</p>";
    for (const Panel& panel : section.panels) {
      html += "<figure><figcaption><b>" + EscapeHtml(panel.title) + "</b> " + EscapeHtml(panel.caption);
      for (const auto& [label, href] : panel.links)
        html += " <a href=\"" + EscapeHtml(href) + "\">" + EscapeHtml(label) + "</a>";
      html += "</figcaption><div class=\"plots\">";
      for (const std::string& svg : panel.svgs) html += svg;
      html += "</div></figure>";
    }
  }
  return html + ProvenanceAndEnd(page.provenance);
}

std::string RenderIndexHtml(const std::string& title, const std::vector<IndexRow>& rows) {
  std::string html =
      "<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>" + EscapeHtml(title) + "</title>" +
      kStyle + "</head><body><h1>" + EscapeHtml(title) +
      "</h1><table><tr><th>session</th>"
      "<th>correlation</th><th>NRMSE</th><th>peak time shift</th><th>peak speed video / simulation (m/s)</th></tr>";
  for (const IndexRow& row : rows) {
    if (!row.error.empty()) {
      html += "<tr><td>" + EscapeHtml(row.session) +
              "</td><td colspan=\"4\" class=\"bad\">failed: " + EscapeHtml(row.error) + "</td></tr>";
      continue;
    }
    if (!row.not_compared.empty()) {
      html += "<tr><td>" + EscapeHtml(row.session) +
              "</td><td colspan=\"4\">not compared: " + EscapeHtml(row.not_compared) + "</td></tr>";
      continue;
    }
    html += fmt::format(
        "<tr><td><a href=\"{}\">{}</a></td><td>{:.3f}</td><td>{:.3f}</td><td>{:+.3f}</td><td>{:.4f} / {:.4f}</td></tr>",
        EscapeHtml(row.report_link), EscapeHtml(row.session), row.metrics.correlation, row.metrics.nrmse,
        row.metrics.peak_time_shift, row.experiment_peak_speed_m_per_s, row.simulation_peak_speed_m_per_s);
  }
  return html + "</table></body></html>\n";
}

}  // namespace octoarm::compare
