#pragma once
// One controller type per plant for the scenario runner: a variant over every controller and
// open-loop input of plants/, so the sampling loop and the estimators in the loop are compiled
// once per plant rather than once per (plant, controller). The controller is called once per
// sample (not per estimator step) and dispatches statically through std::visit.

#include <type_traits>
#include <utility>
#include <variant>

#include "stobench/estimators/types.h"
#include "stobench/plants/computed_torque_controller.h"
#include "stobench/plants/open_loop_inputs.h"
#include "stobench/plants/twisting_controller.h"

namespace stobench {

/// No input at all (u = 0): the plant's free response, e.g. the driven stick-slip rig.
template <int N>
struct ZeroInput {
  void validate() const {}
  Vec<N> operator()(double, const Vec<N>&, const Vec<N>&) const { return Vec<N>::Zero(); }
};

/// ModelPlant is the plant the computed-torque law inverts (the estimators' model family).
template <MechanicalPlant ModelPlant>
class AnyController {
 public:
  static constexpr int kDim = ModelPlant::kDim;
  using Variant = std::variant<ZeroInput<kDim>, TwistingController<kDim>, TrackingController<ModelPlant>,
                               StepInput<kDim>, ChirpInput<kDim>, MultisineInput<kDim>>;

  template <class C>
  requires(!std::is_same_v<std::decay_t<C>, AnyController>) explicit AnyController(C controller)
      : controller_(std::move(controller)) {}

  Vec<kDim> operator()(double t, const Vec<kDim>& q, const Vec<kDim>& qdot) const {
    return std::visit([&](const auto& c) { return c(t, q, qdot); }, controller_);
  }

 private:
  Variant controller_;
};

}  // namespace stobench
