#pragma once
// Super-twisting second-order sliding-mode velocity observer.
//
// Davila, Fridman and Levant, "Second Order Sliding Mode Observer for Mechanical Systems with
// Coulomb Friction", AMCA 2004. Continuous form, eq. (3)-(4), coordinate by coordinate:
//   x̂1' = x̂2 + λ |x1 − x̂1|^{1/2} sign(x1 − x̂1)
//   x̂2' = f(t, x1, x̂2, u) + α sign(x1 − x̂1)
// run on sampled data, by default in the explicit Euler form (9), with the measured y_i = x1(t_i):
//   x̂1(t_{i+1}) = x̂1(t_i) + δ (x̂2(t_i) + λ |y_i − x̂1(t_i)|^{1/2} sign(y_i − x̂1(t_i)))
//   x̂2(t_{i+1}) = x̂2(t_i) + δ (f(t_i, y_i, x̂2(t_i), u_i) + α sign(y_i − x̂1(t_i)))
// or in the semi-implicit or implicit form (estimators/super_twisting_step.h has the equations,
// sources and accuracy orders), chosen at construction.
// Theorem 1: with α, λ satisfying condition (5) the error reaches zero in finite time;
// Theorem 2: the Euler form keeps |e1| <= γ1 δ² and |e2| <= γ2 δ after convergence.
// sign(0) = 0, the centre of Filippov's set-valued sign.
//
// Equivalent output injection (Utkin, "Sliding Modes in Control and Optimization", 1992, ch. 2;
// the paper's Section 3): the plant is x2' = f(t, x1, x2, u) + ξ, where ξ is what the model omits
// (for the paper's pendulum, the Coulomb term −(Ps/J) sign x2). Once e1 = e2 = 0 for good, e2' = 0
// gives f + ξ = f + α sign(e1) in Filippov's sense: the injection's average, its equivalent value,
// equals ξ. It is recovered by the first-order low-pass filter τ ż = α s − z, discretized exactly
// for an input held over a sample: z ← z + (1 − e^{−δ/τ}) (α s − z). The explicit scheme's s
// switches between ±1 and needs the filter to average; the implicit ones give s in [−1, 1]
// directly, α s = ξ + O(δ), and the filter only smooths. The lag is τ: after a jump of ξ (a
// velocity reversal) the estimate needs a few τ to settle.

#include <cmath>
#include <string_view>
#include <utility>

#include "stobench/estimators/estimator.h"
#include "stobench/estimators/parameter_checks.h"
#include "stobench/estimators/super_twisting_step.h"

namespace stobench {

struct SuperTwistingOptions {
  Discretization discretization = Discretization::kExplicitEuler;
  double injection_time_constant = 0.01;  ///< τ of the equivalent injection's low-pass filter [s]
};

template <NominalModel Model>
class SuperTwistingObserver : public StepsBySample<SuperTwistingObserver<Model>, Model::kDim> {
 public:
  static constexpr int kDim = Model::kDim;
  using V = Vec<kDim>;

  /// Per-coordinate gains of eq. (4).
  struct Gains {
    V alpha;
    V lambda;
  };

  /// The fixed-point iteration on the implicit model term stops when two iterates of x̂2 agree to
  /// this relative tolerance (a few ulps above rounding). After kMaxImplicitIterations without
  /// agreement the step falls back to the semi-implicit one and implicit_fallbacks() counts it.
  /// It contracts by about δ·‖∂f/∂x̂2‖ per iteration (δ Vs/J = 4δ for the paper's pendulum).
  static constexpr double kImplicitTolerance = 1e-14;
  static constexpr int kMaxImplicitIterations = 50;

  /// delta: the sampling interval [s] of the discrete form.
  SuperTwistingObserver(Model model, Gains gains, double delta, SuperTwistingOptions options = {})
      : model_(std::move(model)), gains_(std::move(gains)), delta_(delta), options_(options) {
    require_positive(gains_.alpha, "super_twisting.alpha");
    require_positive(gains_.lambda, "super_twisting.lambda");
    require_positive(delta_, "super_twisting.delta");
    require_positive(options_.injection_time_constant, "super_twisting.injection_time_constant");
    filter_gain_ = -std::expm1(-delta_ / options_.injection_time_constant);
  }

  void reset(const Estimate<kDim>& x0) {
    x_ = x0;
    increment_ = Estimate<kDim>{};
    equivalent_injection_ = V::Zero();
    stepped_ = false;
    implicit_fallbacks_ = 0;
    screen_.clear();
  }

  /// A rejected sample (measurement_screen.h) is replaced by x̂1 itself: e1 = 0, so sign(e1) = 0
  /// and the step is the model's prediction alone, x̂1 += δ x̂2, x̂2 += δ f, with no injection;
  /// the equivalent injection holds its last value.
  const Estimate<kDim>& update(double t, const V& y) noexcept {
    measured_ = screen_.accepts(y);
    if (options_.discretization == Discretization::kExplicitEuler) {
      // The increment computed at t_{i-1} takes x̂ to t_i.
      x_.q += increment_.q;
      x_.qdot += increment_.qdot;
    } else if (stepped_) {
      if (!measured_) {
        predict(options_.discretization == Discretization::kSemiImplicit ? f_
                                                                         : model_.acceleration(t_, y_, x_.qdot, u_));
      } else if (options_.discretization == Discretization::kSemiImplicit) {
        // The model term f_ was evaluated at t_i by propagate.
        V injection;
        x_ = land(y, f_, injection);
        filter_injection(injection);
      } else {
        implicit_step(t, y);
      }
    }
    stepped_ = false;
    t_ = t;
    y_ = measured_ ? y : x_.q;
    return x_;
  }

  void propagate(const V& u) noexcept {
    stepped_ = true;
    if (options_.discretization == Discretization::kExplicitEuler) {
      // Eq. (9), both lines evaluated at t_i before either is applied.
      const V f = model_.acceleration(t_, y_, x_.qdot, u);
      V injection;
      for (int j = 0; j < kDim; ++j) {
        const SuperTwistingIncrement d = explicit_super_twisting_increment(y_[j] - x_.q[j], x_.qdot[j], f[j],
                                                                           gains_.alpha[j], gains_.lambda[j], delta_);
        increment_.q[j] = d.dz1;
        increment_.qdot[j] = d.dz2;
        injection[j] = d.injection;
      }
      if (measured_) filter_injection(injection);
    } else {
      u_ = u;
      // The semi-implicit model term belongs to t_i; the implicit one waits for y_{i+1}.
      if (options_.discretization == Discretization::kSemiImplicit) f_ = model_.acceleration(t_, y_, x_.qdot, u);
    }
  }

  const Estimate<kDim>& estimate() const { return x_; }
  long rejected_measurements() const { return screen_.rejected(); }
  /// Implicit scheme: the steps since reset() whose fixed point was not reached and that took the
  /// semi-implicit step instead (0 for the other schemes).
  long implicit_fallbacks() const { return implicit_fallbacks_; }
  std::string_view name() const { return "super_twisting"; }
  const Gains& gains() const { return gains_; }
  double delta() const { return delta_; }
  const SuperTwistingOptions& options() const { return options_; }
  Discretization discretization() const { return options_.discretization; }
  const Model& model() const { return model_; }

  /// The low-pass filtered injection α s: after convergence, an estimate of ξ, the acceleration
  /// the model omits (see the class comment). Zero at reset.
  const V& equivalent_injection() const { return equivalent_injection_; }

 private:
  /// The implicit scheme: x̂(t_i) to x̂(t_{i+1}) from the new sample y_{i+1} (super_twisting_step.h).
  /// Flattened (everything it calls inlined: the landing, the model's acceleration and its sine):
  /// left to itself, g++ keeps some of them out of line or not depending on what else the
  /// translation unit holds, and the fixed-point iteration then pays a call, spills and the
  /// model's constants at every evaluation.
  [[gnu::flatten]] void implicit_step(double t_next, const V& y_next) {
    V injection;
    // Backward Euler on the model term: φ = f(t_{i+1}, y_{i+1}, x̂2(t_{i+1}), u_i), a fixed point.
    Estimate<kDim> next = land(y_next, model_.acceleration(t_next, y_next, x_.qdot, u_), injection);
    for (int iteration = 1;; ++iteration) {
      const Estimate<kDim> again = land(y_next, model_.acceleration(t_next, y_next, next.qdot, u_), injection);
      const bool converged =
          ((again.qdot - next.qdot).cwiseAbs().array() <= kImplicitTolerance * (1.0 + again.qdot.cwiseAbs().array()))
              .all();
      next = again;
      if (converged) break;
      if (iteration >= kMaxImplicitIterations) {
        // No fixed point (δ too large for the model's velocity Lipschitz constant): this step
        // falls back to the semi-implicit one, the model term at t_i, and is counted.
        ++implicit_fallbacks_;
        next = land(y_next, model_.acceleration(t_, y_, x_.qdot, u_), injection);
        break;
      }
    }
    x_ = next;
    filter_injection(injection);
  }

  /// The implicit injection step from x̂(t_i) with model term phi, and the injection α s it applies.
  Estimate<kDim> land(const V& y_next, const V& phi, V& injection) const {
    Estimate<kDim> next;
    for (int j = 0; j < kDim; ++j) {
      const SuperTwistingPoint p = implicit_super_twisting_step(x_.q[j], x_.qdot[j], y_next[j], phi[j], gains_.alpha[j],
                                                                gains_.lambda[j], delta_);
      next.q[j] = p.z1;
      next.qdot[j] = p.z2;
      injection[j] = p.injection;
    }
    return next;
  }

  /// The model's explicit Euler step alone, for a rejected sample of an implicit scheme.
  void predict(const V& phi) {
    x_.q += delta_ * x_.qdot;
    x_.qdot += delta_ * phi;
  }

  void filter_injection(const V& injection) {
    equivalent_injection_ += filter_gain_ * (injection - equivalent_injection_);
  }

  Model model_;
  Gains gains_;
  double delta_;
  SuperTwistingOptions options_;
  double filter_gain_ = 0.0;  ///< 1 − e^{−δ/τ}
  Estimate<kDim> x_{};
  Estimate<kDim> increment_{};  ///< explicit scheme: the step computed at t_i, applied at t_{i+1}
  V f_ = V::Zero();             ///< semi-implicit scheme: the model term at t_i
  V u_ = V::Zero();             ///< implicit schemes: the input held over [t_i, t_{i+1})
  V equivalent_injection_ = V::Zero();
  bool stepped_ = false;  ///< propagate has run since the last update: the implicit step is due
  bool measured_ = true;  ///< the last sample passed the screen
  long implicit_fallbacks_ = 0;
  MeasurementScreen screen_;
  double t_ = 0.0;
  V y_ = V::Zero();
};

}  // namespace stobench
