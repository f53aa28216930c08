#include "fit/fit.h"

#include <cmath>
#include <string>

#include "core/error.h"
#include "fit/evaluator.h"
#include "fit/search.h"
#include "fit/uncertainty.h"

namespace octoarm::fit {
namespace {

// Throws InputError naming the first parameter whose bounds or initial value are not usable.
void CheckParameters(const std::vector<FitParameter>& parameters) {
  if (parameters.empty()) throw InputError("fit", "no parameter to fit");
  for (const FitParameter& p : parameters) {
    const std::string where = "fit parameter " + p.name;
    if (p.size() == 0 || p.upper.size() != p.size() || p.initial.size() != p.size()) {
      throw InputError(where, "bounds and initial value must have the same, positive size");
    }
    for (int c = 0; c < p.size(); ++c) {
      if (!(std::isfinite(p.lower(c)) && std::isfinite(p.upper(c)) && p.lower(c) < p.upper(c))) {
        throw InputError(where, "the lower bound must be below the upper one, got [" + FormatNumber(p.lower(c)) + ", " +
                                    FormatNumber(p.upper(c)) + "]");
      }
    }
  }
}

}  // namespace

void FitOptions::Check(const OptionsCheck& check) const {
  // The upper bounds are plausible sizes (each start is a search of many
  // simulations): beyond them a request is a slip that would run for days.
  check.Within("starts", starts, 1, 1000)
      .NonNegative("jobs", jobs)
      .Within("max_iterations", max_iterations, 1, 100000)
      .Between("derivative_step", derivative_step, 0, 0.5)
      .Within("profile_points", profile_points, 2, 10000)
      .NonNegative("function_tolerance", function_tolerance)
      .NonNegative("parameter_tolerance", parameter_tolerance)
      .Within("flat_eigenvalue_ratio", flat_eigenvalue_ratio, 0, 1)
      .Positive("flat_component", flat_component);
}

FitResult FitParameters(const FitModel& model, const std::vector<FitParameter>& parameters, const FitCost& cost,
                        const FitOptions& options) {
  options.Check();
  CheckParameters(parameters);
  const ParameterSpace space(parameters);
  Evaluator evaluator(model, space, cost, options);
  FitResult result;
  SearchFromStarts(evaluator, StartPoints(space, options), result);
  const FitStart& best = BestStart(result);
  const Eigen::VectorXd z_best = best.unit_final;
  result.best = best.final;
  result.cost = *best.cost;
  EstimateUncertainty(evaluator, z_best, result);
  ProfileCost(evaluator, z_best, result);
  WidenToRegion(result);
  return result;
}

}  // namespace octoarm::fit
