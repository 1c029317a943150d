#pragma once
// The part f(t, q, q̇, u) of model (2) that an observer knows, built from a plant.
//   f = M⁻¹(q) (u + d(t) − C(q, q̇) q̇ − [G(q)] − [viscous(q̇)] − [dry(q̇)])
// with the known drive d(t) of a driven plant (mechanical_plant.h). For a dynamic friction law
// (LuGre) the friction terms are its steady state, since the observer cannot know the bristle.
// The paper lets the observer omit terms (Remark 2: "omitting the elasticity term"), so gravity
// and both friction parts are switchable; whatever is left out belongs to the bound f+ of (5).
// The plant is held by value, so a mismatched model is a nominal model of a perturbed plant.

#include <nlohmann/json.hpp>
#include <utility>

#include "stobench/estimators/estimator.h"
#include "stobench/estimators/parameter_checks.h"
#include "stobench/estimators/sign.h"
#include "stobench/plants/json_description.h"
#include "stobench/plants/mechanical_plant.h"

namespace stobench {

/// Which terms of the plant the observer's model contains (inertia, Coriolis and input always).
struct NominalTerms {
  bool gravity = true;
  bool viscous_friction = true;
  bool dry_friction = false;
  SignFunction dry_friction_sign{};  ///< exact by default; smoothed where a Jacobian is taken

  nlohmann::json describe() const {
    return {{"gravity", gravity},
            {"viscous_friction", viscous_friction},
            {"dry_friction", dry_friction},
            {"dry_friction_sign", to_json(dry_friction_sign)}};
  }
};

template <MechanicalPlant Plant>
class PlantNominalModel {
 public:
  static constexpr int kDim = Plant::kDim;
  /// A model of one coordinate is decoupled (DecoupledModel, estimators/estimator.h).
  static constexpr bool kDecoupled = kDim == 1;

  PlantNominalModel(Plant plant, NominalTerms terms) : plant_(std::move(plant)), terms_(terms) {}

  /// f(t, q, q̇, u); T is double, or an autodiff scalar for the EKF's Jacobian.
  template <typename T>
  Vec<kDim, T> acceleration(double t, const Vec<kDim, T>& q, const Vec<kDim, T>& qdot, const Vec<kDim, T>& u) const {
    Vec<kDim, T> generalized_force = u - coriolis_forces(plant_, q, qdot);
    if constexpr (DrivenPlant<Plant>) generalized_force += drive_forces_of(plant_, t).template cast<T>();
    if (terms_.gravity) generalized_force -= plant_.gravity_forces(q);
    for (int j = 0; j < kDim; ++j) {
      if (terms_.viscous_friction) generalized_force[j] -= friction_of(plant_, j).viscous_force(qdot[j]);
      if (terms_.dry_friction)
        generalized_force[j] -= friction_of(plant_, j).dry_force(qdot[j], terms_.dry_friction_sign);
    }
    if constexpr (SingleJointPlant<Plant>) {
      // M = J, a constant: divided as a double, so a dual number's tangent is not divided by a
      // dual J with a zero tangent (the same result, without the zero terms).
      return Vec<1, T>(generalized_force[0] / (plant_.*Plant::kInertia));
    } else {
      return solve_inertia<kDim, T>(mass_matrix(plant_, q), generalized_force);
    }
  }

  const Plant& plant() const { return plant_; }
  const NominalTerms& terms() const { return terms_; }

  nlohmann::json describe() const { return {{"plant", plant_.describe()}, {"terms", terms_.describe()}}; }

 private:
  Plant plant_;
  NominalTerms terms_;
};

/// Model mismatch: the observer's model is the nominal model of a perturbed plant. Every
/// physical parameter (inertial, elastic, gravitational, friction levels) is multiplied by
/// 1 + parameter_fraction; a friction law different from the plant's is obtained by building the
/// nominal plant with another law (plants are templated on it).
struct ModelMismatch {
  double parameter_fraction = 0.0;  ///< e.g. 0.1: the model's parameters are 10 % too large

  void validate() const {
    require(
        std::isfinite(parameter_fraction) && parameter_fraction > -1.0,
        "model_mismatch.parameter_fraction must be a finite number > -1, got " + describe_value(parameter_fraction));
  }
  nlohmann::json describe() const { return {{"parameter_fraction", parameter_fraction}}; }
};

/// The nominal model an observer gets of plant under mismatch (plant.perturbed(factor) scales
/// its parameters).
template <MechanicalPlant Plant>
PlantNominalModel<Plant> mismatched_nominal_model(const Plant& plant, NominalTerms terms,
                                                  const ModelMismatch& mismatch) {
  mismatch.validate();
  return PlantNominalModel<Plant>(plant.perturbed(1.0 + mismatch.parameter_fraction), terms);
}

}  // namespace stobench
