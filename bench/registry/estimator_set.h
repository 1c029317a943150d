#pragma once
// The estimators a run can name: one std::variant of the concrete types for a nominal model, a
// factory from a name and JSON parameters, and the loop that runs one over the samples.
// The type is erased once per run (std::visit around the whole loop), so a step is a direct,
// inlinable call: no virtual call and no allocation per sample.
//
// JSON parameters, per name (a vector parameter is a number, applied to every coordinate, or an
// array of n numbers); errors name the JSON path, e.g. "scenario.estimators[2].params.zeta":
//   super_twisting  alpha, lambda                       (eq. (4), (9))
//                   discretization (optional): explicit_euler (the paper's (9), default),
//                   semi_implicit or implicit (estimators/super_twisting_step.h)
//   luenberger      omega_n, zeta                       (designed error poles)
//   high_gain       a1, a2, epsilon
//   ekf             measurement_variance, acceleration_density, initial_position_variance,
//                   initial_velocity_variance
//   ekf_friction    as ekf, plus friction_walk_density, initial_friction_variance,
//                   friction_sign_width (a number)
//   kalman          noise_density, measurement_variance (constant velocity)
//   kalman_ca       noise_density, measurement_variance (constant acceleration)
//   levant          lipschitz_bound
// estimators/tuning_rules.h gives each name's parameters from what a scenario knows.
// Keys a name does not read are errors (with a "did you mean"), so a typo is never a default.

#include <nlohmann/json.hpp>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "bench/io/json_reader.h"
#include "stobench/estimators/extended_kalman_filter.h"
#include "stobench/estimators/high_gain_observer.h"
#include "stobench/estimators/json_vector.h"
#include "stobench/estimators/kalman_filter.h"
#include "stobench/estimators/levant_differentiator.h"
#include "stobench/estimators/luenberger_observer.h"
#include "stobench/estimators/super_twisting_observer.h"

namespace stobench {

template <NominalModel Model>
using AnyEstimator =
    std::variant<SuperTwistingObserver<Model>, LuenbergerObserver<Model>, HighGainObserver<Model>,
                 ExtendedKalmanFilter<Model, false>, ExtendedKalmanFilter<Model, true>, KalmanFilter<Model::kDim, 2>,
                 KalmanFilter<Model::kDim, 3>, LevantDifferentiator<Model::kDim>>;

/// Every name make_estimator knows, in the order of the side-by-side tables.
std::span<const std::string_view> estimator_names();

/// Each name with one line on what it is (for `stobench list`).
std::vector<std::pair<std::string, std::string>> estimator_catalogue();

/// Splits "a,b,c" into known names; "all" or an empty string gives every name. Throws
/// std::invalid_argument naming an unknown or repeated entry.
std::vector<std::string> parse_estimator_list(std::string_view comma_separated);

/// Throws a JsonInputError at path for an unknown name, with a "did you mean".
void require_known_estimator(std::string_view name, const std::string& path);

/// The params keys that choose estimator `name`'s discrete scheme, not its gains (none for the others).
inline std::vector<std::string> scheme_option_keys(std::string_view name) {
  if (name == "super_twisting") return {"discretization", "injection_time_constant"};
  if (name == "levant") return {"discretization"};
  return {};
}

namespace detail {

template <int N>
Vec<N> read_vec(JsonObjectReader& p, const char* key) {
  return vec_from_json<N>(p.required(key), p.child_path(key));
}

/// The optional "discretization" (super_twisting_step.h; default the paper's explicit_euler) of
/// the super-twisting schemes, and the "injection_time_constant" of those that publish their
/// equivalent injection.
inline SuperTwistingOptions read_super_twisting_options(JsonObjectReader& p, bool publishes_injection) {
  SuperTwistingOptions o;
  std::vector<std::string> names;  // for the reader's "did you mean"
  for (Discretization d : kAllDiscretizations) names.emplace_back(discretization_name(d));
  o.discretization = parse_discretization(p.choice("discretization", names, names.front()));
  if (publishes_injection) {
    o.injection_time_constant = p.positive_number("injection_time_constant", o.injection_time_constant);
  }
  return o;
}

template <NominalModel Model>
AnyEstimator<Model> make_estimator_unchecked(std::string_view name, JsonObjectReader& p, const Model& model,
                                             double delta) {
  constexpr int N = Model::kDim;
  if (name == "super_twisting") {
    return SuperTwistingObserver<Model>(model, {read_vec<N>(p, "alpha"), read_vec<N>(p, "lambda")}, delta,
                                        read_super_twisting_options(p, true));
  }
  if (name == "luenberger") {
    return LuenbergerObserver<Model>(model, {read_vec<N>(p, "omega_n"), read_vec<N>(p, "zeta")}, delta);
  }
  if (name == "high_gain") {
    return HighGainObserver<Model>(model, {read_vec<N>(p, "a1"), read_vec<N>(p, "a2"), read_vec<N>(p, "epsilon")},
                                   delta);
  }
  if (name == "ekf" || name == "ekf_friction") {
    EkfParams<N> e{read_vec<N>(p, "measurement_variance"), read_vec<N>(p, "acceleration_density"),
                   read_vec<N>(p, "initial_position_variance"), read_vec<N>(p, "initial_velocity_variance")};
    if (name == "ekf") return ExtendedKalmanFilter<Model, false>(model, e, delta);
    e.friction_walk_density = read_vec<N>(p, "friction_walk_density");
    e.initial_friction_variance = read_vec<N>(p, "initial_friction_variance");
    e.friction_sign_width = p.number("friction_sign_width");
    return ExtendedKalmanFilter<Model, true>(model, e, delta);
  }
  if (name == "kalman") {
    return KalmanFilter<N, 2>({read_vec<N>(p, "noise_density"), read_vec<N>(p, "measurement_variance")}, delta);
  }
  if (name == "kalman_ca") {
    return KalmanFilter<N, 3>({read_vec<N>(p, "noise_density"), read_vec<N>(p, "measurement_variance")}, delta);
  }
  if (name == "levant") {
    return LevantDifferentiator<N>(read_vec<N>(p, "lipschitz_bound"), delta, read_super_twisting_options(p, false));
  }
  require_known_estimator(name, p.path());
  throw std::logic_error("estimator_names() lists \"" + std::string(name) + "\" but make_estimator does not build it");
}

}  // namespace detail

/// The estimator `name` with the given parameters, for `model` sampled every `delta`.
/// json_path is the estimator's place in its file (e.g. "x.json: $.estimators[2]"): a missing,
/// mistyped or unknown parameter is reported at json_path.params.KEY, and any other
/// std::invalid_argument from the estimator's own checks is prefixed with json_path.
template <NominalModel Model>
AnyEstimator<Model> make_estimator(std::string_view name, const nlohmann::json& params, const Model& model,
                                   double delta, const std::string& json_path) {
  require_known_estimator(name, json_path + ".name");
  try {
    JsonObjectReader p(params, json_path + ".params");
    AnyEstimator<Model> e = detail::make_estimator_unchecked(name, p, model, delta);
    p.finish();
    return e;
  } catch (const JsonInputError&) {
    throw;
  } catch (const std::invalid_argument& error) {
    throw JsonInputError(json_path, "(" + std::string(name) + ") " + error.what());
  }
}

/// Resets the estimator to x0 and steps it over every sample, returning x̂(t_k).
template <NominalModel Model>
std::vector<Estimate<Model::kDim>> run_estimator(AnyEstimator<Model>& estimator,
                                                 std::span<const Sample<Model::kDim>> samples,
                                                 const Estimate<Model::kDim>& x0) {
  std::vector<Estimate<Model::kDim>> out;
  out.reserve(samples.size());
  std::visit(
      [&](auto& e) {
        e.reset(x0);
        for (const Sample<Model::kDim>& s : samples) out.push_back(e.step(s));
      },
      estimator);
  return out;
}

template <NominalModel Model>
std::string_view estimator_name(const AnyEstimator<Model>& estimator) {
  return std::visit([](const auto& e) { return e.name(); }, estimator);
}

template <NominalModel Model>
nlohmann::json estimator_params(const AnyEstimator<Model>& estimator) {
  return std::visit([](const auto& e) { return e.params(); }, estimator);
}

}  // namespace stobench
