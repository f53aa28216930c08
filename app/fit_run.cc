#include "app/fit_run.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "app/cli.h"
#include "app/progress.h"
#include "app/scenario_file.h"
#include "app/simulation_run.h"
#include "app/stage_files.h"
#include "core/error.h"
#include "core/io/output_writer.h"
#include "core/io/scenario_io.h"
#include "core/io/trajectory_io.h"
#include "core/log/logging.h"
#include "simulation/simulation.h"

namespace fs = std::filesystem;

namespace octoarm::app {
namespace {

// --cost "path,profile=0.5,centerline": terms with optional weights.
fit::FitCostWeights ParseCost(const std::string& text) {
  fit::FitCostWeights weights{0, 0, 0, 0};
  for (const std::string& part : SplitList(text)) {
    const std::size_t equals = part.find('=');
    const std::string name = Trim(part.substr(0, equals));
    double weight = 1;
    if (equals != std::string::npos) {
      const std::string value = Trim(part.substr(equals + 1));
      const std::optional<double> number = ParseNumber(value);
      if (!number || !(*number > 0)) {
        throw InputError("--cost " + part, "the weight must be a positive number, got '" + value + "'");
      }
      weight = *number;
    }
    double* slot = name == "path"         ? &weights.path
                   : name == "profile"    ? &weights.profile
                   : name == "kappa"      ? &weights.kappa
                   : name == "centerline" ? &weights.centerline
                                          : nullptr;
    if (slot == nullptr) {
      throw InputError("--cost " + text, "unknown term '" + name + "' (path, profile, kappa, centerline)");
    }
    *slot = weight;
  }
  return weights;
}

std::string CostText(const fit::FitCostWeights& w) {
  std::vector<std::string> terms;
  const double weights[] = {w.path, w.profile, w.kappa, w.centerline};
  for (int term = 0; term < fit::FitCost::kTermCount; ++term) {
    if (weights[term] > 0) terms.push_back(fmt::format("{} x {:g}", fit::FitCost::TermName(term), weights[term]));
  }
  return fmt::format("{}", fmt::join(terms, " + "));
}

// One --bound: the field's path and its JSON value (a pair of numbers, or
// of arrays).
using BoundText = std::pair<std::string, nlohmann::json>;

BoundText ParseBound(const std::string& text) {
  const std::size_t equals = text.find('=');
  if (equals == std::string::npos || equals == 0) throw InputError("--bound " + text, "expected field.path=low,high");
  BoundText bound;
  bound.first = io::NormalisePath(Trim(text.substr(0, equals)), text);
  const std::string value = Trim(text.substr(equals + 1));
  for (const std::string& candidate : {value, "[" + value + "]"}) {
    try {
      bound.second = nlohmann::json::parse(candidate);
      return bound;
    } catch (const nlohmann::json::exception&) {
    }
  }
  throw InputError("--bound " + bound.first, "expected low,high or [[low, ...], [high, ...]], got '" + value + "'");
}

// The bounds of a field of `size` numbers from its --bound value.
void BoundsFromJson(const BoundText& bound, int size, Eigen::VectorXd& lower, Eigen::VectorXd& upper) {
  const std::string where = "--bound " + bound.first;
  const std::string expected =
      size == 1 ? "low,high" : fmt::format("[[low x {}], [high x {}]] or low,high for every component", size, size);
  const nlohmann::json& v = bound.second;
  if (!v.is_array() || v.size() != 2) throw InputError(where, "expected " + expected + ", got " + v.dump());
  lower.resize(size);
  upper.resize(size);
  for (int side = 0; side < 2; ++side) {
    const nlohmann::json& corner = v[static_cast<std::size_t>(side)];
    Eigen::VectorXd& out = side == 0 ? lower : upper;
    if (corner.is_number()) {
      out.setConstant(corner.get<double>());
    } else if (corner.is_array() && static_cast<int>(corner.size()) == size &&
               std::all_of(corner.begin(), corner.end(), [](const nlohmann::json& x) { return x.is_number(); })) {
      for (int c = 0; c < size; ++c) out(c) = corner[static_cast<std::size_t>(c)].get<double>();
    } else {
      throw InputError(where, "expected " + expected + ", got " + v.dump());
    }
  }
  for (int c = 0; c < size; ++c) {
    if (!(std::isfinite(lower(c)) && std::isfinite(upper(c)) && lower(c) < upper(c))) {
      throw InputError(where, "the lower bound must be below the upper one, got " + v.dump());
    }
  }
}

// Bounds when none are given: a target within 1.5 arm lengths of the base,
// any other field within a factor of 4 of its starting value.
void DefaultBounds(const std::string& path, const Eigen::VectorXd& value, double arm_length_m, Eigen::VectorXd& lower,
                   Eigen::VectorXd& upper) {
  if (path == "target.position") {
    lower = Eigen::VectorXd::Constant(value.size(), -1.5 * arm_length_m);
    upper = Eigen::VectorXd::Constant(value.size(), 1.5 * arm_length_m);
    return;
  }
  lower.resize(value.size());
  upper.resize(value.size());
  for (int c = 0; c < value.size(); ++c) {
    if (value(c) == 0) {
      throw InputError("--params " + path, "no default bounds for a value of 0: give --bound " + path +
                                               (value.size() == 1 ? "=low,high" : "=[[low, ...], [high, ...]]"));
    }
    lower(c) = std::min(value(c) / 4, value(c) * 4);
    upper(c) = std::max(value(c) / 4, value(c) * 4);
  }
}

// The numbers at `path` of the scenario document, or nullopt when the
// field is not numeric.
std::optional<Eigen::VectorXd> NumericField(const nlohmann::json& document, const std::string& path) {
  const nlohmann::json* node = io::FindPath(document, path);
  if (node == nullptr) return std::nullopt;
  if (node->is_number()) return Eigen::VectorXd::Constant(1, node->get<double>());
  if (!node->is_array() || node->empty()) return std::nullopt;
  Eigen::VectorXd values(static_cast<Eigen::Index>(node->size()));
  for (std::size_t c = 0; c < node->size(); ++c) {
    if (!(*node)[c].is_number()) return std::nullopt;
    values(static_cast<Eigen::Index>(c)) = (*node)[c].get<double>();
  }
  return values;
}

Eigen::VectorXd RequireNumericField(const nlohmann::json& document, const std::string& name) {
  if (std::optional<Eigen::VectorXd> value = NumericField(document, name)) return *value;
  const nlohmann::json* node = io::FindPath(document, name);
  throw InputError("--params " + name, node == nullptr
                                           ? "no such scenario field"
                                           : "not a numeric scenario field (its value is " + node->dump() + ")");
}

nlohmann::json ValueJson(const Eigen::VectorXd& value, bool scalar) {
  if (scalar) return value(0);
  return std::vector<double>(value.data(), value.data() + value.size());
}

const BoundText* FindBound(const std::vector<BoundText>& bounds, const std::string& path) {
  for (const BoundText& bound : bounds) {
    if (bound.first == path) return &bound;
  }
  return nullptr;
}

// The scenario of the fields not fitted: the --scenario file, else Table I
// (with the target, when no --set gives one, unset: it must be fitted).
Scenario RestScenario(const FitRequest& request) {
  if (request.scenario) return LoadScenarioFile(*request.scenario, request.overrides).scenario;
  nlohmann::json document = io::ScenarioToJson(Scenario{});
  io::JsonSource source{"Table I defaults", {}};
  io::ApplyOverrides(request.overrides, document, source);
  const bool target_given = document.contains("target") && !document["target"].is_null();
  if (!target_given) document["target"] = {{"position", {1.0, 0.0}}};  // a placeholder, checked below
  Scenario scenario = io::ParseScenario(document, source);
  if (!target_given) scenario.target.reset();
  return scenario;
}

}  // namespace

void AddFitOptions(CLI::App& app, FitCommandLine& line, const std::string& params_flag, bool with_jobs) {
  app.add_option(params_flag, line.params,
                 "scenario fields to fit, comma-separated, each a number or an array of numbers, e.g. "
                 "control.mu_tilde,target.position");
  app.add_option("--bound", line.bounds,
                 "a fitted field's bounds: field=low,high, or for an array field=[[low, ...],[high, ...]] "
                 "(repeatable; default: a target within 1.5 arm lengths of the base, any other field a factor "
                 "of 4 around its starting value)")
      ->take_all()
      ->allow_extra_args(false);
  app.add_option("--cost", line.cost,
                 "cost terms with optional weights: path (bend point s(t)), profile (normalised bend-speed profile), "
                 "kappa (curvature field), centerline (positions), e.g. path,profile=0.5,centerline")
      ->capture_default_str();
  app.add_option("--scenario", line.scenario,
                 "a scenario for the fields not fitted (rod, fluid, control, target, obstacles); default Table I");
  app.add_option(
      "--start", line.start_s,
      "video time [s] of the simulation's t = 0 (default: the last frame at or before the movement's onset)");
  app.add_option("--starts", line.options.starts, "local searches (the first from the starting values)")
      ->capture_default_str();
  app.add_option("--seed", line.options.seed, "seed of the searches' random starting points")->capture_default_str();
  if (with_jobs)
    app.add_option("--jobs", line.options.jobs, "parallel searches (0: one per core)")->capture_default_str();
  app.add_option("--max-iterations", line.options.max_iterations, "iterations per local search")->capture_default_str();
}

FitRequest MakeFitRequest(const FitCommandLine& line, const std::string& params_flag,
                          const std::vector<io::Override>& overrides) {
  FitRequest request;
  for (const std::string& part : SplitList(line.params)) {
    if (part.empty()) {
      throw InputError(params_flag + " " + line.params,
                       "an empty field name (expected e.g. control.mu_tilde,target.position)");
    }
    request.parameters.push_back(io::NormalisePath(part, params_flag));
  }
  request.bounds = line.bounds;
  request.cost = line.cost;
  if (!line.scenario.empty()) request.scenario = line.scenario;
  request.overrides = overrides;
  request.start_s = line.start_s;
  request.options = line.options;
  return request;
}

FitPlan PlanFit(const FitRequest& request) {
  if (request.parameters.empty()) throw InputError("--params", "no field to fit (e.g. --params control.mu_tilde)");
  for (std::size_t i = 0; i < request.parameters.size(); ++i) {
    if (std::count(request.parameters.begin(), request.parameters.end(), request.parameters[i]) > 1) {
      throw InputError("--params " + request.parameters[i], "named twice");
    }
  }
  FitPlan plan;
  plan.request = request;
  plan.weights = ParseCost(request.cost);
  fit::FitCostOptions cost;
  cost.weights = plan.weights;
  cost.Check(OptionsCheck("--cost"));
  request.options.Check(OptionsCheck("fit options"));
  for (const std::string& text : request.bounds) {
    const BoundText bound = ParseBound(text);
    if (std::find(request.parameters.begin(), request.parameters.end(), bound.first) == request.parameters.end()) {
      throw InputError("--bound " + bound.first, "not one of the fitted fields (--params)");
    }
    const nlohmann::json& corner = bound.second.is_array() && !bound.second.empty() ? bound.second[0] : bound.second;
    Eigen::VectorXd lower, upper;
    BoundsFromJson(bound, corner.is_array() ? static_cast<int>(corner.size()) : 1, lower, upper);
    plan.bounds.push_back(bound);
  }
  // The fields exist in the scenario the video will start (its target may
  // still be unset: then it is fitted).
  plan.rest = RestScenario(request);
  nlohmann::json document = io::ScenarioToJson(plan.rest);
  if (!plan.rest.target) {
    Scenario with_target;
    with_target.target = TargetParameters{};
    document["target"] = io::ScenarioToJson(with_target)["target"];
  }
  for (const std::string& name : request.parameters) RequireNumericField(document, name);
  return plan;
}

SessionFit FitSession(const SessionInputs& inputs, const fs::path& out, const FitPlan& plan, bool quiet) {
  const FitRequest& request = plan.request;
  const auto started = std::chrono::steady_clock::now();
  const fs::path reconstruction_file = EnsureReconstruction(inputs, out, quiet);
  const ArmTrajectory video = io::LoadTrajectory(reconstruction_file.string());
  const BendTrack video_bend = io::LoadBend(reconstruction_file.string());
  const std::string where = reconstruction_file.string();

  fit::FitCostOptions cost_options;
  cost_options.weights = plan.weights;
  // The start: --start, else the onset of the video's movement.
  double start_s = 0;
  std::string start_rule;
  if (request.start_s) {
    start_s = *request.start_s;
    start_rule = fmt::format("the first frame at or after --start {:.4g} s", start_s);
  } else {
    try {
      start_s = fit::MovementStartTime(video, video_bend, cost_options.comparison);
    } catch (const InputError& e) {
      throw InputError(where, e.what());
    }
    start_rule = "the last frame at or before the movement's onset";
  }
  try {
    start_s = fit::StartFrameTime(video, start_s);
  } catch (const InputError& e) {
    throw InputError(where, e.what());
  }
  start_rule = fmt::format("video time {:.4g} s: {}", start_s, start_rule);

  Scenario rest = plan.rest;
  const double length_m = inputs.session.arm_length_m;
  rest.rod.length_m = length_m;
  rest.name = fs::path(inputs.session.folder).filename().string() + "_fit";
  rest.comment = "fitted to " + inputs.session.folder + " by octoarm fit";
  const std::vector<BoundText>& bounds = plan.bounds;
  const bool fits_target = std::any_of(request.parameters.begin(), request.parameters.end(),
                                       [](const std::string& p) { return p.rfind("target.", 0) == 0; });
  if (rest.control && !rest.target) {
    if (!fits_target) {
      throw InputError("--params", "the scenario has no target: fit target.position or give --scenario with one");
    }
    rest.target = TargetParameters{};
    if (const BoundText* bound = FindBound(bounds, "target.position")) {
      Eigen::VectorXd lower, upper;
      BoundsFromJson(*bound, 2, lower, upper);
      rest.target->position_m = (lower + upper) / 2;
    } else {
      rest.target->position_m = {length_m, 0};  // straight ahead, at the tip
    }
  }
  Scenario start_scenario;
  try {
    start_scenario = fit::ScenarioFromVideo(video, start_s, rest);
  } catch (const InputError& e) {
    throw InputError(where, e.what());
  }
  const nlohmann::json document = io::ScenarioToJson(start_scenario);

  std::vector<fit::FitParameter> parameters;
  std::vector<bool> scalar;
  for (const std::string& name : request.parameters) {
    const Eigen::VectorXd value = RequireNumericField(document, name);
    fit::FitParameter parameter;
    parameter.name = name;
    parameter.initial = value;
    if (const BoundText* bound = FindBound(bounds, name)) {
      BoundsFromJson(*bound, static_cast<int>(value.size()), parameter.lower, parameter.upper);
    } else {
      DefaultBounds(name, value, length_m, parameter.lower, parameter.upper);
    }
    scalar.push_back(io::FindPath(document, name)->is_number());
    parameters.push_back(parameter);
  }

  const fit::FitCost cost = [&] {
    try {
      return fit::FitCost(video, video_bend, start_s, cost_options);
    } catch (const InputError& e) {
      throw InputError(where, e.what());
    }
  }();
  auto scenario_for = [&](const std::vector<Eigen::VectorXd>& values) {
    std::vector<io::Override> fields;
    for (std::size_t i = 0; i < parameters.size(); ++i) {
      fields.push_back({parameters[i].name, ValueJson(values[i], scalar[i])});
    }
    nlohmann::json fitted = document;
    io::JsonSource source{"fitted scenario", {}};
    io::ApplyOverrides(fields, fitted, source);
    return io::ParseScenario(fitted, source);
  };
  const fit::FitModel model = [&](const std::vector<Eigen::VectorXd>& values,
                                  std::string& failure) -> std::optional<ArmTrajectory> {
    simulation::SimulationResult run;
    try {  // a value the scenario or the simulator refuses is a failed evaluation
      run = simulation::Simulate(scenario_for(values));
    } catch (const InputError& e) {
      failure = e.what();
      return std::nullopt;
    }
    if (run.summary.diverged) {
      failure = fmt::format("the simulation diverged at t = {:.4g} s ({})", run.summary.diverged_at_s,
                            run.summary.divergence_reason);
      return std::nullopt;
    }
    return std::move(run.trajectory);
  };

  fit::FitOptions options = request.options;
  ProgressLine progress(!quiet);
  options.progress = [&](const fit::FitProgress& p) {
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    progress.Update(fmt::format("fit: {} simulations, {} / {} searches done, best cost {}, {:.0f} s", p.evaluations,
                                p.starts_done, p.starts, p.best_cost ? fmt::format("{:.4g}", *p.best_cost) : "-",
                                wall));
  };
  log::Info("fit {}: {} over {}, {} searches, from {}", inputs.session.folder, fmt::join(request.parameters, ", "),
            CostText(cost_options.weights), options.starts, start_rule);
  SessionFit fit;
  fit.start_s = start_s;
  fit.result = fit::FitParameters(model, parameters, cost, options);
  progress.Finish();
  const fit::FitResult& result = fit.result;

  // The fitted scenario, its simulation, and fit.json.
  const Scenario fitted = scenario_for(result.best);
  io::WriteFileAtomic(out / "scenario.json", io::ScenarioToJson(fitted).dump(2) + "\n");
  const SimulationRun run = RunSimulation(fitted, /*quiet=*/true);
  if (run.result.summary.diverged) {
    ReportDivergence(run.result.summary, "the fit's simulation.json was not written");
    throw std::runtime_error(inputs.session.folder + ": the best fit's simulation diverged on a repeat");
  }
  const std::vector<io::InputRecord> records = {io::DescribeInput(reconstruction_file)};
  WriteStageOutput(out / "simulation.json", "simulation", SimulationBody(fitted, run.options, run.result),
                   {io::DescribeInput(out / "scenario.json")});
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  FitFileInputs file;
  file.parameters = &parameters;
  file.scalar = &scalar;
  file.result = &result;
  file.weights = cost_options.weights;
  file.options = &options;
  file.start_s = start_s;
  file.start_rule = start_rule;
  file.wall_seconds = wall;
  io::WriteJsonOutput(out / "fit.json", "fit", FitBody(file), records);

  // The report's section.
  compare::FitReport& report = fit.report;
  report.cost_terms = CostText(cost_options.weights);
  report.start_rule = start_rule;
  report.cost = result.cost;
  report.evaluations = static_cast<int>(result.evaluations.size());
  report.starts = static_cast<int>(result.starts.size());
  report.uncertainty_method = fit::kFitUncertaintyMethod;
  for (const fit::CostProfile& profile : result.profiles) {
    const fit::FitParameter& p = parameters[static_cast<std::size_t>(profile.parameter)];
    const int c = profile.component;
    compare::FitReport::Component component;
    component.name = p.size() == 1 ? p.name : fmt::format("{}[{}]", p.name, c);
    const std::size_t i = static_cast<std::size_t>(profile.parameter);
    component.best = result.best[i](c);
    if (std::isfinite(result.sigma[i](c))) component.sigma = result.sigma[i](c);
    component.interval_lower = result.interval_lower[i](c);
    component.interval_upper = result.interval_upper[i](c);
    component.bound_lower = p.lower(c);
    component.bound_upper = p.upper(c);
    component.values = profile.values;
    component.costs = profile.costs;
    report.components.push_back(component);
  }
  report.path_t_s = cost.path_t_s();
  report.video_path_s_m = cost.path_s_m();
  report.simulated_path_s_m = cost.SimulatedPath(run.result.trajectory);
  log::Info("fit {}: cost {:.4g} after {} simulations, {:.1f} s", inputs.session.folder, result.cost,
            result.evaluations.size(), wall);
  return fit;
}

}  // namespace octoarm::app
