// The floors of the step-cost benchmarks compute what the estimators compute: a ratio to a floor
// is meaningful only if the floor does the same work. The operations are the same, in the same
// order, so the comparison is exact (EXPECT_EQ on doubles), over the benchmarks' own inputs.

#include "bench/timing/step_floors.h"

#include <gtest/gtest.h>

#include "bench/experiments/paper_example.h"
#include "bench/timing/benchmark_inputs.h"
#include "bench/timing/step_cost_estimators.h"
#include "stobench/estimators/dual_number.h"
#include "stobench/estimators/super_twisting_observer.h"
#include "stobench/estimators/tuning_rules.h"

namespace stobench {
namespace {

template <int N, class Floor>
void expect_floor_matches_observer(Discretization d) {
  const StepWindow<N>& window = paper_step_window<N>();
  const SuperTwistingFloorGains g;
  SuperTwistingObserver<DecoupledPendulumModel<N>> sto(DecoupledPendulumModel<N>(),
                                                       {Vec<N>::Constant(g.alpha), Vec<N>::Constant(g.lambda)}, g.delta,
                                                       {.discretization = d, .injection_time_constant = 0.01});
  Floor floor(g, DecoupledPendulumModel<N>());
  // From the true state (sliding from the first step) and from x̂ = 0 (the reaching phase, where
  // the implicit forms take their non-sliding branch).
  for (const Estimate<N>& start : {window.x0, Estimate<N>{}}) {
    sto.reset(start);
    floor.reset(start);
    for (int k = 0; k < 4000; ++k) {
      sto.step(window.samples[k]);
      floor.step(window.samples[k]);
      for (int j = 0; j < N; ++j) {
        ASSERT_EQ(sto.estimate().q[j], floor.q(j)) << discretization_name(d) << " step " << k << " coordinate " << j;
        ASSERT_EQ(sto.estimate().qdot[j], floor.qdot(j)) << discretization_name(d) << " step " << k;
        ASSERT_EQ(sto.equivalent_injection()[j], floor.injection(j)) << discretization_name(d) << " step " << k;
      }
    }
  }
}

TEST(StepFloors, ExplicitFloorIsTheObserverBitForBit) {
  expect_floor_matches_observer<1, SuperTwistingExplicitFloor<1>>(Discretization::kExplicitEuler);
  expect_floor_matches_observer<2, SuperTwistingExplicitFloor<2>>(Discretization::kExplicitEuler);
  expect_floor_matches_observer<6, SuperTwistingExplicitFloor<6>>(Discretization::kExplicitEuler);
}

TEST(StepFloors, SemiImplicitFloorIsTheObserverBitForBit) {
  expect_floor_matches_observer<1, SuperTwistingSemiImplicitFloor<1>>(Discretization::kSemiImplicit);
  expect_floor_matches_observer<2, SuperTwistingSemiImplicitFloor<2>>(Discretization::kSemiImplicit);
  expect_floor_matches_observer<6, SuperTwistingSemiImplicitFloor<6>>(Discretization::kSemiImplicit);
}

TEST(StepFloors, ImplicitFloorIsTheObserverBitForBit) {
  expect_floor_matches_observer<1, SuperTwistingImplicitFloor<1>>(Discretization::kImplicit);
  expect_floor_matches_observer<2, SuperTwistingImplicitFloor<2>>(Discretization::kImplicit);
  expect_floor_matches_observer<6, SuperTwistingImplicitFloor<6>>(Discretization::kImplicit);
}

/// The bandwidth the tuning rules give every linear baseline on the noise-free paper example:
/// ω = ω_s = 2π / (20 δ) (estimators/tuning_rules.h). A rounding difference in the position
/// estimate reaches the velocity estimate multiplied by about ω (the velocity is the position's
/// innovation times a gain of that order), so velocity tolerances are position tolerances × ω.
const double kRuleBandwidth = sampling_bandwidth(PaperExampleConfig{}.delta);

/// Steps a baseline and its floor over the benchmarks' inputs, from the true state and from
/// x̂ = 0, comparing the estimates after every step: q at relative tolerance rel, q̇ at
/// rel · ω (kRuleBandwidth); rel = 0: bit for bit.
template <int N, class Estimator, class Floor>
void expect_floor_tracks(Estimator estimator, Floor floor, double rel, const char* what) {
  const StepWindow<N>& window = paper_step_window<N>();
  for (const Estimate<N>& start : {window.x0, Estimate<N>{}}) {
    estimator.reset(start);
    floor.reset(start);
    for (int k = 0; k < 4000; ++k) {
      const Estimate<N>& x = estimator.step(window.samples[k]);
      floor.step(window.samples[k]);
      for (int j = 0; j < N; ++j) {
        if (rel == 0.0) {
          ASSERT_EQ(x.q[j], floor.q(j)) << what << " step " << k << " coordinate " << j;
          ASSERT_EQ(x.qdot[j], floor.qdot(j)) << what << " step " << k << " coordinate " << j;
        } else {
          const double position_tolerance = rel * (1.0 + std::abs(x.q[j]));
          ASSERT_NEAR(x.q[j], floor.q(j), position_tolerance) << what << " step " << k;
          ASSERT_NEAR(x.qdot[j], floor.qdot(j), position_tolerance * kRuleBandwidth) << what << " step " << k;
        }
      }
    }
  }
}

// Luenberger and high-gain floors do the estimators' operations in the estimators' order.
TEST(StepFloors, LuenbergerFloorIsTheObserverBitForBit) {
  expect_floor_tracks<1>(make_bench_luenberger<1>(), make_luenberger_floor<1>(), 0.0, "luenberger n=1");
  expect_floor_tracks<6>(make_bench_luenberger<6>(), make_luenberger_floor<6>(), 0.0, "luenberger n=6");
}

TEST(StepFloors, HighGainFloorIsTheObserverBitForBit) {
  expect_floor_tracks<1>(make_bench_high_gain<1>(), make_high_gain_floor<1>(), 0.0, "high_gain n=1");
  expect_floor_tracks<2>(make_bench_high_gain<2>(), make_high_gain_floor<2>(), 0.0, "high_gain n=2");
  expect_floor_tracks<6>(make_bench_high_gain<6>(), make_high_gain_floor<6>(), 0.0, "high_gain n=6");
}

// The Kalman floors update the state in place (x1 += δ x2) where the filter multiplies by F
// (Eigen's reductions may sum the same products in another order), so they agree to rounding.
// The filters contract (their steady-state gains place the error poles inside the unit
// circle), so a rounding difference does not grow: 1e-13 relative on q is ~500 ulps, far below
// any error of the math (a missing δ²/2 q̈ term is ~5e-9 rad per step at |q̈| ~ 100 rad/s²).
TEST(StepFloors, KalmanFloorsAreTheFiltersToRounding) {
  constexpr double kRoundingTolerance = 1e-13;
  expect_floor_tracks<1>(make_bench_kalman<1, 2>(), make_kalman_floor<1, 2>(), kRoundingTolerance, "kalman n=1");
  expect_floor_tracks<6>(make_bench_kalman<6, 2>(), make_kalman_floor<6, 2>(), kRoundingTolerance, "kalman n=6");
  expect_floor_tracks<1>(make_bench_kalman<1, 3>(), make_kalman_floor<1, 3>(), kRoundingTolerance, "kalman_ca n=1");
  expect_floor_tracks<6>(make_bench_kalman<6, 3>(), make_kalman_floor<6, 3>(), kRoundingTolerance, "kalman_ca n=6");
}

// The EKF floor propagates the RK4 Jacobian by hand instead of by ceres::Jet, and keeps three
// covariance entries instead of symmetrizing a full matrix: the same math to rounding. The filter
// is stable (its error contracts), so rounding differences stay at the level of a few hundred
// ulps; 1e-13 relative on q leaves that margin, while a wrong Jacobian or covariance term moves
// the gain, and the estimates far beyond it, within the 4000 steps.
TEST(StepFloors, EkfFloorIsTheFilterToRounding) {
  constexpr double kRoundingTolerance = 1e-13;
  expect_floor_tracks<1>(make_bench_ekf<1>(), make_ekf_floor<1>(), kRoundingTolerance, "ekf n=1");
  expect_floor_tracks<2>(make_bench_ekf<2>(), make_ekf_floor<2>(), kRoundingTolerance, "ekf n=2");
}

// The friction-augmented floor, the same way (RK4 Jacobian by hand, six covariance entries) on
// the paper's observer model, whose pendulum the floor's model is: the same 1e-13 margin, which a
// wrong term of the friction's Jacobian (the 1/w of tanh(q̇/w)'s slope, the s ∂c of the product)
// exceeds within the 4000 steps.
TEST(StepFloors, EkfFrictionFloorIsTheFilterToRounding) {
  constexpr double kRoundingTolerance = 1e-13;
  expect_floor_tracks<1>(make_paper_ekf_friction(), make_ekf_friction_floor(), kRoundingTolerance, "ekf_friction n=1");
}

TEST(StepFloors, LevantFloorIsTheDifferentiatorBitForBit) {
  expect_floor_tracks<1>(make_bench_levant<1>(), make_levant_floor<1>(), 0.0, "levant n=1");
  expect_floor_tracks<6>(make_bench_levant<6>(), make_levant_floor<6>(), 0.0, "levant n=6");
}

// The decoupled model at n = 1 is the paper's observer model (PlantNominalModel<Pendulum> with
// gravity and viscous friction), so the floors are the floors of the paper's observer too: the
// same f bit for bit, and on the EKF's dual numbers the same partial derivatives bit for bit (the
// paper model's are checked against their closed forms in tests/plants/autodiff_models_test.cc).
TEST(StepFloors, DecoupledModelIsThePaperModelAtOneCoordinate) {
  using D = Dual<2>;
  const PaperObserver paper = make_paper_observer(PaperExampleConfig{});
  const DecoupledPendulumModel<1> decoupled;
  const nlohmann::json model = estimator_params(paper)["model"];
  const PlantNominalModel<Pendulum> nominal(Pendulum::paper(), NominalTerms{});
  for (double q : {-2.0, -0.3, 0.0, 0.7853981633974483, 3.0}) {
    for (double v : {-4.0, 0.0, 1.5}) {
      for (double u : {-3.0, 1.0}) {
        EXPECT_EQ(decoupled.acceleration(0.0, Vec<1>(q), Vec<1>(v), Vec<1>(u))[0],
                  nominal.acceleration(0.0, Vec<1>(q), Vec<1>(v), Vec<1>(u))[0]);
        const Vec<1, D> qd(D(q, 0)), vd(D(v, 1)), ud{D(u)};
        const D dual = decoupled.acceleration(0.0, qd, vd, ud)[0], expected = nominal.acceleration(0.0, qd, vd, ud)[0];
        EXPECT_EQ(dual.a, expected.a) << "q = " << q << ", v = " << v;
        EXPECT_EQ(dual.v[0], expected.v[0]) << "q = " << q;
        EXPECT_EQ(dual.v[1], expected.v[1]);
      }
    }
  }
  EXPECT_TRUE(model["terms"]["gravity"].get<bool>());
  EXPECT_TRUE(model["terms"]["viscous_friction"].get<bool>());
  EXPECT_FALSE(model["terms"]["dry_friction"].get<bool>());
}

}  // namespace
}  // namespace stobench
