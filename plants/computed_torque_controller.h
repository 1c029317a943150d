#pragma once
// Tracking of q_d(t) = a sin(ω t) (per joint) for an n-joint plant, by PD or computed torque
// (Spong, Hutchinson and Vidyasagar 2006, Chapter 8):
//   PD:              τ = Kp e + Kd ė,                                 e = q_d − q
//   computed torque: τ = M(q) (q̈_d + Kd ė + Kp e) + C(q, q̇) q̇ + G(q)
// The computed-torque law uses a model plant (possibly a perturbed one, nominal_model.h), and
// leaves friction to the feedback. It is fed the true state or an estimate (sampled_run.h).

#include <cmath>
#include <nlohmann/json.hpp>
#include <utility>

#include "stobench/estimators/json_vector.h"
#include "stobench/estimators/parameter_checks.h"
#include "stobench/plants/mechanical_plant.h"

namespace stobench {

template <MechanicalPlant Plant>
class TrackingController {
 public:
  static constexpr int kDim = Plant::kDim;
  using V = Vec<kDim>;

  struct Options {
    bool computed_torque = true;     ///< false: plain PD
    V kp = V::Constant(100.0);       ///< Kp > 0 (computed torque: ω_n², per joint)
    V kd = V::Constant(20.0);        ///< Kd > 0 (computed torque: 2 ζ ω_n)
    V amplitude = V::Constant(0.5);  ///< a [rad]
    double omega = 1.0;              ///< ω [rad/s]

    void validate() const {
      require_positive(kp, "tracking.kp");
      require_positive(kd, "tracking.kd");
      require_finite(amplitude, "tracking.amplitude");
      require_finite(omega, "tracking.omega");
    }
    nlohmann::json describe() const {
      return {{"controller", computed_torque ? "computed_torque" : "pd"},
              {"kp", to_json_array<kDim>(kp)},
              {"kd", to_json_array<kDim>(kd)},
              {"reference", "amplitude*sin(omega*t)"},
              {"amplitude", to_json_array<kDim>(amplitude)},
              {"omega", omega}};
    }
  };

  TrackingController(Plant model, Options options) : model_(std::move(model)), options_(std::move(options)) {
    options_.validate();
  }

  V operator()(double t, const V& q, const V& qdot) const {
    const double s = std::sin(options_.omega * t), c = std::cos(options_.omega * t);
    const V e = options_.amplitude * s - q;
    const V edot = options_.amplitude * (options_.omega * c) - qdot;
    const V feedback = options_.kp.cwiseProduct(e) + options_.kd.cwiseProduct(edot);
    if (!options_.computed_torque) return feedback;
    const V qddot_ref = -options_.amplitude * (options_.omega * options_.omega * s);
    return mass_matrix(model_, q) * (qddot_ref + feedback) + coriolis_forces(model_, q, qdot) +
           model_.gravity_forces(q);
  }

  nlohmann::json describe() const {
    nlohmann::json j = options_.describe();
    if (options_.computed_torque) j["model"] = model_.describe();
    return j;
  }

 private:
  Plant model_;
  Options options_;
};

}  // namespace stobench
