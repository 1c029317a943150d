#pragma once
// Luenberger observer on the nominal model, coordinate by coordinate, with the measured
// position in the model as in the paper's observer (3):
//   x̂1' = x̂2 + l1 (y − x̂1),   x̂2' = f(t, y, x̂2, u) + l2 (y − x̂1)
// (Luenberger, IEEE Trans. Mil. Electron. 8, 1964). The continuous error poles are the roots of
// s² + 2ζωn s + ωn².
//
// Discretization: a predictor-corrector filter, the form of Franklin, Powell and Workman,
// "Digital Control of Dynamic Systems" (3rd ed., §8.2, the current estimator):
//   correct  (update):    x̂_k = x̂_k⁻ + L_d (y_k − x̂1_k⁻)
//   predict  (propagate): x̂1⁻ = x̂1 + δ x̂2 + δ²/2 a,  x̂2⁻ = x̂2 + δ a,  a = f(t_k, y_k, x̂2_k, u_k)
// The prediction is exact for the double integrator with the acceleration held over the step
// (zero-order hold), so the prior error follows e⁻_{k+1} = Φ (I − L_d C) e⁻_k with
// Φ = [[1, δ], [0, 1]], C = [1, 0]. L_d is chosen so that the eigenvalues of Φ (I − L_d C) are
// the designed poles mapped by z = exp(s δ) (pole matching): with z1, z2 the mapped poles,
//   trace = 2 − l1 − δ l2 = z1 + z2,  det = 1 − l1 = z1 z2
//   ⇒ l1 = 1 − z1 z2,  l2 = (1 − z1)(1 − z2) / δ.
// The sampled error then decays at exactly the designed continuous rate ζωn, for any δ.

#include <cmath>
#include <string_view>
#include <utility>

#include "stobench/estimators/estimator.h"
#include "stobench/estimators/json_vector.h"
#include "stobench/estimators/parameter_checks.h"

namespace stobench {

/// The discrete correction gains (l1 dimensionless, l2 in 1/s) that place the poles of the
/// prior error of the predictor-corrector form at exp(s δ), s the roots of s² + 2ζωn s + ωn².
struct PoleMatchedGains {
  double l1 = 0.0;
  double l2 = 0.0;
};

inline PoleMatchedGains pole_matched_gains(double omega_n, double zeta, double delta) {
  // z1 z2 = exp(−2ζωn δ) in every case; z1 + z2 is 2 e^{−ζωnδ} cos(ωd δ) for complex poles,
  // 2 e^{−ζωnδ} cosh(σ δ) for real ones (ωd = ωn sqrt(1 − ζ²), σ = ωn sqrt(ζ² − 1)).
  const double product = std::exp(-2.0 * zeta * omega_n * delta);
  const double decay = std::exp(-zeta * omega_n * delta);
  const double sum = zeta < 1.0 ? 2.0 * decay * std::cos(omega_n * std::sqrt(1.0 - zeta * zeta) * delta)
                                : 2.0 * decay * std::cosh(omega_n * std::sqrt(zeta * zeta - 1.0) * delta);
  return {1.0 - product, (1.0 - sum + product) / delta};
}

template <NominalModel Model>
class LuenbergerObserver : public StepsBySample<LuenbergerObserver<Model>, Model::kDim> {
 public:
  static constexpr int kDim = Model::kDim;
  using V = Vec<kDim>;

  /// The designed continuous error dynamics, per coordinate: natural frequency ωn [rad/s] and
  /// damping ζ.
  struct Gains {
    V omega_n;
    V zeta;
  };

  LuenbergerObserver(Model model, Gains gains, double delta)
      : model_(std::move(model)), gains_(std::move(gains)), delta_(delta) {
    require_positive(gains_.omega_n, "luenberger.omega_n");
    require_positive(gains_.zeta, "luenberger.zeta");
    require_positive(delta_, "luenberger.delta");
    for (int j = 0; j < kDim; ++j) {
      const PoleMatchedGains g = pole_matched_gains(gains_.omega_n[j], gains_.zeta[j], delta_);
      l1_[j] = g.l1;
      l2_[j] = g.l2;
    }
  }

  void reset(const Estimate<kDim>& x0) {
    x_ = x0;
    prior_ = x0;
    screen_.clear();
  }

  /// A rejected sample (measurement_screen.h) is replaced by its prediction x̂1_k⁻: the innovation
  /// is zero and x̂_k = x̂_k⁻, the model's prediction alone.
  const Estimate<kDim>& update(double t, const V& y) {
    y_ = screen_.accepts(y) ? y : prior_.q;
    // x̂_k = x̂_k⁻ + L_d (y_k − x̂1_k⁻)
    const V e = y_ - prior_.q;
    x_.q = prior_.q + l1_.cwiseProduct(e);
    x_.qdot = prior_.qdot + l2_.cwiseProduct(e);
    t_ = t;
    return x_;
  }

  void propagate(const V& u) {
    // x̂⁻_{k+1} = Φ x̂_k + Γ a_k, a_k held over [t_k, t_k + δ)
    const V a = model_.acceleration(t_, y_, x_.qdot, u);
    prior_.q = x_.q + delta_ * x_.qdot + (0.5 * delta_ * delta_) * a;
    prior_.qdot = x_.qdot + delta_ * a;
  }

  const Estimate<kDim>& estimate() const { return x_; }
  long rejected_measurements() const { return screen_.rejected(); }
  std::string_view name() const { return "luenberger"; }
  const V& l1() const { return l1_; }
  const V& l2() const { return l2_; }

  nlohmann::json params() const {
    return {{"omega_n", to_json_array(gains_.omega_n)},
            {"zeta", to_json_array(gains_.zeta)},
            {"delta", delta_},
            {"discretization", "predictor_corrector_pole_matched"},
            {"l1", to_json_array(l1_)},
            {"l2", to_json_array(l2_)},
            {"model", model_.describe()}};
  }

 private:
  Model model_;
  Gains gains_;
  double delta_;
  V l1_ = V::Zero();
  V l2_ = V::Zero();
  Estimate<kDim> x_{};      ///< x̂_k, the corrected estimate at the last sample
  Estimate<kDim> prior_{};  ///< x̂⁻_{k+1}, the prediction for the next sample
  double t_ = 0.0;
  V y_ = V::Zero();
  MeasurementScreen screen_;
};

}  // namespace stobench
