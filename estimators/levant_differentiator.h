#pragma once
// Levant's robust exact first-order differentiator (Levant, "Robust exact differentiation via
// sliding mode technique", Automatica 34(3), 1998, eq. (8)), the model-free observer of the
// paper's Remark 2, run on each coordinate of the measured position:
//   z0' = z1 + λ |y − z0|^{1/2} sign(y − z0),   z1' = α sign(y − z0)
// with the gains of Levant's rule for |ÿ| <= L: λ = 1.5 sqrt(L), α = 1.1 L
// (estimators/gain_design.h, levant_gains). It is the super-twisting observer (3) with no model
// (f = 0), so it is run as exactly that, in the same explicit Euler form (9). Levant (1998) and
// Theorem 2 give, with sampling δ, |z0 − y| <= μ0 δ² and |z1 − ẏ| <= μ1 δ; with measurement
// noise bounded by ε, |z1 − ẏ| = O(sqrt(ε)).

#include <nlohmann/json.hpp>
#include <string_view>

#include "stobench/estimators/gain_design.h"
#include "stobench/estimators/super_twisting_observer.h"

namespace stobench {

/// The model that knows nothing: f = 0.
template <int N>
struct ZeroModel {
  static constexpr int kDim = N;
  template <typename T>
  Vec<N, T> acceleration(double, const Vec<N, T>&, const Vec<N, T>&, const Vec<N, T>&) const {
    return Vec<N, T>::Zero();
  }
  nlohmann::json describe() const { return {{"model", "none"}}; }
};

template <int N>
class LevantDifferentiator : public StepsBySample<LevantDifferentiator<N>, N> {
 public:
  static constexpr int kDim = N;
  using V = Vec<N>;

  /// lipschitz_bound: L >= |ÿ_j| for every coordinate j.
  /// options: the discretization of the super-twisting scheme (super_twisting_step.h).
  LevantDifferentiator(const V& lipschitz_bound, double delta, SuperTwistingOptions options = {})
      : lipschitz_bound_(checked(lipschitz_bound)),
        observer_(ZeroModel<N>{}, gains(lipschitz_bound_), delta, options) {}

  void reset(const Estimate<N>& x0) { observer_.reset(x0); }
  const Estimate<N>& update(double t, const V& y) { return observer_.update(t, y); }
  void propagate(const V& u) { observer_.propagate(u); }
  const Estimate<N>& estimate() const { return observer_.estimate(); }
  long rejected_measurements() const { return observer_.rejected_measurements(); }
  std::string_view name() const { return "levant"; }

  nlohmann::json params() const {
    nlohmann::json p = observer_.params();
    p["lipschitz_bound"] = to_json_array(lipschitz_bound_);
    p["gain_rule"] = "levant_1998: lambda = 1.5 sqrt(L), alpha = 1.1 L";
    return p;
  }

 private:
  static V checked(const V& l) {
    require_positive(l, "levant.lipschitz_bound");
    return l;
  }
  static typename SuperTwistingObserver<ZeroModel<N>>::Gains gains(const V& l) {
    typename SuperTwistingObserver<ZeroModel<N>>::Gains g{V::Zero(), V::Zero()};
    for (int j = 0; j < N; ++j) {
      const SuperTwistingGains rule = levant_gains(l[j]);
      g.alpha[j] = rule.alpha;
      g.lambda[j] = rule.lambda;
    }
    return g;
  }

  V lipschitz_bound_;
  SuperTwistingObserver<ZeroModel<N>> observer_;
};

}  // namespace stobench
