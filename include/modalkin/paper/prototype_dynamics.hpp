#pragma once
// The prototype's physical parameters (docs/dynamics.md, "The prototype's physical parameters"): the
// 2015 paper gives no masses, so these are the same group's published ones for its PMA sections
// (Godage et al., ROBIO 2011, Table I), on the 2015 paper's geometry. Every one is a parameter.

#include "modalkin/dynamics/arm_dynamics.hpp"

namespace modalkin::paper {

inline constexpr double kPrototypeSectionMass = 0.05;                 // kg, ROBIO 2011 m0
inline constexpr double kPrototypeActuatorStiffness = 700.0;          // N/m per actuator, ROBIO 2011 k1
inline constexpr double kPrototypeLimitStiffness = 1e6;               // N/m beyond the limits, ROBIO 2011 k2
inline constexpr double kPrototypeActuatorDamping = 15.0;             // N s/m per actuator, ROBIO 2011 D_F
inline constexpr double kPrototypeBendingStiffness = 0.1 * 0.15 / 4;  // N m^2: EI = Kb L0 / 4, Kb = 0.1 N m/rad

template <class Scalar>
SectionPhysics<Scalar, 3> prototype_section_physics(double radius = 0.0125) {
  return SectionPhysics<Scalar, 3>{}
      .with_mass(Scalar(kPrototypeSectionMass))
      .with_disc_inertia(Scalar(radius))
      .with_bending_stiffness(Scalar(kPrototypeBendingStiffness))
      .with_joint_stiffness(Scalar(kPrototypeActuatorStiffness))
      .with_joint_damping(Scalar(kPrototypeActuatorDamping))
      .with_limit_stiffness(Scalar(kPrototypeLimitStiffness));
}

// Any arm of the paper's extensor sections (prototype_arm, prototype_arm_dynamic), gravity along -z.
template <class A>
ArmDynamics<A> prototype_dynamics(const A& arm) {
  typename ArmDynamics<A>::PhysicsList physics{};
  if constexpr (A::kSections == Eigen::Dynamic) physics.resize(static_cast<std::size_t>(arm.num_sections()));
  for (int k = 0; k < arm.num_sections(); ++k) {
    physics[k] = prototype_section_physics<typename A::Scalar>(double(arm.section(k).radius));
  }
  return ArmDynamics<A>(arm, physics);
}

}  // namespace modalkin::paper
