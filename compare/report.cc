#include "compare/report.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "compare/figures.h"
#include "compare/vega.h"
#include "core/version.h"

namespace octoarm::compare {

std::size_t KymographStride(std::size_t frames) { return std::max<std::size_t>(1, (frames + 119) / 120); }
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

namespace {

// The slider's time on a plot over video time: a vertical rule at the
// parameter cursor_t, which compare/web/report.js sets as the slider moves.
std::string CursorLayer(const std::string& field) {
  return fmt::format(
      R"j({{"data":{{"values":[{{}}]}},"transform":[{{"filter":"cursor_t !== null"}},{{"calculate":"cursor_t","as":"{}"}}],)j"
      R"j("mark":{{"type":"rule","color":"#222","strokeWidth":1.5}},"encoding":{{"x":{{"field":"{}","type":"quantitative"}}}}}})j",
      field, field);
}
constexpr char kCursorParam[] = R"j("params":[{"name":"cursor_t","value":null}],)j";

// A shaded band between two curves over x, under a plot's lines.
struct PlotBand {
  std::string color;
  std::vector<double> x, low, high;
};

// The band's Vega-Lite layer.
std::string BandLayer(const PlotBand& band, const std::string& x_label, const std::string& y_label) {
  return fmt::format(
      R"j({{"data":{{"values":[{{"x":{},"lo":{},"hi":{}}}]}},"transform":[{{"flatten":["x","lo","hi"]}}],)j"
      R"j("mark":{{"type":"area","opacity":0.22,"color":{},"clip":true}},"encoding":{{)j"
      R"j("x":{{"field":"x","type":"quantitative","title":{}}},"y":{{"field":"lo","type":"quantitative","title":{}}},)j"
      R"j("y2":{{"field":"hi"}}}}}})j",
      JsonNumbers(band.x), JsonNumbers(band.low), JsonNumbers(band.high), JsonString(band.color), JsonString(x_label),
      JsonString(y_label));
}

// LinePlot's spec; with `time_cursor` the slider's time is drawn on it (x is
// video time); a `band` is shaded under the lines.
std::string LinePlotSpec(const std::string& title, const std::string& x_label, const std::string& y_label,
                         const std::vector<PlotSeries>& series, bool equal_axes, bool time_cursor,
                         const std::optional<PlotBand>& band = std::nullopt) {
  const double width = 440, height = 260;
  std::string values, labels, colors, dashes;
  for (const PlotSeries& s : series) {
    const std::size_t n = std::min(s.x.size(), s.y.size());
    const std::vector<double> x(s.x.begin(), s.x.begin() + n), y(s.y.begin(), s.y.begin() + n);
    const std::string sep = values.empty() ? "" : ",";
    values +=
        sep + fmt::format(R"j({{"label":{},"x":{},"y":{}}})j", JsonString(s.label), JsonNumbers(x), JsonNumbers(y));
    labels += (labels.empty() ? "" : ",") + JsonString(s.label);
    colors += (colors.empty() ? "" : ",") + JsonString(s.color);
    std::string dash = s.dash.empty() ? "1,0" : s.dash;
    std::replace(dash.begin(), dash.end(), ' ', ',');
    dashes += (dashes.empty() ? "" : ",") + ("[" + dash + "]");
  }
  std::string x_scale = R"j("zero":false)j", y_scale = R"j("zero":false)j";
  if (equal_axes) {
    // Widen the narrower range about its centre so one metre is as long on both axes.
    double x0 = std::numeric_limits<double>::max(), x1 = -x0, y0 = x0, y1 = -x0;
    for (const PlotSeries& s : series) {
      for (double v : s.x)
        if (std::isfinite(v)) x0 = std::min(x0, v), x1 = std::max(x1, v);
      for (double v : s.y)
        if (std::isfinite(v)) y0 = std::min(y0, v), y1 = std::max(y1, v);
    }
    if (!(x1 > x0)) x1 = x0 + 1;
    if (!(y1 > y0)) y1 = y0 + 1;
    const double units_x = (x1 - x0) / width, units_y = (y1 - y0) / height;
    if (units_x > units_y) {
      const double grow = 0.5 * (units_x * height - (y1 - y0));
      y0 -= grow, y1 += grow;
    } else {
      const double grow = 0.5 * (units_y * width - (x1 - x0));
      x0 -= grow, x1 += grow;
    }
    x_scale = fmt::format(R"j("domain":[{:.6g},{:.6g}],"nice":false,"zero":false)j", x0, x1);
    y_scale = fmt::format(R"j("domain":[{:.6g},{:.6g}],"nice":false,"zero":false)j", y0, y1);
  }
  // One object per series with its arrays, flattened by Vega-Lite: half the
  // text of one object per point. The row number keeps a path's order.
  const std::string lines = fmt::format(
      R"j({{"data":{{"values":[{}]}},)j"
      R"j("transform":[{{"flatten":["x","y"]}},{{"window":[{{"op":"row_number","as":"i"}}],"groupby":["label"]}}],)j"
      R"j("mark":{{"type":"line","strokeWidth":2,"clip":true}},"encoding":{{)j"
      R"j("x":{{"field":"x","type":"quantitative","title":{},"scale":{{{}}}}},)j"
      R"j("y":{{"field":"y","type":"quantitative","title":{},"scale":{{{}}}}},)j"
      R"j("color":{{"field":"label","type":"nominal","title":null,"scale":{{"domain":[{}],"range":[{}]}},)j"
      R"j("legend":{{"orient":"bottom","columns":2}}}},)j"
      R"j("strokeDash":{{"field":"label","type":"nominal","scale":{{"domain":[{}],"range":[{}]}},"legend":null}},)j"
      R"j("order":{{"field":"i","type":"quantitative"}}}}}})j",
      values, JsonString(x_label), x_scale, JsonString(y_label), y_scale, labels, colors, labels, dashes);
  const std::string view = fmt::format(R"j("title":{},"width":{},"height":{},)j", JsonString(title), width, height);
  if (!time_cursor && !band) return "{" + view + lines.substr(1);
  std::string layers = (band ? BandLayer(*band, x_label, y_label) + "," : "") + lines;
  if (time_cursor) layers += "," + CursorLayer("x");
  return "{" + view + (time_cursor ? kCursorParam : "") + R"j("layer":[)j" + layers + "]}";
}

// kappa(s, t) as a diverging colour map (blue negative, red positive, scaled
// to the arm's largest |kappa|), times shifted by `t_shift_s`, with the bend
// point's arc length over time drawn on it, one line per bend segment.
// `kappa_max` > 0: the colour scale (the frames are a long recording's strided ones).
std::string Kymograph(const std::string& title, const ArmTrajectory& arm, const BendTrack* bend, double t_shift_s,
                      double kappa_max = 0) {
  if (arm.frames.size() < 2 || arm.s_m.size() < 2) return "";
  double scale = kappa_max;
  for (const ArmFrame& f : arm.frames) {
    for (double k : f.kappa_per_m)
      if (std::isfinite(k)) scale = std::max(scale, std::abs(k));
  }
  if (scale == 0) scale = 1;
  const std::size_t n_t = arm.frames.size(), n_s = arm.s_m.size();
  // At most ~120 x 60 cells: the page stays light and the map fine enough to read.
  const std::size_t step_t = KymographStride(n_t), step_s = std::max<std::size_t>(1, (n_s + 59) / 60);
  const double dt = (arm.frames.back().t_s - arm.frames.front().t_s) / (n_t - 1) * step_t;
  const double ds = (arm.s_m.back() - arm.s_m.front()) / (n_s - 1) * step_s;
  std::vector<double> t, s, k;
  for (std::size_t j = 0; j < n_t; j += step_t) {
    for (std::size_t i = 0; i < n_s; i += step_s) {
      t.push_back(arm.frames[j].t_s + t_shift_s);
      s.push_back(arm.s_m[i]);
      k.push_back(arm.frames[j].kappa_per_m[i]);
    }
  }
  std::string layers = fmt::format(
      R"j({{"data":{{"values":[{{"t":{},"s":{},"k":{}}}]}},"transform":[{{"flatten":["t","s","k"]}},)j"
      R"j({{"calculate":"datum.t+{:.6g}","as":"t2"}},{{"calculate":"datum.s+{:.6g}","as":"s2"}}],"mark":"rect",)j"
      R"j("encoding":{{"x":{{"field":"t","type":"quantitative","title":"time (s)","scale":{{"zero":false,"nice":false}}}},)j"
      R"j("x2":{{"field":"t2"}},"y":{{"field":"s","type":"quantitative","title":"arc length s (m)","scale":{{"nice":false}}}},)j"
      R"j("y2":{{"field":"s2"}},"color":{{"field":"k","type":"quantitative","title":"kappa (1/m)",)j"
      R"j("scale":{{"scheme":"redblue","reverse":true,"domain":[{:.4g},{:.4g}]}}}}}}}})j",
      JsonNumbers(t), JsonNumbers(s), JsonNumbers(k), dt, ds, -scale, scale);
  if (bend != nullptr && !bend->t_s.empty()) {
    std::vector<double> bt, segment;
    for (double value : bend->t_s) bt.push_back(value + t_shift_s);
    for (int id : bend->segment) segment.push_back(id);
    layers += fmt::format(
        R"j(,{{"data":{{"values":[{{"t":{},"s":{},"segment":{}}}]}},"transform":[{{"flatten":["t","s","segment"]}}],)j"
        R"j("mark":{{"type":"line","color":"black","strokeWidth":1.5}},"encoding":{{"x":{{"field":"t","type":"quantitative"}},)j"
        R"j("y":{{"field":"s","type":"quantitative"}},"detail":{{"field":"segment","type":"nominal"}}}}}})j",
        JsonNumbers(bt), JsonNumbers(bend->s_m), JsonNumbers(segment));
  }
  layers += "," + CursorLayer("t");
  return VegaLiteDiv(fmt::format(R"j({{"title":{},"width":400,"height":220,{}"layer":[{}]}})j",
                                 JsonString(title + ", bend point in black"), kCursorParam, layers),
                     "canvas");
}

// The compared speed before filtering, over the main segment.
PlotSeries RawSpeed(const BendTrack& bend, const ComparisonResult& c) {
  const bool material = c.quantity == BendSpeed::kMaterial, base = c.frame == SpeedFrame::kBaseRelative;
  const std::vector<double>& speed =
      material ? (base ? bend.base_relative_material_speed_m_per_s : bend.material_speed_m_per_s)
               : (base ? bend.base_relative_speed_m_per_s : bend.speed_m_per_s);
  PlotSeries raw;
  for (std::size_t i = 0; i < bend.t_s.size() && i < speed.size() && i < bend.segment.size(); ++i) {
    if (bend.segment[i] != bend.main_segment) continue;
    raw.x.push_back(bend.t_s[i]);
    raw.y.push_back(speed[i]);
  }
  return raw;
}

// The bend point's lab position over the main segment.
PlotSeries BendPath(const BendTrack& bend, const std::string& label, const std::string& color) {
  PlotSeries path{label, color, "", {}, {}};
  for (std::size_t i = 0; i < bend.x_m.size() && i < bend.segment.size(); ++i) {
    if (bend.segment[i] != bend.main_segment) continue;
    path.x.push_back(bend.x_m[i]);
    path.y.push_back(bend.y_m[i]);
  }
  return path;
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

constexpr char kStyle[] = R"css(<style>
body{font-family:sans-serif;margin:2em;max-width:1400px;color:#222}
h1{font-size:1.4em}h2{font-size:1.1em;margin-top:1.6em}
table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:4px 10px;text-align:left}
.title{font-size:13px;font-weight:bold}.tick{font-size:11px}.label{font-size:12px}
.frame{fill:none;stroke:#999}.plots{display:flex;flex-wrap:wrap;gap:16px;align-items:flex-start}.bad{color:#b00}
.instants{display:grid;grid-template-columns:repeat(2,auto);gap:12px}.instants figure{margin:0}
.instants svg,.scrub svg{width:320px;height:auto}.scrub input{width:640px}
table.sortable th{cursor:pointer}table.sortable th[data-order=ascending]::after{content:" \25B2"}
table.sortable th[data-order=descending]::after{content:" \25BC"}
</style>)css";

// The head of every page: title, style and the inlined scripts.
std::string PageHead(const std::string& title) {
  return "<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>" + EscapeHtml(title) + "</title>" +
         kStyle + PageScripts() + "</head><body>";
}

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
  rows += row("peak speed, simulation / video",
              fmt::format("{:.4f} / {:.4f} m/s (ratio {:.3f})", c.simulation.peak_speed_m_per_s,
                          c.experiment.peak_speed_m_per_s, m.peak_speed_ratio),
              "the compared speed, 1 Hz zero-phase low-pass");
  if (c.band && m.inside_band_fraction) {
    rows += row(fmt::format("simulation inside the video's {:.0f} % band", 100 * c.band->level),
                fmt::format("{:.0f} % of the movement", 100 * *m.inside_band_fraction),
                "the band: a bootstrap of the reconstruction over its measured centerline and mark noise");
  }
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

// The video frames with what was tracked drawn on, beside the simulated arm
// at the same video time: six instants side by side (paper Fig. 3), then a
// slider over every frame given.
std::string FramesSection(const ReportInputs& inputs) {
  const std::vector<ReportFrame>& frames = inputs.frames;
  ArmScene scene;
  scene.arm = inputs.simulation_arm;
  scene.rod = inputs.rod;
  scene.obstacles = inputs.obstacles;
  scene.target = inputs.target;
  for (const ReportFrame& f : frames) scene.bounds_times_s.push_back(f.t_s - inputs.simulation_start_s);
  auto simulated = [&](double video_t_s) {
    if (scene.arm == nullptr || scene.arm->frames.empty()) return std::string();
    ArmScene one = scene;
    one.title = fmt::format("simulation at video t = {:.2f} s", video_t_s);
    one.times_s = {video_t_s - inputs.simulation_start_s};
    return ArmSnapshotsSvg(one);
  };
  std::string html =
      "<h2>Video and simulation at six instants</h2><p>On each frame: the tracked centerline (green), the "
      "reconstructed arm (orange) and the marks (magenta). Beside it, the simulated arm at the same video time: its "
      "outline, the contracting longitudinal muscle in red (Remark 1), the target in yellow and the obstacles in "
      "grey, as in Wang et al. 2022, Fig. 3.</p><div class=\"instants\">";
  const std::size_t shown = std::min<std::size_t>(6, frames.size());
  for (std::size_t k = 0; k < shown; ++k) {
    const std::size_t i = shown == 1 ? 0 : k * (frames.size() - 1) / (shown - 1);
    html += fmt::format(
        R"j(<figure><div class="plots"><img alt="video frame" src="data:image/jpeg;base64,{}">{}</div><figcaption>video t = {:.2f} s</figcaption></figure>)j",
        frames[i].jpeg_base64, simulated(frames[i].t_s), frames[i].t_s);
  }
  html +=
      "</div><h2>Over time</h2><p>The slider steps through the movement in video time: the frame, what was "
      "tracked on it, and the simulated arm.</p>";
  std::string data;
  for (const ReportFrame& f : frames) {
    data += fmt::format(R"j({}{{"t":{:.4f},"sim_t":{:.4f},"jpeg":{},"sim":{}}})j", data.empty() ? "" : ",", f.t_s,
                        f.t_s - inputs.simulation_start_s, JsonString(f.jpeg_base64), JsonString(simulated(f.t_s)));
  }
  html += fmt::format(
      R"j(<div class="scrub"><input type="range" min="0" max="{}" value="0" step="1" aria-label="time">)j"
      R"j( <span class="when"></span><div class="plots"><img alt="video frame"><div class="sim"></div></div>)j"
      R"j(<script type="application/json">[{}]</script></div>)j",
      frames.size() - 1, ScriptSafe(data));
  return html;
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
  html += LinePlot("bend point path", "video time (s)", "arc length s of the bend point (m)",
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
    html += LinePlot("cost along " + c.name + ", the others at their best", c.name, "cost", {cost, best});
  }
  return html + "</div>";
}

}  // namespace

std::string LinePlot(const std::string& title, const std::string& x_label, const std::string& y_label,
                     const std::vector<PlotSeries>& series, bool equal_axes) {
  return VegaLiteDiv(LinePlotSpec(title, x_label, y_label, series, equal_axes, /*time_cursor=*/false));
}

std::string RenderReportHtml(const ReportInputs& inputs) {
  const ComparisonResult& c = *inputs.comparison;
  std::string html = PageHead("octoarm: " + inputs.title);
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
  const std::string video_color = "#1f6fb4", simulation_color = "#d2552a";
  std::vector<PlotSeries> speeds, normalised;
  // Each side: raw and filtered speed with the bell fit in seconds, and the
  // same normalised by peak and movement.
  auto add_side = [&](const std::string& name, const std::string& color, const SpeedProfile& p, const BendTrack* bend,
                      double shift_s) {
    std::vector<double> t_fit, t_norm_raw, v_norm_raw;
    for (int i = 0; i <= 100; ++i) t_fit.push_back(p.onset_s + i / 100.0 * p.duration_s);
    std::vector<double> v_fit = BellCurve(p.bell_fit, t_fit), v_fit_norm = v_fit, tau;
    for (double& v : v_fit_norm) v /= p.peak_speed_m_per_s;
    for (int i = 0; i <= 100; ++i) tau.push_back(i / 100.0);
    std::vector<double> t_fit_shifted = t_fit;
    for (double& value : t_fit_shifted) value += shift_s;
    std::vector<double> t_filtered = p.t_s;
    for (double& value : t_filtered) value += shift_s;
    if (bend != nullptr) {
      PlotSeries raw = RawSpeed(*bend, c);
      for (std::size_t i = 0; i < raw.x.size(); ++i) {
        const double tau_i = (raw.x[i] - p.onset_s) / p.duration_s;
        if (tau_i < 0 || tau_i > 1) continue;
        t_norm_raw.push_back(tau_i);
        v_norm_raw.push_back(raw.y[i] / p.peak_speed_m_per_s);
      }
      for (double& value : raw.x) value += shift_s;
      speeds.push_back({name + " raw", color, "1 2", raw.x, raw.y});
      normalised.push_back({name + " raw", color, "1 2", t_norm_raw, v_norm_raw});
    }
    speeds.push_back({name + " filtered", color, "", t_filtered, p.speed_filtered_m_per_s});
    speeds.push_back({name + " bell fit", color, "6 3", t_fit_shifted, v_fit});
    normalised.push_back({name + " filtered", color, "", p.t_norm, p.speed_norm});
    normalised.push_back({name + " bell fit", color, "6 3", tau, v_fit_norm});
  };
  add_side("video", video_color, c.experiment, inputs.experiment_bend, 0);
  add_side("simulation", simulation_color, c.simulation, inputs.simulation_bend, inputs.simulation_start_s);
  html +=
      "<h2>Bend speed</h2><p>The compared speed before (dotted) and after the 1 Hz low-pass, and the bell "
      "fit (dashed); the simulation is drawn in video time" +
      (c.band ? fmt::format(", the shade around the video's filtered speed its {:.0f} % band (a bootstrap of the "
                            "reconstruction over its measured noise, {} replicates)",
                            100 * c.band->level, c.band->replicates)
              : std::string()) +
      ". Right: the same over the movement, normalised by its peak and duration.</p><div class=\"plots\">";
  std::optional<PlotBand> band;
  if (c.band) band = PlotBand{video_color, c.band->t_s, c.band->low_m_per_s, c.band->high_m_per_s};
  html += VegaLiteDiv(LinePlotSpec("bend speed", "video time (s)", "speed (m/s)", speeds, /*equal_axes=*/false,
                                   /*time_cursor=*/!inputs.frames.empty(), band));
  html += LinePlot("normalised profiles and bell fits", "normalised time", "speed / peak", normalised);
  html +=
      "</div><h2>Curvature kappa(s, t)</h2><p>Colour: curvature along the arm (vertical) over time, blue "
      "negative, red positive, each arm to its own largest |kappa|; black: the bend point's arc length. Both in "
      "video time.</p><div class=\"plots\">";
  if (inputs.experiment_arm)
    html += Kymograph("video (reconstruction)", *inputs.experiment_arm, inputs.experiment_bend, 0,
                      inputs.experiment_kappa_max);
  if (inputs.simulation_arm)
    html += Kymograph("simulation", *inputs.simulation_arm, inputs.simulation_bend, inputs.simulation_start_s);
  html += "</div>";
  if (inputs.experiment_bend && inputs.simulation_bend) {
    html +=
        "<h2>Bend point in the lab frame</h2><p>Where the bend point travels over the main segment, in metres "
        "from the base at the start (x along the base's direction); one metre is as long on both axes.</p>";
    html += "<div class=\"plots\">" +
            LinePlot("bend point path", "x (m)", "y (m)",
                     {BendPath(*inputs.experiment_bend, "video", video_color),
                      BendPath(*inputs.simulation_bend, "simulation", simulation_color)},
                     /*equal_axes=*/true) +
            "</div>";
  }
  if (!inputs.frames.empty()) html += FramesSection(inputs);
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
  std::string html = PageHead(page.title) + "<h1>" + EscapeHtml(page.title) + "</h1>";
  if (!page.note.empty()) html += "<p>" + EscapeHtml(page.note) + "</p>";
  if (!page.series.empty()) {
    html += "<div class=\"plots\">" + LinePlot(page.title, page.x_label, page.y_label, page.series);
    for (const std::string& svg : page.more_plots) html += svg;
    html += "</div>";
  }
  html += "<table class=\"sortable\"><thead><tr>";
  for (const std::string& column : page.columns) html += "<th>" + EscapeHtml(column) + "</th>";
  html += "</tr></thead><tbody>";
  for (const std::vector<std::optional<double>>& row : page.rows) {
    html += "<tr>";
    for (const std::optional<double>& value : row)
      html += "<td>" + (value ? fmt::format("{:.6g}", *value) : "-") + "</td>";
    html += "</tr>";
  }
  html += fmt::format("</tbody></table><p>octoarm {}</p></body></html>\n", Version());
  return html;
}

namespace {

std::string PanelHtml(const Panel& panel) {
  std::string html = "<figure><figcaption><b>" + EscapeHtml(panel.title) + "</b> " + EscapeHtml(panel.caption);
  for (const auto& [label, href] : panel.links)
    html += " <a href=\"" + EscapeHtml(href) + "\">" + EscapeHtml(label) + "</a>";
  html += "</figcaption><div class=\"plots\">";
  for (const std::string& svg : panel.svgs) html += svg;
  return html + "</div></figure>";
}

std::string SectionHtml(const PanelSection& section) {
  std::string html = "<h2>" + EscapeHtml(section.heading) + "</h2>";
  if (!section.note.empty()) html += "<p>" + EscapeHtml(section.note) + "</p>";
  for (const Panel& panel : section.panels) html += PanelHtml(panel);
  return html;
}

}  // namespace

std::string RenderPanelPageHtml(const PanelPage& page) {
  std::string html = PageHead(page.title) + "<h1>" + EscapeHtml(page.title) + "</h1>";
  if (!page.note.empty()) html += "<p>" + EscapeHtml(page.note) + "</p>";
  for (const PanelSection& section : page.sections) html += SectionHtml(section);
  return html + ProvenanceAndEnd(page.provenance);
}

std::string RenderIndexHtml(const std::string& title, const std::vector<IndexRow>& rows,
                            const std::vector<PanelSection>& sections) {
  std::string html = PageHead(title) + "<h1>" + EscapeHtml(title) +
                     "</h1><p>One row per session; click a column's heading to sort by it. Profiles: the normalised "
                     "bend speed of the video (blue) and the simulation (orange).</p>"
                     "<table class=\"sortable\"><thead><tr><th>session</th><th>correlation</th><th>NRMSE</th>"
                     "<th>peak time shift</th><th>peak speed video (m/s)</th><th>peak speed simulation (m/s)</th>"
                     "<th>profiles</th></tr></thead><tbody>";
  for (const IndexRow& row : rows) {
    if (!row.error.empty()) {
      html += "<tr><td>" + EscapeHtml(row.session) +
              "</td><td colspan=\"6\" class=\"bad\">failed: " + EscapeHtml(row.error) + "</td></tr>";
      continue;
    }
    if (!row.not_compared.empty()) {
      html += "<tr><td>" + EscapeHtml(row.session) +
              "</td><td colspan=\"6\">not compared: " + EscapeHtml(row.not_compared) + "</td></tr>";
      continue;
    }
    const std::string profiles = fmt::format(
        R"j({{"width":160,"height":50,"data":{{"values":[{{"side":"video","t":{},"v":{}}},{{"side":"simulation","t":{},"v":{}}}]}},)j"
        R"j("transform":[{{"flatten":["t","v"]}}],"mark":{{"type":"line","strokeWidth":1.5}},"encoding":{{)j"
        R"j("x":{{"field":"t","type":"quantitative","axis":null}},"y":{{"field":"v","type":"quantitative","axis":null}},)j"
        R"j("color":{{"field":"side","type":"nominal","legend":null,"scale":{{"domain":["video","simulation"],)j"
        R"j("range":["#1f6fb4","#d2552a"]}}}}}}}})j",
        JsonNumbers(row.experiment_profile.t_norm), JsonNumbers(row.experiment_profile.speed_norm),
        JsonNumbers(row.simulation_profile.t_norm), JsonNumbers(row.simulation_profile.speed_norm));
    html += fmt::format(
        "<tr><td><a href=\"{}\">{}</a></td><td>{:.3f}</td><td>{:.3f}</td><td>{:+.3f}</td><td>{:.4f}</td>"
        "<td>{:.4f}</td><td>{}</td></tr>",
        EscapeHtml(row.report_link), EscapeHtml(row.session), row.metrics.correlation, row.metrics.nrmse,
        row.metrics.peak_time_shift, row.experiment_peak_speed_m_per_s, row.simulation_peak_speed_m_per_s,
        VegaLiteDiv(profiles));
  }
  html += "</tbody></table>";
  for (const PanelSection& section : sections) html += SectionHtml(section);
  return html + fmt::format("<p>octoarm {}</p></body></html>\n", Version());
}

}  // namespace octoarm::compare
