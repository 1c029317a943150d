#include "stobench/estimators/high_gain_observer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "stobench/plants/mass_spring.h"
#include "stobench/plants/nominal_model.h"

namespace stobench {
namespace {

using Model = PlantNominalModel<MassSpring>;

Model free_mass() { return Model(MassSpring{}, NominalTerms{}); }

/// Peak |e2| from e(0) = (1, 0) on a resting mass (x = 0, f = 0), over [0, duration].
double peak_velocity_error(double epsilon, double delta, double duration) {
  HighGainObserver<Model> observer(free_mass(), {Vec<1>(2.0), Vec<1>(1.0), Vec<1>(epsilon)}, delta);
  Estimate<1> start;
  start.q[0] = -1.0;  // e1(0) = y − x̂1 = 1
  observer.reset(start);
  double peak = 0.0;
  for (long k = 0; k * delta <= duration; ++k) {
    const Estimate<1> x = observer.step({k * delta, Vec<1>(0.0), Vec<1>(0.0)});
    peak = std::max(peak, std::abs(x.qdot[0]));
  }
  return peak;
}

TEST(HighGainObserver, PeakingGrowsLikeOneOverEpsilon) {
  // a1 = 2, a2 = 1: e2(t) = −(e1(0)/ε²) t e^{−t/ε}, peak |e1(0)| / (e ε) at t = ε (the
  // peaking the paper cites). With δ = ε/1000 Tustin's pole error is O((δ/ε)²) = 1e-6 and the
  // sampled maximum misses the peak by O((δ/ε)²); 0.5 % covers both with margin.
  double previous = 0.0;
  for (double epsilon : {1e-1, 1e-2, 1e-3}) {
    const double peak = peak_velocity_error(epsilon, epsilon / 1000.0, 10.0 * epsilon);
    EXPECT_NEAR(peak * std::numbers::e * epsilon, 1.0, 5e-3) << "epsilon " << epsilon;
    if (previous > 0.0) {
      EXPECT_NEAR(peak / previous, 10.0, 0.05) << "epsilon " << epsilon;
    }
    previous = peak;
  }
}

TEST(HighGainObserver, StaysStableWhenEpsilonIsFarBelowTheSamplingInterval) {
  // ε = δ/100: forward Euler would diverge (its poles 1 − δ/ε = −99); Tustin's stay inside the
  // unit circle, so the error decays (slowly, z ≈ −0.98) and never grows above its start.
  const double delta = 1e-3, epsilon = 1e-5;
  HighGainObserver<Model> observer(free_mass(), {Vec<1>(2.0), Vec<1>(1.0), Vec<1>(epsilon)}, delta);
  Estimate<1> start;
  start.q[0] = -1.0;
  observer.reset(start);
  double last = 0.0;
  for (int k = 0; k < 5000; ++k) {
    const Estimate<1> x = observer.step({k * delta, Vec<1>(0.0), Vec<1>(0.0)});
    ASSERT_TRUE(std::isfinite(x.q[0]) && std::isfinite(x.qdot[0]));
    ASSERT_LE(std::abs(x.q[0]), 1.0 + 1e-12);
    last = std::abs(x.q[0]);
  }
  EXPECT_LT(last, 1e-3);
}

TEST(HighGainObserver, RejectsNonHurwitzGains) {
  EXPECT_THROW(HighGainObserver<Model>(free_mass(), {Vec<1>(-2.0), Vec<1>(1.0), Vec<1>(1e-2)}, 1e-3),
               std::invalid_argument);
  EXPECT_THROW(HighGainObserver<Model>(free_mass(), {Vec<1>(2.0), Vec<1>(1.0), Vec<1>(0.0)}, 1e-3),
               std::invalid_argument);
}

}  // namespace
}  // namespace stobench
