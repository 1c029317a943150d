// The discretizations of the super-twisting observer on the paper's example: Theorem 2's orders
// for every scheme, and the equivalent injection as a friction estimate.

#include "bench/experiments/discretization_study.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace stobench {
namespace {

TEST(DiscretizationStudy, AccuracyOrdersHoldForEveryDiscretization) {
  // Theorem 2 (and its homogeneity argument, which covers any consistent discretization): max |e1|
  // ∝ δ², max |e2| ∝ δ after convergence. The same bands as the explicit form's own test in
  // paper_example_test: slopes in [1.8, 2.2] and [0.9, 1.1] over δ = 1e-5 .. 1e-3.
  const std::vector<double> deltas{1e-3, 3e-4, 1e-4, 3e-5, 1e-5};
  const DiscretizationStudy study =
      run_discretization_study({}, {kAllDiscretizations.begin(), kAllDiscretizations.end()}, deltas, 0.0);
  ASSERT_EQ(study.fits.size(), kAllDiscretizations.size());
  for (const DiscretizationFit& f : study.fits) {
    ASSERT_TRUE(f.position.has_value()) << discretization_name(f.discretization);
    EXPECT_GE(f.position->slope, 1.8) << discretization_name(f.discretization);
    EXPECT_LE(f.position->slope, 2.2) << discretization_name(f.discretization);
    EXPECT_GE(f.velocity.slope, 0.9) << discretization_name(f.discretization);
    EXPECT_LE(f.velocity.slope, 1.1) << discretization_name(f.discretization);
  }
  // Semi-implicit lands on y_k while sliding, so its max |e1| is below the explicit one at every δ.
  ASSERT_EQ(study.points.size(), kAllDiscretizations.size() * deltas.size());
  for (std::size_t i = 0; i < deltas.size(); ++i) {
    const DiscretizationPoint& explicit_point = study.points[i];
    const DiscretizationPoint& semi_point = study.points[deltas.size() + i];
    ASSERT_EQ(explicit_point.discretization, Discretization::kExplicitEuler);
    ASSERT_EQ(semi_point.discretization, Discretization::kSemiImplicit);
    EXPECT_LT(semi_point.max_position_error, explicit_point.max_position_error) << deltas[i];
  }
}

TEST(DiscretizationStudy, ImplicitVelocityVariesLessThanTheTruthExplicitMore) {
  // On the paper's example at δ = 1e-2. While sliding, the implicit x̂2(t_k) is the backward
  // difference (θ(t_k) − θ(t_{k−1}))/δ, the mean of θ̇ over one interval, and a mean over
  // intervals has no more total variation than θ̇ itself: ratio <= 1. The explicit form's sign
  // switching adds variation on top of the truth's: ratio > 1.
  const DiscretizationStudy study =
      run_discretization_study({}, {kAllDiscretizations.begin(), kAllDiscretizations.end()}, {1e-2, 3e-3}, 0.0);
  for (const DiscretizationPoint& p : study.points) {
    if (p.delta != 1e-2) continue;
    if (p.discretization == Discretization::kExplicitEuler) {
      EXPECT_GT(p.chattering_ratio, 1.0);
    } else {
      EXPECT_LE(p.chattering_ratio, 1.0) << discretization_name(p.discretization);
    }
  }
}

TEST(DiscretizationStudy, ExplicitPointsAreTheorem2Sweep) {
  // One truth for both studies: the explicit scheme's points equal the Theorem 2 sweep's.
  const std::vector<double> deltas{1e-3, 1e-4};
  const DiscretizationStudy study = run_discretization_study({}, {Discretization::kExplicitEuler}, deltas, 0.0);
  const Theorem2Result sweep = run_theorem2_sweep({}, deltas);
  for (std::size_t i = 0; i < deltas.size(); ++i) {
    EXPECT_EQ(study.points[i].max_position_error, sweep.points[i].max_position_error);
    EXPECT_EQ(study.points[i].max_velocity_error, sweep.points[i].max_velocity_error);
  }
}

TEST(DiscretizationStudy, EquivalentInjectionMatchesTheCoulombFriction) {
  // The observer's model omits only the Coulomb term, so after convergence the filtered injection
  // estimates ξ = −(Ps/J) sign θ̇, a level of Ps/J = 0.25/0.05 = 5 rad/s². Band: 5% of that level
  // (0.25 rad/s²), at δ = 1e-5 with τ = 0.01 s, over [0.5, 1.5] s at the samples where θ̇ has kept
  // its sign for 5τ (the filter's lag after a reversal). Nearly the whole window must qualify:
  // θ̇ > 0 there (the pendulum tracks sin t).
  PaperExampleConfig config;
  const double settle_time = 5.0 * config.injection_time_constant;
  const double band = 0.05 * 0.25 / 0.05;
  const long window_samples = std::lround((config.duration - config.accuracy_window_start) / config.delta);
  for (Discretization d : kAllDiscretizations) {
    config.discretization = d;
    const FrictionEstimateError error = friction_estimate_error(config, run_paper_example(config), settle_time);
    EXPECT_GT(error.samples, 0.9 * window_samples) << discretization_name(d);
    EXPECT_LT(error.max_abs_error, band) << discretization_name(d);
  }
}

TEST(DiscretizationStudy, EquivalentInjectionIsRecordedWithEstimateFeedback) {
  // The observer in the loop records its injection too, one value per sample.
  PaperExampleConfig config;
  config.delta = 1e-4;
  config.feedback = ControllerFeedback::kEstimate;
  const PaperExampleRun run = run_paper_example(config);
  ASSERT_EQ(run.equivalent_injection.size(), run.t.size());
  // At t_0, e = π/4 − 0 > 0: the first filtered injection is (1 − e^{−δ/τ}) α > 0.
  EXPECT_GT(run.equivalent_injection.front(), 0.0);
}

TEST(DiscretizationStudy, TotalVariation) {
  const std::vector<double> t{0, 1, 2, 3, 4};
  const std::vector<double> x{0, 2, 1, 1, 4};
  EXPECT_EQ(total_variation_from(t, x, 0.0), 6.0);
  EXPECT_EQ(total_variation_from(t, x, 2.0), 3.0);
}

TEST(DiscretizationStudy, RejectsBadInput) {
  EXPECT_THROW(run_discretization_study({}, {}, {1e-3, 1e-4}, 0.0), std::invalid_argument);
  EXPECT_THROW(run_discretization_study({}, {Discretization::kImplicit}, {1e-3}, 0.0), std::invalid_argument);
  EXPECT_THROW(run_discretization_study({}, {Discretization::kImplicit}, {1e-3, -1e-4}, 0.0), std::invalid_argument);
  PaperExampleConfig config;
  config.injection_time_constant = 0.0;
  EXPECT_THROW(run_paper_example(config), std::invalid_argument);
}

}  // namespace
}  // namespace stobench
