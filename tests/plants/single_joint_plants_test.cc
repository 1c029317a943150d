// What every one-coordinate plant shares: model (1), M(q) q̈ + C(q, q̇) q̇ + P(q̇) + G(q) = τ, with
// n = 1, a constant M equal to the plant's inertia (J, or the mass m of a linear joint), C = 0 and
// one friction law, on double and on ceres::Jet alike; and each stays an aggregate, so scenarios
// and tests build it with designated initializers.

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <stdexcept>
#include <type_traits>
#include <utility>

#include "stobench/plants/friction_joint.h"
#include "stobench/plants/lugre_friction.h"
#include "stobench/plants/mass_spring.h"
#include "stobench/plants/mechanical_plant.h"
#include "stobench/plants/pendulum.h"
#include "stobench/plants/stick_slip_rig.h"
#include "stobench/plants/stribeck_friction.h"

namespace stobench {
namespace {

using Jet1 = ceres::Jet<double, 1>;

/// A plant whose parameters all differ, and its inertia J.
template <class Plant>
struct Sample;
template <>
struct Sample<Pendulum> {
  static Pendulum plant() { return {.mass = 0.7, .gravity = 9.81, .length = 0.4, .inertia = 0.03}; }
  static constexpr double kInertia = 0.03;
};
template <class Law>
struct Sample<BasicMassSpring<Law>> {
  static BasicMassSpring<Law> plant() { return {.mass = 2.5, .stiffness = 4.0}; }
  static constexpr double kInertia = 2.5;
};
template <class Law>
struct Sample<BasicStickSlipRig<Law>> {
  static BasicStickSlipRig<Law> plant() {
    return {.mass = 1.5, .stiffness = 2.0, .drive_velocity = 0.3, .joint_friction = Law{}};
  }
  static constexpr double kInertia = 1.5;
};
template <class Law>
struct Sample<FrictionJoint<Law>> {
  static FrictionJoint<Law> plant() { return {.inertia = 0.2, .gravity = 1.1, .offset = 0.05}; }
  static constexpr double kInertia = 0.2;
};

template <class Plant>
class OneJointPlant : public ::testing::Test {};
using Plants = ::testing::Types<Pendulum, MassSpring, BasicMassSpring<LuGreFriction>, StickSlipRig,
                                BasicStickSlipRig<StribeckFriction>, FrictionJoint<StribeckFriction>>;
TYPED_TEST_SUITE(OneJointPlant, Plants);

TYPED_TEST(OneJointPlant, IsAOneCoordinateAggregateMechanicalPlant) {
  static_assert(MechanicalPlant<TypeParam>);
  static_assert(SingleJointPlant<TypeParam>);
  static_assert(std::is_same_v<FrictionOf<TypeParam>,
                               std::remove_cvref_t<decltype(std::declval<const TypeParam&>().joint_friction)>>);
  static_assert(std::is_aggregate_v<TypeParam>);
}

TYPED_TEST(OneJointPlant, MassMatrixIsTheInertiaAndCoriolisIsZeroOnDoubleAndJet) {
  const TypeParam plant = Sample<TypeParam>::plant();
  const double j = Sample<TypeParam>::kInertia;
  for (const double q : {-1.2, 0.0, 0.3}) {
    const Vec<1> qd(q), vd(0.7);
    EXPECT_EQ(mass_matrix(plant, qd)(0, 0), j) << q;
    EXPECT_EQ(coriolis_forces(plant, qd, vd)[0], 0.0) << q;
    const Vec<1, Jet1> qj(Jet1(q, 0)), vj(Jet1(0.7, 0));
    const Jet1 m = mass_matrix(plant, qj)(0, 0);
    EXPECT_EQ(m.a, j) << q;
    EXPECT_EQ(m.v[0], 0.0) << q;
    const Jet1 c = coriolis_forces(plant, qj, vj)[0];
    EXPECT_EQ(c.a, 0.0) << q;
    EXPECT_EQ(c.v[0], 0.0) << q;
  }
}

TYPED_TEST(OneJointPlant, ItsOneFrictionLawIsValidatedAndDescribed) {
  TypeParam plant = Sample<TypeParam>::plant();
  EXPECT_EQ(&friction_of(plant, 0), &plant.joint_friction);
  EXPECT_EQ(&friction_of(std::as_const(plant), 0), &plant.joint_friction);
  EXPECT_EQ(plant.describe()["friction"], plant.joint_friction.describe());
  EXPECT_NO_THROW(plant.validate());
  // A negative viscous coefficient is the law's to reject; the plant must ask it.
  if constexpr (requires { plant.joint_friction.steady_state; }) {
    plant.joint_friction.steady_state.viscous = -1.0;
  } else {
    plant.joint_friction.viscous = -1.0;
  }
  EXPECT_THROW(plant.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace stobench
