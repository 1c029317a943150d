#pragma once
// An estimator of a case run over samples recorded elsewhere (a log, `stobench estimate`), built
// and stepped as every Monte Carlo cell builds and steps it, and scored with the same metrics; the
// cell runner's translation unit holds it, so that the estimators are instantiated once.

#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "bench/study/case_spec.h"
#include "bench/study/cell_runner.h"

namespace stobench {

/// Samples recorded elsewhere (a log), per joint j and sample k: what run_on_recorded feeds an estimator.
struct RecordedSamples {
  const std::vector<double>* t = nullptr;
  const std::vector<std::vector<double>>* y = nullptr;  ///< the measured positions
  const std::vector<std::vector<double>>* u = nullptr;  ///< the known inputs
  /// The velocity the estimates are scored against (with y as the position); null: no metrics.
  const std::vector<std::vector<double>>* reference_velocity = nullptr;
};

/// One estimator of a case run over recorded samples, per joint j and sample k.
struct RecordedEstimates {
  nlohmann::json params;  ///< the estimator's resolved parameters
  std::vector<std::vector<double>> q_hat, qdot_hat;
  /// ξ̂, the acceleration the model leaves out as the estimator estimates it: the super-twisting
  /// observer's equivalent injection, the EKF's friction state as −c s_w(q̂̇); empty for the others.
  std::vector<std::vector<double>> unknown_acceleration_hat;
  std::optional<EstimatorOutcome> outcome;  ///< against the reference velocity, when there is one
  long rejected_measurements = 0;
  double ns_per_step = 0.0;
};

/// The estimator spec of case c (its model of c's plant, its initial estimate, one step per sample)
/// run over samples recorded elsewhere, built and stepped as every cell builds and steps it, and
/// scored, against the reference velocity, with the metrics of every cell. Errors name the
/// estimator's JSON path; the samples must have the plant's joint count.
RecordedEstimates run_on_recorded(const CaseSpec& c, const EstimatorSpec& spec, const RecordedSamples& samples);

}  // namespace stobench
