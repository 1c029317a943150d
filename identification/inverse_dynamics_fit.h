#pragma once
// The inverse dynamic identification model fitted by least squares (IDIM-LS; Gautier, "Dynamic
// identification of robots with power model", ICRA 1997), the reference pipeline of the EMPS
// benchmark (Janot, Gautier and Brunot 2019), for one joint:
//   J q̈ + Fv q̇ + Fc sign(q̇) [+ G sin q] [+ c] = u
// with q̇ and q̈ the central differences of the position filtered forward and backward by a
// Butterworth low-pass (zero_phase_filter.h), the first and last edge samples dropped, every
// column and the force decimated alike (parallel decimation: each low-passed, then every r-th
// sample), and ordinary least squares: θ = argmin ‖y − X θ‖, standard errors from
// σ̂² (XᵀX)⁻¹ with σ̂² = ‖y − X θ‖² / (rows − parameters). Unlike `identify`, it is linear in the
// parameters and needs no starting point; it takes the sign of the filtered velocity as exact.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "identification/friction_identification.h"
#include "identification/log_csv.h"

namespace stobench {

struct InverseDynamicsOptions {
  int filter_order = 4;      ///< of the Butterworth low-pass on q (even)
  double cutoff = 100.0;     ///< [Hz]
  int edge_samples = 50;     ///< dropped at each end (the filter's and the differences' edges)
  int decimation = 10;       ///< r of the parallel decimation (1: none)
  bool fit_gravity = false;  ///< a column sin q for G
  bool fit_offset = false;   ///< a column of ones for c

  void validate() const;
  nlohmann::json describe() const;
};

struct InverseDynamicsFit {
  int joint = 0;
  std::vector<ParameterEstimate> parameters;  ///< inertia, viscous, coulomb [, gravity] [, offset]
  long rows = 0;                              ///< after the edges and the decimation
  double relative_error = 0.0;                ///< ‖y − X θ‖ / ‖y‖ on the fitted log

  /// The estimate of a parameter by name (throws std::invalid_argument if there is none).
  const ParameterEstimate& parameter(const std::string& name) const;
};

/// Fits joint j of the log.
InverseDynamicsFit inverse_dynamics_fit(const MotionLog& log, int joint, const InverseDynamicsOptions& options);

/// ‖y − X θ‖ / ‖y‖ of a fit on another log (cross-validation), through the same pipeline.
double inverse_dynamics_relative_error(const MotionLog& log, const InverseDynamicsFit& fit,
                                       const InverseDynamicsOptions& options);

nlohmann::json to_json(const InverseDynamicsFit& fit);

}  // namespace stobench
