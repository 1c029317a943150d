#pragma once
// An identification file (the JSON `stobench identify` writes, schema stobench/identification/v1,
// docs/identification.md) as the source of estimators' gains and nominal model in a scenario:
// `stobench run SCENARIO --identification FILE[=LABEL[:RULE]]`.
//
// For a super_twisting estimator, per joint j of the file:
//   params  α_j, λ_j of the file's gain recommendation RULE: "condition5" (the default; gains of
//           condition (5) of Davila, Fridman and Levant 2004 for the identified f+) or "levant"
//           (Levant 1998's rule with L = f+);
//   model   the terms the file's f+ assumes the observer knows: J, σ2 q̇ (if the identification's
//           nominal_viscous), no dry friction; the identified Coulomb and viscous levels go to
//           model.mismatch.friction and, when J was fitted and the plant has one joint, J to
//           model.mismatch.inertia (plants/nominal_model.h, bench/registry/plant_registry.h).
// For a levant estimator (Levant's differentiator, no model): lipschitz_bound_j = the largest
// |q̈| along the log by the identified model (the file's acceleration_bound), since it must bound
// all of q̈, not only the part a model does not know.
// The scenario's gravity or spring term stays the plant's own (the identified G sin q + c is
// reported in the file; a spring is not G sin q). What was applied, with the condition-(5)
// margins, is recorded in the scenario's "identification" list, so the study's table says where
// its gains came from.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace stobench {

inline constexpr const char* kIdentificationSchema = "stobench/identification/v1";

/// What an identification file gives for one joint.
struct IdentifiedJoint {
  double coulomb = 0.0;
  double viscous = 0.0;
  double inertia = 0.0;
  bool inertia_fitted = false;
  double offset = 0.0;  ///< the constant force c of `identify --offset` (0 without it)
  /// The robust σ of the position residuals of the fit: the log's measurement noise as the fit saw it
  /// (0 when the file does not say).
  double position_noise = 0.0;
  double f_plus = 0.0;
  double velocity_range = 0.0;
  double acceleration_bound = 0.0;
  struct Gains {
    double alpha = 0.0, lambda = 0.0, margin = 0.0;
    bool satisfied = false;
  };
  std::optional<Gains> condition5, levant;
};

struct IdentifiedModel {
  std::string source;  ///< "FILE: $"
  bool nominal_viscous = true;
  double k_sigma = 0.0;
  double q = 0.0;
  std::vector<IdentifiedJoint> joints;
};

/// An identification file read and checked (schema, every value used); errors are JsonInputErrors
/// naming file and the JSON path.
IdentifiedModel read_identification(const nlohmann::json& identification, const std::string& file);

/// One --identification FILE[=LABEL[:RULE]].
struct IdentificationUse {
  std::string file;
  std::string label;  ///< empty: every super_twisting and levant estimator of the scenario
  std::string rule;   ///< "condition5" or "levant" (super_twisting only); empty: condition5
};

/// Splits FILE[=LABEL[:RULE]] at the last '=' and, in LABEL, at the last ':' (so a label with a
/// ':' needs an explicit rule); throws std::invalid_argument naming --identification for an
/// empty part or an unknown rule.
IdentificationUse parse_identification_use(const std::string& text);

/// The scenario document with the identification put in place (see above). Errors are
/// JsonInputErrors naming use.file and the path in it, or scenario_source and the path there.
nlohmann::json apply_identification(nlohmann::json scenario, const std::string& scenario_source,
                                    const nlohmann::json& identification, const IdentificationUse& use);

}  // namespace stobench
