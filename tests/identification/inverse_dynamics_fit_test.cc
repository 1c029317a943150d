// Inverse dynamics least squares (identification/inverse_dynamics_fit.h) on simulated logs whose
// parameters are known, and its refusals.

#include "identification/inverse_dynamics_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "identification/log_generator.h"
#include "stobench/plants/coulomb_viscous_friction.h"
#include "stobench/plants/friction_joint.h"

namespace stobench {
namespace {

// A block with Coulomb and viscous friction and an offset, driven by a multisine of 1 N RMS from
// 0.25 to 1.5 Hz, logged at 1 kHz (identification/log_generator.h).
const FrictionJoint<CoulombViscousFriction> kJoint{
    .inertia = 0.5, .gravity = 0.0, .offset = -0.1, .joint_friction = {.coulomb = 0.25, .viscous = 0.4}};

MotionLog simulated_log(double noise) {
  const SamplingOptions sampling{.delta = 1e-3, .duration = 20.0, .truth = {}};
  return generate_log(kJoint, schroeder_multisine<1>(1.0, 0.25, 6), sampling,
                      LogNoise{.position_std = noise, .seed = 7})
      .log;
}

TEST(InverseDynamicsFit, RecoversTheParametersOfANoiseFreeLog) {
  InverseDynamicsOptions o;
  o.fit_offset = true;
  const InverseDynamicsFit fit = inverse_dynamics_fit(simulated_log(0.0), 0, o);
  // What is left is the bias of the pipeline itself: the low-pass smears the Coulomb step at each
  // reversal over a few milliseconds, where sign(q̇) of the filtered velocity is exact. Measured
  // below 0.5 % on this log; 2 % would flag a wrong column or a lost factor.
  constexpr double kPipelineBias = 0.02;
  EXPECT_NEAR(fit.parameter("inertia").value, kJoint.inertia, kPipelineBias * kJoint.inertia);
  EXPECT_NEAR(fit.parameter("viscous").value, 0.4, kPipelineBias * 0.4);
  EXPECT_NEAR(fit.parameter("coulomb").value, 0.25, kPipelineBias * 0.25);
  EXPECT_NEAR(fit.parameter("offset").value, -0.1, kPipelineBias * 0.1);
  EXPECT_LT(fit.relative_error, 0.02);             // measured 0.7 %
  EXPECT_EQ(fit.rows, (20001 - 2 * 50 + 9) / 10);  // the edges dropped, every 10th row kept
  // The same fit on its own log gives its own relative error back.
  EXPECT_DOUBLE_EQ(inverse_dynamics_relative_error(simulated_log(0.0), fit, o), fit.relative_error);
}

TEST(InverseDynamicsFit, NoiseWidensTheStandardErrorsAroundTheTruth) {
  InverseDynamicsOptions o;
  o.fit_offset = true;
  const InverseDynamicsFit clean = inverse_dynamics_fit(simulated_log(0.0), 0, o);
  const InverseDynamicsFit noisy = inverse_dynamics_fit(simulated_log(1e-6), 0, o);
  for (const char* name : {"inertia", "viscous", "coulomb", "offset"}) {
    EXPECT_GT(noisy.parameter(name).standard_error, clean.parameter(name).standard_error) << name;
    // The noisy estimate stays within a few of its standard errors of the noise-free one.
    EXPECT_NEAR(noisy.parameter(name).value, clean.parameter(name).value, 4.0 * noisy.parameter(name).standard_error)
        << name;
  }
}

TEST(InverseDynamicsFit, ALogWithoutMotionIsRankDeficientAndSaysWhatToDo) {
  MotionLog still;
  for (int k = 0; k < 2000; ++k) still.t.push_back(k * 1e-3);
  still.q = {std::vector<double>(2000, 0.3)};
  still.u = {std::vector<double>(2000, 0.0)};
  still.step = 1e-3;
  try {
    inverse_dynamics_fit(still, 0, {});
    ADD_FAILURE() << "a still joint was fitted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("the regressor has rank 0 < 3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("excite the joint more"), std::string::npos) << e.what();
  }
  EXPECT_THROW(inverse_dynamics_fit(still, 1, {}), std::invalid_argument);  // no joint 1
}

}  // namespace
}  // namespace stobench
