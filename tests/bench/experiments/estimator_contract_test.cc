// One contract suite over every estimator of bench/registry/estimator_set.h (the interface of
// estimators/estimator.h): reset, determinism, bad parameters rejected with a clear error, no
// allocation per step, convergence on the paper's example.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <variant>

#include "bench/experiments/paper_example.h"
#include "bench/registry/estimator_set.h"
#include "stobench/plants/nominal_model.h"
#include "stobench/plants/pendulum.h"
#include "tests/support/allocation_counter.h"

namespace stobench {
namespace {

using Model = PlantNominalModel<Pendulum>;

Model paper_model() {
  return Model(Pendulum::paper(), NominalTerms{.gravity = true, .viscous_friction = true, .dry_friction = false});
}

/// The paper's example, run once for the whole suite (the same samples for every estimator).
const PaperExampleRun& paper_run() {
  static const PaperExampleRun run = run_paper_example(PaperExampleConfig{});
  return run;
}

template <class E, const char* kName>
struct Case {
  using Type = E;
  static constexpr const char* name = kName;
};

constexpr char kSuperTwisting[] = "super_twisting";
constexpr char kLuenberger[] = "luenberger";
constexpr char kHighGain[] = "high_gain";
constexpr char kEkf[] = "ekf";
constexpr char kEkfFriction[] = "ekf_friction";
constexpr char kKalman[] = "kalman";
constexpr char kKalmanCa[] = "kalman_ca";
constexpr char kLevant[] = "levant";

template <class C>
class EstimatorContract : public ::testing::Test {
 protected:
  using E = typename C::Type;
  static_assert(Estimator<E>, "every estimator meets the Estimator concept");

  static nlohmann::json params() { return tuned_params(C::name, paper_knowledge(PaperExampleConfig{})); }

  static E make(const nlohmann::json& p = params(), double delta = 1e-5) {
    return std::get<E>(make_estimator(C::name, p, paper_model(), delta, "test"));
  }

  static std::vector<Sample<1>> some_samples(int count) {
    std::vector<Sample<1>> s(count);
    for (int k = 0; k < count; ++k)
      s[k] = {k * 1e-5, Vec<1>(0.3 * std::sin(20.0 * k * 1e-5)), Vec<1>(k % 7 < 3 ? 1.0 : -1.0)};
    return s;
  }
};

using Cases =
    ::testing::Types<Case<SuperTwistingObserver<Model>, kSuperTwisting>, Case<LuenbergerObserver<Model>, kLuenberger>,
                     Case<HighGainObserver<Model>, kHighGain>, Case<ExtendedKalmanFilter<Model, false>, kEkf>,
                     Case<ExtendedKalmanFilter<Model, true>, kEkfFriction>, Case<KalmanFilter<1, 2>, kKalman>,
                     Case<KalmanFilter<1, 3>, kKalmanCa>, Case<LevantDifferentiator<1>, kLevant>>;
TYPED_TEST_SUITE(EstimatorContract, Cases);

TYPED_TEST(EstimatorContract, NameMatchesTheRegistry) {
  const auto e = TestFixture::make();
  EXPECT_EQ(e.name(), TypeParam::name);
  EXPECT_TRUE(e.params().is_object());
}

TYPED_TEST(EstimatorContract, ResetsToTheGivenStateAndForgetsThePast) {
  auto used = TestFixture::make();
  auto fresh = TestFixture::make();
  const auto samples = TestFixture::some_samples(500);
  Estimate<1> x0;
  x0.q[0] = 0.25;
  x0.qdot[0] = -1.5;
  used.reset({});
  for (const auto& s : samples) used.step(s);
  used.reset(x0);
  EXPECT_EQ(used.estimate().q[0], x0.q[0]);
  EXPECT_EQ(used.estimate().qdot[0], x0.qdot[0]);
  fresh.reset(x0);
  for (const auto& s : samples) {
    const Estimate<1> a = used.step(s);
    const Estimate<1> b = fresh.step(s);
    ASSERT_EQ(a.q[0], b.q[0]);
    ASSERT_EQ(a.qdot[0], b.qdot[0]);
  }
}

TYPED_TEST(EstimatorContract, IsDeterministic) {
  // Two instances, the same samples: bit-identical estimates (no hidden state, no randomness).
  auto a = TestFixture::make();
  auto b = TestFixture::make();
  a.reset({});
  b.reset({});
  for (const auto& s : TestFixture::some_samples(1000)) {
    const Estimate<1> ea = a.step(s);
    const Estimate<1> eb = b.step(s);
    ASSERT_EQ(ea.q[0], eb.q[0]);
    ASSERT_EQ(ea.qdot[0], eb.qdot[0]);
  }
}

TYPED_TEST(EstimatorContract, RejectsBadParametersNamingThem) {
  // Every parameter is a positive quantity: −1, 0 (where it must be > 0), NaN are rejected, and
  // the message names the JSON path and the parameter.
  const nlohmann::json good = TestFixture::params();
  for (const auto& [key, value] : good.items()) {
    for (double bad : {-1.0, std::numeric_limits<double>::quiet_NaN()}) {
      nlohmann::json p = good;
      p[key] = bad;
      try {
        TestFixture::make(p);
        ADD_FAILURE() << key << " = " << bad << " was accepted";
      } catch (const std::invalid_argument& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find("test"), std::string::npos) << message;
        EXPECT_NE(message.find(key), std::string::npos) << message;
      }
    }
  }
  nlohmann::json unknown = good;
  unknown["no_such_gain"] = 1.0;
  EXPECT_THROW(TestFixture::make(unknown), std::invalid_argument);
  nlohmann::json missing = good;
  missing.erase(missing.begin());
  EXPECT_THROW(TestFixture::make(missing), std::invalid_argument);
  EXPECT_THROW(TestFixture::make(good, 0.0), std::invalid_argument);
  EXPECT_THROW(TestFixture::make(good, -1e-5), std::invalid_argument);
}

TYPED_TEST(EstimatorContract, StepAllocatesNothing) {
  auto e = TestFixture::make();
  const auto samples = TestFixture::some_samples(1000);
  e.reset({});
  const std::size_t allocations = testing::count_allocations([&] {
    for (const auto& s : samples) e.step(s);
  });
  EXPECT_EQ(allocations, 0u);
}

TYPED_TEST(EstimatorContract, ConvergesOnThePapersExample) {
  // The accuracy the issue asks of the super-twisting observer on the paper's example
  // (noise-free, δ = 1e-5): after t = 0.5 s, |e1| < 1e-6 rad and |e2| < 5e-3 rad/s. Every
  // estimator, tuned by its rule (tuning_rules.h), must reach the same band.
  PaperExampleConfig config;
  config.estimators = {TypeParam::name};
  const std::vector<EstimatorOutcome> s = compare_estimators(config);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_LT(s[0].max_position_error_in_window.value(), 1e-6);
  EXPECT_LT(s[0].max_velocity_error_in_window.value(), 5e-3);
  EXPECT_TRUE(s[0].velocity.convergence_time.has_value());
  EXPECT_TRUE(std::isfinite(s[0].velocity.peak));
}

/// The paper's samples with one sample in 100 replaced by `bad` (from 0.05 s on, so that the
/// corrupted samples fall in the transient and after convergence alike).
std::vector<Sample<1>> corrupted_paper_samples(double bad, long& corrupted) {
  std::vector<Sample<1>> samples = paper_run().samples;
  corrupted = 0;
  for (std::size_t k = 5000; k < samples.size(); k += 100, ++corrupted) samples[k].y[0] = bad;
  return samples;
}

TYPED_TEST(EstimatorContract, SkipsAndCountsBadSamplesAndStaysAccurate) {
  // The policy of estimators/measurement_screen.h: NaN, ±Inf and out-of-range samples are never
  // used, the state stays finite, the count is exact, and with 1 % of the samples lost the
  // estimator still meets the accuracy bands of ConvergesOnThePapersExample (a lost sample is one
  // prediction step: its error is O(δ·f+) = 1.7e-4 rad/s for the STO, far inside 5e-3).
  const PaperExampleRun& run = paper_run();
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                     -std::numeric_limits<double>::infinity(), 1e12}) {
    long corrupted = 0;
    const std::vector<Sample<1>> samples = corrupted_paper_samples(bad, corrupted);
    auto e = TestFixture::make();
    e.reset({});
    double max_e1 = 0.0, max_e2 = 0.0;
    for (std::size_t k = 0; k < samples.size(); ++k) {
      const Estimate<1> x = e.step(samples[k]);
      ASSERT_TRUE(std::isfinite(x.q[0]) && std::isfinite(x.qdot[0])) << "bad sample " << bad << ", step " << k;
      if (run.t[k] >= 0.5) {
        max_e1 = std::max(max_e1, std::abs(run.truth[k].q[0] - x.q[0]));
        max_e2 = std::max(max_e2, std::abs(run.truth[k].qdot[0] - x.qdot[0]));
      }
    }
    EXPECT_EQ(e.rejected_measurements(), corrupted) << bad;
    EXPECT_LT(max_e1, 1e-6) << bad;
    EXPECT_LT(max_e2, 5e-3) << bad;
    e.reset({});
    EXPECT_EQ(e.rejected_measurements(), 0) << "reset clears the count";
  }
}

TYPED_TEST(EstimatorContract, ARejectedSampleIsNeverUsedWhateverItsValue) {
  // The estimate after a rejected sample cannot depend on the corrupted value: NaN, +Inf and 1e12
  // at the same instants give bit-identical runs.
  long corrupted = 0;
  std::vector<std::vector<Estimate<1>>> runs;
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(), 1e12}) {
    const std::vector<Sample<1>> samples = corrupted_paper_samples(bad, corrupted);
    auto e = TestFixture::make();
    e.reset({});
    std::vector<Estimate<1>> estimates;
    for (std::size_t k = 0; k < 20000; ++k) estimates.push_back(e.step(samples[k]));
    runs.push_back(estimates);
  }
  for (std::size_t r = 1; r < runs.size(); ++r) {
    for (std::size_t k = 0; k < runs[0].size(); ++k) {
      ASSERT_EQ(runs[r][k].q[0], runs[0][k].q[0]) << "step " << k;
      ASSERT_EQ(runs[r][k].qdot[0], runs[0][k].qdot[0]) << "step " << k;
    }
  }
}

}  // namespace
}  // namespace stobench
