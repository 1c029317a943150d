#pragma once
// High-gain observer on the nominal model (Khalil, "Nonlinear Systems", 3rd ed., §14.5; Atassi
// and Khalil 1999), coordinate by coordinate, with e = y − x̂1:
//   x̂1' = x̂2 + (a1/ε) e,   x̂2' = f(t, y, x̂2, u) + (a2/ε²) e
// with s² + a1 s + a2 Hurwitz (a1, a2 > 0). The error poles are those roots divided by ε, so the
// transient peaks: for a1 = 2, a2 = 1 (double pole at −1/ε) and e(0) = (e1(0), 0),
// e2(t) = −(e1(0)/ε²) t e^{−t/ε}, whose peak is |e1(0)| / (e ε) at t = ε.
//
// Discretization: the bilinear (Tustin) transform of the linear injection dynamics (Dabroom and
// Khalil, "Discrete-time implementation of high-gain observers for numerical differentiation",
// Int. J. Control 72(17), 1999), with the model term f held over the step (its input u is held):
//   (I − δ/2 A_o) x̂_{k+1} = (I + δ/2 A_o) x̂_k + δ B f_k + δ/2 L (y_k + y_{k+1}),
//   A_o = [[−a1/ε, 1], [−a2/ε², 0]],  B = [0, 1]ᵀ,  L = [a1/ε, a2/ε²]ᵀ.
// Tustin maps each error pole s to z = (1 + sδ/2)/(1 − sδ/2), inside the unit circle for every
// Re s < 0: the discrete observer is stable for any ε > 0 at any δ (forward Euler maps the
// double pole −1/ε to 1 − δ/ε and needs ε > δ/2). update(t_{k+1}, y_{k+1}) completes the step,
// so x̂(t_{k+1}) uses y_{k+1}.

#include <Eigen/LU>
#include <array>
#include <string_view>
#include <utility>

#include "stobench/estimators/estimator.h"
#include "stobench/estimators/json_vector.h"
#include "stobench/estimators/parameter_checks.h"

namespace stobench {

template <NominalModel Model>
class HighGainObserver : public StepsBySample<HighGainObserver<Model>, Model::kDim> {
 public:
  static constexpr int kDim = Model::kDim;
  using V = Vec<kDim>;

  struct Gains {
    V a1;
    V a2;
    V epsilon;
  };

  HighGainObserver(Model model, Gains gains, double delta)
      : model_(std::move(model)), gains_(std::move(gains)), delta_(delta) {
    require_positive(gains_.a1, "high_gain.a1");
    require_positive(gains_.a2, "high_gain.a2");
    require_positive(gains_.epsilon, "high_gain.epsilon");
    require_positive(delta_, "high_gain.delta");
    const double h = 0.5 * delta_;
    for (int j = 0; j < kDim; ++j) {
      const double eps = gains_.epsilon[j];
      l1_[j] = gains_.a1[j] / eps;
      l2_[j] = gains_.a2[j] / (eps * eps);
      // (I − h A_o) = [[1 + h l1, −h], [h l2, 1]], inverted in closed form.
      const Eigen::Matrix2d m{{1.0 + h * l1_[j], -h}, {h * l2_[j], 1.0}};
      m_inverse_[j] = m.inverse();
    }
    // Eigen's {} leaves r_ uninitialized until the first propagate; zero it so that a copy of a
    // fresh observer is well defined (and GCC's -Wmaybe-uninitialized has nothing to flag).
    r_.fill(Eigen::Vector2d::Zero());
  }

  void reset(const Estimate<kDim>& x0) {
    x_ = x0;
    has_step_ = false;
    screen_.clear();
  }

  /// A rejected sample (measurement_screen.h) is replaced by the estimate's own extrapolation
  /// x̂1_k + δ x̂2_k, so that its innovation is zero to first order in δ and the step is, to that
  /// order, the model's prediction.
  const Estimate<kDim>& update(double t, const V& y) {
    y_ = screen_.accepts(y) ? y : (x_.q + delta_ * x_.qdot).eval();
    if (has_step_) {
      // x̂_{k+1} = (I − h A_o)⁻¹ (r_k + h L y_{k+1}), r_k from propagate.
      const double h = 0.5 * delta_;
      for (int j = 0; j < kDim; ++j) {
        const Eigen::Vector2d x = m_inverse_[j] * (r_[j] + h * y_[j] * Eigen::Vector2d(l1_[j], l2_[j]));
        x_.q[j] = x[0];
        x_.qdot[j] = x[1];
      }
    }
    t_ = t;
    return x_;
  }

  void propagate(const V& u) {
    // r_k = (I + h A_o) x̂_k + δ B f_k + h L y_k
    const double h = 0.5 * delta_;
    const V f = model_.acceleration(t_, y_, x_.qdot, u);
    for (int j = 0; j < kDim; ++j) {
      const double x1 = x_.q[j], x2 = x_.qdot[j];
      r_[j] = Eigen::Vector2d((1.0 - h * l1_[j]) * x1 + h * x2 + h * l1_[j] * y_[j],
                              -h * l2_[j] * x1 + x2 + delta_ * f[j] + h * l2_[j] * y_[j]);
    }
    has_step_ = true;
  }

  const Estimate<kDim>& estimate() const { return x_; }
  long rejected_measurements() const { return screen_.rejected(); }
  std::string_view name() const { return "high_gain"; }

  nlohmann::json params() const {
    return {{"a1", to_json_array(gains_.a1)},           {"a2", to_json_array(gains_.a2)},
            {"epsilon", to_json_array(gains_.epsilon)}, {"delta", delta_},
            {"discretization", "bilinear_tustin"},      {"model", model_.describe()}};
  }

 private:
  Model model_;
  Gains gains_;
  double delta_;
  V l1_ = V::Zero();
  V l2_ = V::Zero();
  std::array<Eigen::Matrix2d, kDim> m_inverse_{};
  std::array<Eigen::Vector2d, kDim> r_{};
  bool has_step_ = false;
  Estimate<kDim> x_{};
  double t_ = 0.0;
  V y_ = V::Zero();
  MeasurementScreen screen_;
};

}  // namespace stobench
