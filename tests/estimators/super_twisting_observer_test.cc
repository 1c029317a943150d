#include "stobench/estimators/super_twisting_observer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include <vector>

#include "stobench/plants/mass_spring.h"
#include "stobench/plants/nominal_model.h"
#include "stobench/plants/pendulum.h"
#include "tests/support/allocation_counter.h"

namespace stobench {
namespace {

using PendulumModel = PlantNominalModel<Pendulum>;

PendulumModel paper_model() { return PendulumModel(Pendulum::paper(), NominalTerms{}); }

TEST(SuperTwistingObserver, OneStepIsTheEulerFormNine) {
  const double alpha = 20.0, lambda = 17.0, delta = 1e-3;
  SuperTwistingObserver<PendulumModel> sto(paper_model(), {Vec<1>(alpha), Vec<1>(lambda)}, delta);
  Estimate<1> x0;
  x0.q[0] = 0.1;
  x0.qdot[0] = -0.5;
  sto.reset(x0);
  const double y = 0.3, u = 0.7;
  const Estimate<1>& first = sto.step({0.0, Vec<1>(y), Vec<1>(u)});
  EXPECT_EQ(first.q[0], 0.1);  // x̂(t_0) is the initial state
  const Estimate<1> second = sto.step({delta, Vec<1>(y), Vec<1>(u)});
  // Eq. (9) by hand: e = 0.2 > 0; f = u/J − (MgL/2J) sin y − (Vs/J) x̂2.
  const Pendulum p = Pendulum::paper();
  const double e = y - 0.1;
  const double f = u / p.inertia - 0.5 * p.mass * p.gravity * p.length / p.inertia * std::sin(y) -
                   p.joint_friction.viscous / p.inertia * (-0.5);
  EXPECT_NEAR(second.q[0], 0.1 + delta * (-0.5 + lambda * std::sqrt(e)), 1e-15);
  EXPECT_NEAR(second.qdot[0], -0.5 + delta * (f + alpha), 1e-13);
}

TEST(SuperTwistingObserver, ZeroErrorGivesNoInjection) {
  // sign(0) = 0: with y = x̂1 only the model moves x̂2.
  SuperTwistingObserver<PendulumModel> sto(paper_model(), {Vec<1>(20.0), Vec<1>(17.0)}, 1e-3);
  sto.reset({});
  sto.step({0.0, Vec<1>(0.0), Vec<1>(0.0)});
  const Estimate<1> x = sto.step({1e-3, Vec<1>(0.0), Vec<1>(0.0)});
  EXPECT_EQ(x.q[0], 0.0);
  EXPECT_EQ(x.qdot[0], 0.0);
}

TEST(SuperTwistingObserver, RejectsBadParameters) {
  const auto make = [](double alpha, double lambda, double delta) {
    return SuperTwistingObserver<PendulumModel>(paper_model(), {Vec<1>(alpha), Vec<1>(lambda)}, delta);
  };
  EXPECT_THROW(make(20.0, 17.0, 0.0), std::invalid_argument);
  EXPECT_THROW(make(20.0, 17.0, -1e-5), std::invalid_argument);
  EXPECT_THROW(make(-20.0, 17.0, 1e-5), std::invalid_argument);
  EXPECT_THROW(make(20.0, std::numeric_limits<double>::quiet_NaN(), 1e-5), std::invalid_argument);
  try {
    make(20.0, 17.0, 0.0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("super_twisting.delta"), std::string::npos) << e.what();
  }
}

TEST(SuperTwistingObserver, StepAllocatesNothing) {
  for (Discretization d : kAllDiscretizations) {
    SuperTwistingObserver<PendulumModel> sto(paper_model(), {Vec<1>(20.0), Vec<1>(17.0)}, 1e-5, {.discretization = d});
    sto.reset({});
    const std::size_t allocations = testing::count_allocations([&] {
      for (int k = 0; k < 1000; ++k) sto.step({k * 1e-5, Vec<1>(std::sin(k * 1e-5)), Vec<1>(1.0)});
    });
    EXPECT_EQ(allocations, 0u) << discretization_name(d);
  }
}

// The frictionless oscillator q̈ = −4 q, q(0) = 1: y_k = cos(2 t_k) exactly. The observer's model
// omits the spring (the paper's Remark 2), so ξ = −4 cos 2t, |ξ| <= 4 < α = 20.
using SpringModel = PlantNominalModel<MassSpring>;

SpringModel spring_model_without_spring() {
  return SpringModel(MassSpring{.mass = 1.0, .stiffness = 4.0}, NominalTerms{.gravity = false});
}

struct OscillatorRun {
  std::vector<double> y, q_hat, qdot_hat, injection;
};

OscillatorRun observe_oscillator(Discretization d, double delta, int samples) {
  SuperTwistingObserver<SpringModel> sto(spring_model_without_spring(), {Vec<1>(20.0), Vec<1>(17.0)}, delta,
                                         {.discretization = d});
  sto.reset({});
  OscillatorRun run;
  for (int k = 0; k < samples; ++k) {
    const double t = k * delta;
    const Estimate<1>& x = sto.step({t, Vec<1>(std::cos(2.0 * t)), Vec<1>(0.0)});
    run.y.push_back(std::cos(2.0 * t));
    run.q_hat.push_back(x.q[0]);
    run.qdot_hat.push_back(x.qdot[0]);
    run.injection.push_back(sto.equivalent_injection()[0]);
  }
  return run;
}

double total_variation(const std::vector<double>& x, std::size_t from) {
  double tv = 0.0;
  for (std::size_t k = from + 1; k < x.size(); ++k) tv += std::abs(x[k] - x[k - 1]);
  return tv;
}

TEST(SuperTwistingObserver, ImplicitSlidingIsExactOnTheSamples) {
  // In sliding, the implicit schemes land on x̂1 = y_k exactly, and then x̂2 = (y_k − y_{k−1}) / δ,
  // the backward difference (super_twisting_step.h); sliding persists while |ξ| + O(δ) < α.
  // δ = 1e-2; from t = 1 s on (convergence takes ~0.2 s here). x̂2 to 1e-9: the rounding of
  // (y_k − x̂1) / δ, a few ulps of y ≈ 1 divided by δ, is ~1e-13.
  const double delta = 1e-2;
  for (Discretization d : {Discretization::kSemiImplicit, Discretization::kImplicit}) {
    const OscillatorRun run = observe_oscillator(d, delta, 401);
    for (std::size_t k = 100; k < run.y.size(); ++k) {
      ASSERT_EQ(run.q_hat[k], run.y[k]) << discretization_name(d) << " k = " << k;
      ASSERT_NEAR(run.qdot_hat[k], (run.y[k] - run.y[k - 1]) / delta, 1e-9) << discretization_name(d) << " k = " << k;
    }
  }
}

TEST(SuperTwistingObserver, ImplicitDoesNotChatterWhereExplicitDoes) {
  // Total variation of x̂2 over t in [1, 4] s at δ = 1e-2, against the truth's, ∫|q̈| dt = ∫ 4|cos 2t| dt.
  // Implicit: x̂2 is the backward difference, whose variation equals the truth's to O(δ): within 2%.
  // Explicit: every sign switch moves x̂2 by ~2αδ = 0.4; with a switch every second sample or so
  // over 300 samples that is ~60, against the truth's 4 ∫|cos 2t| ≈ 7.7: about 8 times. Asserted:
  // at least 4 times the implicit variation (half that estimate).
  const double delta = 1e-2;
  const std::size_t from = 100;
  const double truth = [&] {
    double tv = 0.0;
    for (int k = 101; k <= 400; ++k)
      tv += std::abs(-2.0 * std::sin(2.0 * k * delta) + 2.0 * std::sin(2.0 * (k - 1) * delta));
    return tv;
  }();
  const double tv_explicit =
      total_variation(observe_oscillator(Discretization::kExplicitEuler, delta, 401).qdot_hat, from);
  for (Discretization d : {Discretization::kSemiImplicit, Discretization::kImplicit}) {
    const double tv = total_variation(observe_oscillator(d, delta, 401).qdot_hat, from);
    EXPECT_NEAR(tv / truth, 1.0, 0.02) << discretization_name(d);
    EXPECT_GT(tv_explicit, 4.0 * tv) << discretization_name(d);
  }
}

TEST(SuperTwistingObserver, EquivalentInjectionRecoversTheOmittedSpring) {
  // ξ = −4 cos 2t (the spring the model omits). The first-order filter (τ = 0.01 s) passes the
  // sinusoid ξ of ω = 2 rad/s with the error 4 |1 − 1/(1 + iωτ)| = 4 ωτ / sqrt(1 + ω²τ²) ≈ 0.08.
  // Implicit schemes: α s = ξ + O(δ), so the error is that bound + 1e-3 (δ = 1e-5 times |ξ''| ~ 16,
  // with margin). Explicit: its ±α switching adds a ripple ~ α (dwell of one sign) / τ; band
  // 0.2 rad/s² (5% of |ξ|max). Over t in [1, 2] s.
  const double delta = 1e-5, omega = 2.0, tau = 0.01;
  const double filter_error = 4.0 * omega * tau / std::sqrt(1.0 + omega * omega * tau * tau);
  for (Discretization d : kAllDiscretizations) {
    const OscillatorRun run = observe_oscillator(d, delta, 200001);
    double worst = 0.0;
    for (std::size_t k = 100000; k < run.y.size(); ++k) {
      worst = std::max(worst, std::abs(run.injection[k] + 4.0 * std::cos(omega * k * delta)));
    }
    const double band = d == Discretization::kExplicitEuler ? 0.2 : filter_error + 1e-3;
    EXPECT_LT(worst, band) << discretization_name(d);
  }
}

TEST(SuperTwistingObserver, ImplicitModelTermRejectsATooLargeStep) {
  // Vs/J = 2000 s⁻¹ with δ = 1e-2: the fixed point iteration on x̂2 expands by δ Vs/J = 20 and
  // cannot converge; the observer throws instead of returning NaN.
  Pendulum stiff = Pendulum::paper();
  stiff.joint_friction.viscous = 100.0;
  SuperTwistingObserver<PendulumModel> sto(PendulumModel(stiff, NominalTerms{}), {Vec<1>(20.0), Vec<1>(17.0)}, 1e-2,
                                           {.discretization = Discretization::kImplicit});
  Estimate<1> x0;
  x0.qdot[0] = 1.0;
  sto.reset(x0);
  sto.step({0.0, Vec<1>(0.0), Vec<1>(0.0)});
  try {
    sto.step({1e-2, Vec<1>(0.0), Vec<1>(0.0)});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("super_twisting.delta"), std::string::npos) << e.what();
  }
}

TEST(SuperTwistingObserver, ParamsDescribeTheGainsAndModel) {
  SuperTwistingObserver<PendulumModel> sto(paper_model(), {Vec<1>(20.0), Vec<1>(17.0)}, 1e-5);
  const nlohmann::json p = sto.params();
  EXPECT_EQ(p["alpha"][0], 20.0);
  EXPECT_EQ(p["lambda"][0], 17.0);
  EXPECT_EQ(p["model"]["terms"]["dry_friction"], false);
  EXPECT_EQ(p["discretization"], "explicit_euler");
  SuperTwistingObserver<PendulumModel> implicit(
      paper_model(), {Vec<1>(20.0), Vec<1>(17.0)}, 1e-5,
      {.discretization = Discretization::kImplicit, .injection_time_constant = 0.02});
  EXPECT_EQ(implicit.params()["discretization"], "implicit");
  EXPECT_EQ(implicit.params()["injection_time_constant"], 0.02);
}

TEST(SuperTwistingObserver, RejectsABadInjectionTimeConstant) {
  for (double tau : {0.0, -1.0, std::numeric_limits<double>::infinity()}) {
    EXPECT_THROW(SuperTwistingObserver<PendulumModel>(paper_model(), {Vec<1>(20.0), Vec<1>(17.0)}, 1e-5,
                                                      {.injection_time_constant = tau}),
                 std::invalid_argument)
        << tau;
  }
}

}  // namespace
}  // namespace stobench
