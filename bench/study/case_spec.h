#pragma once
// One grid point of a scenario in typed form: what a Monte Carlo cell runs.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "bench/io/json_error_list.h"
#include "bench/io/json_reader.h"
#include "bench/registry/plant_registry.h"
#include "stobench/plants/controller_feedback.h"
#include "stobench/plants/nominal_model.h"
#include "stobench/plants/sampled_run.h"

namespace stobench {

/// x̂(0): "zero" (the paper's choice), "measured" (x̂1(0) = y(0), x̂2(0) = 0) or given per coordinate.
struct InitialEstimateSpec {
  enum class Kind { kZero, kMeasured, kGiven };
  Kind kind = Kind::kZero;
  std::vector<double> q, qdot;  ///< kGiven: x̂1(0) and x̂2(0)
  std::string path;             ///< its JSON path, for error messages
};

struct EstimatorSpec {
  std::string name;                ///< a name of estimator_names()
  std::string label;               ///< unique within the scenario; defaults to the name
  nlohmann::json params;           ///< the estimator's parameters (a "rule" already resolved), read by make_estimator
  NominalTerms model_terms;        ///< which plant terms the estimator's model contains
  ModelMismatch mismatch;          ///< the model's parameters off by a fraction
  ModelOverrides model_overrides;  ///< the model's named parameters, friction levels, inertia (plant_registry.h)
  InitialEstimateSpec initial_estimate;
  std::string path;     ///< its JSON path (the list element), for error messages
  std::string section;  ///< "estimators[i]": its section in a listing of every error (json_error_list.h)
};

struct CaseSpec {
  nlohmann::json plant;  ///< read by visit_plant
  std::string plant_path;
  std::vector<double> q0, qdot0;
  std::string initial_state_path;
  nlohmann::json controller;  ///< read by make_controller
  std::string controller_path;
  ControllerFeedback feedback = ControllerFeedback::kTrueState;
  SamplingOptions sampling;  ///< with the "measurement" (sensor) and "disturbance" sections; the sensor's
                             ///< seed is the cell's (run_cell)
  std::string disturbance_path;
  std::vector<EstimatorSpec> estimators;
  double position_band = 1e-6;
  double velocity_band = 5e-3;
  double min_dwell = 0.0;  ///< converged = in the band for at least this long at the end; default 10 % of the run
  /// When set, every outcome also has its max errors over [this, duration] (bench/study/cell_runner.h).
  std::optional<double> accuracy_window_start;
  /// metrics.window [t0, t1]: every outcome also has the RMS and max of e1, e2 over it, converged or not.
  std::optional<std::pair<double, double>> window;
};

/// Reads one grid point's scenario (no "sweep"); errors are JsonInputErrors with their paths.
/// path_prefix is prepended to every path (e.g. the file name).
CaseSpec parse_case(const nlohmann::json& scenario, const std::string& path_prefix);

/// The same, reading each section through errors (json_error_list.h): with JsonErrorList::Mode::kListAll
/// the errors of every section are kept there, and the spec holds the sections that were read.
CaseSpec parse_case(const nlohmann::json& scenario, const std::string& path_prefix, JsonErrorList& errors);

/// The initial state as n coordinates (errors when the scenario gives another count).
template <int N>
Estimate<N> initial_state(const CaseSpec& spec) {
  if (spec.q0.size() != N || spec.qdot0.size() != N) {
    throw JsonInputError(spec.initial_state_path,
                         "expected q and qdot of " + std::to_string(N) + " coordinates for this plant, got " +
                             std::to_string(spec.q0.size()) + " and " + std::to_string(spec.qdot0.size()));
  }
  Estimate<N> x0;
  for (int j = 0; j < N; ++j) {
    x0.q[j] = spec.q0[j];
    x0.qdot[j] = spec.qdot0[j];
  }
  return x0;
}

/// The estimator's x̂(0) for n coordinates, y0 being the first measurement (errors when given values have
/// another count).
template <int N>
Estimate<N> initial_estimate_of(const EstimatorSpec& e, const Vec<N>& y0) {
  const InitialEstimateSpec& s = e.initial_estimate;
  Estimate<N> x;
  if (s.kind == InitialEstimateSpec::Kind::kMeasured) x.q = y0;
  if (s.kind == InitialEstimateSpec::Kind::kGiven) {
    if (s.q.size() != N || s.qdot.size() != N) {
      throw JsonInputError(s.path, "expected q and qdot of " + std::to_string(N) + " coordinates for this plant, got " +
                                       std::to_string(s.q.size()) + " and " + std::to_string(s.qdot.size()));
    }
    for (int j = 0; j < N; ++j) {
      x.q[j] = s.q[j];
      x.qdot[j] = s.qdot[j];
    }
  }
  return x;
}

/// The estimator's nominal model of plant (plant_registry.h's estimator_model).
template <class Plant>
auto model_of(const Plant& plant, const EstimatorSpec& e) {
  return estimator_model(plant, e.model_terms, e.mismatch, e.model_overrides);
}

/// Builds everything the case names (plant, controller, estimators) without simulating, so that
/// a bad value is reported before the study starts.
void check_case(const CaseSpec& spec);

/// The same, each part checked through errors (with parse_case's errors, so that what a section with an error
/// left unread is not checked).
void check_case(const CaseSpec& spec, JsonErrorList& errors);

}  // namespace stobench
