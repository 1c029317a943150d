// The observer's nominal model from a scenario's "model.mismatch" (bench/registry/plant_registry.h):
// one number sets the inertia of every one-joint plant, whatever its parameter is called, and the
// arm, whose M(q) is not one number, refuses it with the JSON path.

#include "bench/registry/plant_registry.h"

#include <gtest/gtest.h>

#include <string>

#include "bench/io/json_reader.h"

namespace stobench {
namespace {

TEST(PlantRegistry, ModelInertiaSetsTheParameterThatIsTheMassMatrix) {
  const Vec<1> q(0.4);
  const Pendulum pendulum = with_model_inertia(Pendulum::paper(), 0.07, "$.inertia");
  EXPECT_EQ(pendulum.inertia, 0.07);
  EXPECT_EQ(pendulum.mass, Pendulum::paper().mass);  // the gravity term's mass is another parameter
  EXPECT_EQ(mass_matrix(pendulum, q)(0, 0), 0.07);

  const MassSpring spring = with_model_inertia(MassSpring{.mass = 2.0, .stiffness = 3.0}, 1.5, "$.inertia");
  EXPECT_EQ(spring.mass, 1.5);
  EXPECT_EQ(spring.stiffness, 3.0);
  const StickSlipRig rig = with_model_inertia(StickSlipRig{}, 2.5, "$.inertia");
  EXPECT_EQ(mass_matrix(rig, q)(0, 0), 2.5);
}

TEST(PlantRegistry, TheArmRefusesOneInertiaAndNamesThePath) {
  try {
    with_model_inertia(TwoLinkArm{}, 1.0, "s.json: $.estimators[0].model.mismatch.inertia");
    ADD_FAILURE() << "the arm took one inertia";
  } catch (const JsonInputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("s.json: $.estimators[0].model.mismatch.inertia"), std::string::npos) << message;
    EXPECT_NE(message.find("two_link_arm plant's mass matrix M(q) is not one number"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace stobench
