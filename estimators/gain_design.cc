#include "stobench/estimators/gain_design.h"

#include <cmath>
#include <limits>

#include "stobench/estimators/parameter_checks.h"

namespace stobench {
namespace {

void require_q(double q) {
  require(std::isfinite(q) && q > 0.0 && q < 1.0,
          "condition (5): q must lie strictly between 0 and 1, got " + describe_value(q));
}

}  // namespace

double condition5_lambda_infimum(double alpha, double f_plus) {
  require_positive(alpha, "condition (5): alpha");
  require_non_negative(f_plus, "condition (5): f_plus");
  require(alpha > f_plus,
          "condition (5): alpha (" + describe_value(alpha) + ") must exceed f_plus (" + describe_value(f_plus) + ")");
  return std::sqrt(2.0 / (alpha - f_plus)) * (alpha + f_plus);
}

double condition5_lambda_min(double alpha, double f_plus, double q) {
  require_q(q);
  return condition5_lambda_infimum(alpha, f_plus) * (1.0 + q) / (1.0 - q);
}

GainCheck check_condition5(double alpha, double lambda, double f_plus, double q) {
  require_positive(alpha, "condition (5): alpha");
  require_positive(lambda, "condition (5): lambda");
  require_non_negative(f_plus, "condition (5): f_plus");
  require_q(q);
  GainCheck check;
  check.alpha_exceeds_f_plus = alpha > f_plus;
  if (!check.alpha_exceeds_f_plus) {
    check.lambda_min = std::numeric_limits<double>::infinity();
    check.margin = -1.0;
    return check;
  }
  check.lambda_min = condition5_lambda_min(alpha, f_plus, q);
  check.margin = lambda / check.lambda_min - 1.0;
  check.satisfied = lambda > check.lambda_min;
  return check;
}

SuperTwistingGains design_gains_condition5(double f_plus, double q, double lambda_safety) {
  require_positive(f_plus, "gain design: f_plus");
  require_q(q);
  require(std::isfinite(lambda_safety) && lambda_safety > 1.0,
          "gain design: lambda_safety must be > 1 (condition (5) is a strict inequality), got " +
              describe_value(lambda_safety));
  const double alpha = 3.0 * f_plus;
  return {alpha, lambda_safety * condition5_lambda_min(alpha, f_plus, q)};
}

SuperTwistingGains levant_gains(double lipschitz_bound) {
  require_positive(lipschitz_bound, "Levant's rule: lipschitz_bound L");
  return {1.1 * lipschitz_bound, 1.5 * std::sqrt(lipschitz_bound)};
}

nlohmann::json to_json(const GainCheck& check) {
  nlohmann::json j = {
      {"satisfied", check.satisfied}, {"alpha_exceeds_f_plus", check.alpha_exceeds_f_plus}, {"margin", check.margin}};
  // JSON has no infinity: an unbounded lambda_min is written as null, with the reason.
  if (std::isfinite(check.lambda_min)) {
    j["lambda_min"] = check.lambda_min;
  } else {
    j["lambda_min"] = nullptr;
    j["lambda_min_note"] = "no lambda satisfies (5) because alpha <= f_plus";
  }
  return j;
}

}  // namespace stobench
