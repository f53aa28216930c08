// The video side's output bodies (stage_files.h), apart from the
// simulation's so that the simulation-only `octoarm` binary does not link the
// tracking and reconstruction stages.
#include <fmt/format.h>

#include <cmath>

#include "app/stage_files.h"
#include "core/io/stage_io.h"
#include "core/io/tracking_io.h"
#include "core/io/trajectory_io.h"

namespace octoarm::app {
namespace {

const char* BaseAngleName(reconstruction::BaseAngleSource source) {
  switch (source) {
    case reconstruction::BaseAngleSource::kUser:
      return "user";
    case reconstruction::BaseAngleSource::kHeld:
      return "held";
    case reconstruction::BaseAngleSource::kFitted:
      break;
  }
  return "fitted";
}

// chi_c's degrees of freedom and their floor (null when nothing was fitted).
nlohmann::json ChiCDofToJson(const reconstruction::ReconstructionSummary& summary) {
  if (!summary.chi_c_points) return nullptr;
  return {{"points", *summary.chi_c_points},
          {"degrees_of_freedom", NumberOrNull(summary.chi_c_hat_trace)},
          {"residual_floor", NumberOrNull(summary.residual_dof_floor)},
          {"gcv_chi_c", NumberOrNull(summary.gcv_chi_c_n_per_m)},
          {"gcv_noise", NumberOrNull(summary.gcv_noise_m)},
          {"noise", NumberOrNull(summary.fit_noise_m)},
          {"floor_applies", summary.residual_dof_floor_applies},
          {"floor_bound", summary.residual_dof_floor_bound}};
}

// The base angle's test (null when the angle was given or not tested).
nlohmann::json BaseTurnTestToJson(const reconstruction::ReconstructionSummary& summary) {
  if (!summary.base_turn_statistic) return nullptr;
  return {{"frames", summary.base_turn_frames},
          {"free_base_angle_min", NumberOrNull(summary.base_angle_min_rad)},
          {"free_base_angle_max", NumberOrNull(summary.base_angle_max_rad)},
          {"statistic", *summary.base_turn_statistic},
          {"threshold", NumberOrNull(summary.base_turn_threshold)},
          {"dof", NumberOrNull(summary.base_turn_dof)}};
}

const char* SourceName(reconstruction::WeightSource source) {
  return source == reconstruction::WeightSource::kUser ? "user" : "data";
}

nlohmann::json ProfileToJson(const compare::SpeedProfile& p) {
  return {{"t", p.t_s},
          {"speed_filtered", p.speed_filtered_m_per_s},
          {"t_norm", p.t_norm},
          {"speed_norm", p.speed_norm},
          {"peak_speed", p.peak_speed_m_per_s},
          {"peak_time", p.peak_time_s},
          {"onset", p.onset_s},
          {"duration", p.duration_s},
          {"bell_fit",
           {{"peak", p.bell_fit.peak_m_per_s},
            {"center", p.bell_fit.center_s},
            {"width", p.bell_fit.width_s},
            {"r2", p.bell_fit.r2},
            {"bell", p.bell_fit.bell}}}};
}

}  // namespace

StageBody TrackingBody(const tracking::TrackedVideo& result) {
  const tracking::TrackingSummary& summary = result.summary;
  StageBody stage_body;
  stage_body.track = result.frames;
  nlohmann::json& body = stage_body.fields;
  body["fps"] = result.fps;
  nlohmann::json reasons = nlohmann::json::object();
  for (const auto& [reason, count] : summary.reasons) reasons[reason] = count;
  nlohmann::json base_sources = nlohmann::json::object();
  for (const auto& [source, count] : summary.base_sources) base_sources[source] = count;
  const tracking::BaseDecision& decision = summary.base_decision;
  // An undefined displacement is null: the writer refuses NaN.
  auto finite_or_null = [](double value) { return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(); };
  const nlohmann::json base_decision = {{"mode", BaseModeName(decision.mode)},
                                        {"moves", decision.moves},
                                        {"test", tracking::BaseEvidenceName(decision.test)},
                                        {"displacement_px", finite_or_null(decision.displacement_px)},
                                        {"displacement_radii", finite_or_null(decision.displacement_radii)}};
  body["summary"] = {{"frames", summary.frames},
                     {"ok_frames", summary.ok_frames},
                     {"reasons", reasons},
                     {"decode_errors", summary.decode_errors},
                     {"tips_cut", summary.tips_cut},
                     {"video_kind", summary.video_kind},
                     {"background", summary.background},
                     {"mean_threshold", summary.mean_threshold},
                     {"base_direction_px", {summary.base_direction_px.x(), summary.base_direction_px.y()}},
                     {"base_direction_source", summary.base_direction_source},
                     {"base_moves", summary.base_moves},
                     {"base_sources", base_sources},
                     {"base_decision", base_decision},
                     {"passes", summary.passes},
                     {"wall_seconds", summary.wall_seconds},
                     {"frames_per_second", summary.frames_per_second}};
  body["stage"] = io::StageToJson({"track",
                                   summary.ok_frames > 0,
                                   summary.BriefReport(),
                                   summary.wall_seconds,
                                   {{"frames", summary.frames},
                                    {"frames ok", summary.ok_frames},
                                    {"frames per second", summary.frames_per_second}}});
  return stage_body;
}

StageBody ReconstructionBody(const reconstruction::ReconstructionResult& result) {
  const reconstruction::ReconstructionSummary& summary = result.summary;
  StageBody stage_body;
  stage_body.arm = result.arm;
  stage_body.frame_index = &result.frame_index;
  stage_body.frame_members = {
      {"index", [&result](std::size_t k, int, std::string& out) { out += std::to_string(result.frame_index[k]); }},
      {"bridged", [&result](std::size_t k, int, std::string& out) { out += result.bridged[k] ? "true" : "false"; }},
      {"fit_rms", [&result](std::size_t k, int digits, std::string& out) {
         const std::optional<double>& rms = result.fit_rms_m[k];
         if (rms && !std::isfinite(*rms)) {
           throw std::runtime_error("refusing to write a non-finite number at frames[" + std::to_string(k) +
                                    "].fit_rms");
         }
         if (rms) {
           io::AppendJsonNumber(*rms, digits, out);
         } else {
           out += "null";
         }
       }}};
  nlohmann::json& body = stage_body.fields;
  body["s"] = result.arm.s_m;
  body["skipped"] = nlohmann::json::array();
  body["bend"] = io::BendToJson(result.bend);
  if (result.bend.skipped) RecordSkipped(body, "reconstruction", "bend", result.bend.reason);
  body["summary"] = {
      {"chi_r", NumberOrNull(summary.chi_r_n_per_m)},
      {"chi_c", NumberOrNull(summary.chi_c_n_per_m)},
      {"chi_u", NumberOrNull(summary.chi_u_n_m4)},
      {"chi_r_source", SourceName(summary.chi_r_source)},
      {"chi_c_source", SourceName(summary.chi_c_source)},
      {"chi_u_source", SourceName(summary.chi_u_source)},
      {"centerline_noise", NumberOrNull(summary.centerline_noise_m)},
      {"mark_noise", NumberOrNull(summary.mark_noise_m)},
      {"discrepancy_ratio", NumberOrNull(summary.discrepancy_ratio)},
      {"chi_c_dof", ChiCDofToJson(summary)},
      {"base_angle", BaseAngleName(summary.base_angle_source)},
      {"base_turn_test", BaseTurnTestToJson(summary)},
      {"free_base_layer", summary.free_base_layer_m
                              ? nlohmann::json{{"length", *summary.free_base_layer_m},
                                               {"points_per_m", NumberOrNull(summary.centerline_points_per_m)}}
                              : nlohmann::json()},
      {"weight_rule", summary.weight_rule},
      {"temporal_smoothing", summary.temporal_smoothing_s},
      {"marker_arclengths", NumbersOrNull(summary.marker_arclengths_m)},
      {"marker_arclengths_estimated", summary.marker_arclengths_estimated},
      {"frames_fitted", summary.frames_fitted},
      {"frames_bridged", summary.frames_bridged},
      {"frames_skipped", summary.frames_skipped},
      {"frames_unconverged", summary.frames_unconverged},
      {"wall_seconds", summary.wall_seconds}};
  StageSummary stage{"reconstruct",
                     true,
                     summary.BriefReport(),
                     summary.wall_seconds,
                     {{"frames fitted", summary.frames_fitted}, {"frames bridged", summary.frames_bridged}}};
  // The weights are unset when no frame could be fitted: left out of the table then.
  for (const auto& [name, value] :
       {std::pair{"chi_r [N/m]", summary.chi_r_n_per_m}, std::pair{"chi_c [N/m]", summary.chi_c_n_per_m},
        std::pair{"chi_u [N m^4]", summary.chi_u_n_m4}}) {
    if (value) stage.figures.emplace_back(name, *value);
  }
  body["stage"] = io::StageToJson(stage);
  return stage_body;
}

namespace {

const char* QuantityName(compare::BendSpeed quantity) {
  return quantity == compare::BendSpeed::kMaterial ? "material_speed_at_bend" : "bend_point_speed";
}
const char* FrameName(compare::SpeedFrame frame) {
  return frame == compare::SpeedFrame::kBaseRelative ? "base_relative" : "lab";
}
nlohmann::json Optional(const std::optional<double>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json();
}

}  // namespace

nlohmann::json ReconstructionOptionsJson(const reconstruction::ReconstructionOptions& options) {
  return {{"elements", options.elements},
          {"chi_r", Optional(options.chi_r_n_per_m)},
          {"chi_c", Optional(options.chi_c_n_per_m)},
          {"chi_u", Optional(options.chi_u_n_m4)},
          {"temporal_smoothing", Optional(options.temporal_smoothing_s)}};
}

nlohmann::json ComparisonOptionsJson(const compare::ComparisonOptions& options) {
  return {{"quantity", QuantityName(options.quantity)},
          {"speed_frame", FrameName(options.frame)},
          {"grid_points", options.grid_points},
          {"onset_fraction", options.onset_fraction}};
}

namespace {

// The video's profile with its band (null without one).
nlohmann::json ExperimentToJson(const compare::ComparisonResult& result) {
  nlohmann::json experiment = ProfileToJson(result.experiment);
  experiment["band"] = nullptr;
  if (const std::optional<compare::SpeedBand>& band = result.band) {
    experiment["band"] = {{"level", band->level},
                          {"replicates", band->replicates},
                          {"t", band->t_s},
                          {"low", band->low_m_per_s},
                          {"high", band->high_m_per_s}};
  }
  return experiment;
}

}  // namespace

nlohmann::json ComparisonBody(const compare::ComparisonResult& result) {
  return {{"quantity", QuantityName(result.quantity)},
          {"speed_frame", FrameName(result.frame)},
          {"experiment", ExperimentToJson(result)},
          {"simulation", ProfileToJson(result.simulation)},
          {"metrics",
           {{"correlation", result.metrics.correlation},
            {"nrmse", result.metrics.nrmse},
            {"peak_time_shift", result.metrics.peak_time_shift},
            {"peak_time_shift_s", result.metrics.peak_time_shift_s},
            {"peak_speed_ratio", result.metrics.peak_speed_ratio},
            {"inside_band_fraction", Optional(result.metrics.inside_band_fraction)}}}};
}

nlohmann::json FitBody(const FitFileInputs& fit) {
  const fit::FitResult& result = *fit.result;
  const std::vector<fit::FitParameter>& parameters = *fit.parameters;
  // A parameter's value: a number, or an array for a field of several;
  // an infinite sigma (not determined) as null.
  auto value = [&](std::size_t i, const Eigen::VectorXd& v) -> nlohmann::json {
    auto number = [](double x) -> nlohmann::json { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); };
    if ((*fit.scalar)[i]) return number(v(0));
    nlohmann::json array = nlohmann::json::array();
    for (int c = 0; c < v.size(); ++c) array.push_back(number(v(c)));
    return array;
  };
  auto keyed = [&](const std::vector<Eigen::VectorXd>& values) {
    nlohmann::json object = nlohmann::json::object();
    for (std::size_t i = 0; i < parameters.size(); ++i) object[parameters[i].name] = value(i, values[i]);
    return object;
  };
  nlohmann::json described = nlohmann::json::array();
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    described.push_back({{"name", parameters[i].name},
                         {"lower", value(i, parameters[i].lower)},
                         {"upper", value(i, parameters[i].upper)},
                         {"initial", value(i, parameters[i].initial)}});
  }
  nlohmann::json terms = nlohmann::json::object();
  const double weights[] = {fit.weights.path, fit.weights.profile, fit.weights.kappa, fit.weights.centerline};
  for (int term = 0; term < fit::FitCost::kTermCount; ++term) {
    if (weights[term] > 0) {
      terms[fit::FitCost::TermName(term)] = {{"weight", weights[term]}, {"cost", result.term_costs[term]}};
    }
  }
  nlohmann::json intervals = nlohmann::json::object(), identified = nlohmann::json::object();
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    intervals[parameters[i].name] = {value(i, result.interval_lower[i]), value(i, result.interval_upper[i])};
    identified[parameters[i].name] = result.sigma[i].allFinite();
  }
  nlohmann::json covariance = nlohmann::json::array();
  for (Eigen::Index r = 0; r < result.covariance.rows(); ++r) {
    covariance.push_back(std::vector<double>(result.covariance.cols()));
    for (Eigen::Index c = 0; c < result.covariance.cols(); ++c) covariance.back()[c] = result.covariance(r, c);
  }
  nlohmann::json starts = nlohmann::json::array();
  for (const fit::FitStart& start : result.starts) {
    starts.push_back({{"initial", keyed(start.initial)},
                      {"final", keyed(start.final)},
                      {"cost", start.cost ? nlohmann::json(*start.cost) : nlohmann::json()},
                      {"iterations", start.iterations},
                      {"termination", start.termination}});
  }
  nlohmann::json profiles = nlohmann::json::array();
  for (const fit::CostProfile& profile : result.profiles) {
    nlohmann::json costs = nlohmann::json::array();
    for (const std::optional<double>& c : profile.costs) costs.push_back(c ? nlohmann::json(*c) : nlohmann::json());
    profiles.push_back({{"parameter", parameters[static_cast<std::size_t>(profile.parameter)].name},
                        {"component", profile.component},
                        {"values", profile.values},
                        {"cost", costs}});
  }
  nlohmann::json evaluations = nlohmann::json::array();
  int failed = 0;
  for (const fit::FitEvaluation& e : result.evaluations) {
    nlohmann::json row = {{"start", e.start},
                          {"kind", e.kind},
                          {"parameters", keyed(e.values)},
                          {"cost", e.cost ? nlohmann::json(*e.cost) : nlohmann::json()}};
    if (e.cost) {
      for (int term = 0; term < fit::FitCost::kTermCount; ++term) {
        if (weights[term] > 0) row["terms"][fit::FitCost::TermName(term)] = e.term_costs[term];
      }
    } else {
      row["failure"] = e.failure;
      ++failed;
    }
    evaluations.push_back(row);
  }
  const fit::FitOptions& options = *fit.options;
  const std::string brief = fmt::format("cost {:.4g} after {} simulations ({} failed), {} searches", result.cost,
                                        result.evaluations.size(), failed, result.starts.size());
  return {
      {"parameters", described},
      {"best", keyed(result.best)},
      {"cost", result.cost},
      {"cost_terms", terms},
      {"uncertainty",
       {{"method", "gauss_newton"},
        {"description", fit::kFitUncertaintyMethod},
        {"sigma", keyed(result.sigma)},
        {"interval_2sigma", intervals},
        {"identified", identified},
        {"covariance", covariance},
        {"effective_residuals", result.effective_residuals}}},
      {"start", {{"video_time", fit.start_s}, {"rule", fit.start_rule}}},
      {"options",
       {{"starts", options.starts},
        {"seed", options.seed},
        {"max_iterations", options.max_iterations},
        {"derivative_step", options.derivative_step},
        {"profile_points", options.profile_points}}},
      {"starts", starts},
      {"profiles", profiles},
      {"evaluations", evaluations},
      {"summary", {{"evaluations", result.evaluations.size()}, {"failed", failed}, {"wall_seconds", fit.wall_seconds}}},
      {"stage",
       io::StageToJson({"fit",
                        true,
                        brief,
                        fit.wall_seconds,
                        {{"cost", result.cost}, {"simulations", static_cast<double>(result.evaluations.size())}}})}};
}

}  // namespace octoarm::app
