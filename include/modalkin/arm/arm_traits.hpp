#pragma once
// The arm contract: what any arm offers the algorithms (kinematics/, ik/, batch/). Two shapes meet it.
//
// A chain (Arm, arm/arm.hpp) offers the kinematic chain itself:
//   types      Scalar, Model, Kind, kSections, kDof, kJoints, kBoxLimits, Joints, SectionJoints,
//              Transform, Jacobian, PositionJacobian, PoseDerivatives, Frames, PerSection, PerJoint
//   sizes      num_sections(), num_joints(), zero_joints()
//   data       sections(), configuration_map(k), prepared_offset(k), base(), has_base()
//
// A joint-mapped arm (RoutedArm, arm/routed_arm.hpp) has the same types and sizes, and instead of the
// data a chain with other joint variables, related linearly, q_chain = A q:
//   Chain, chain(), chain_joints(q, q_chain), chain_joint_map() (A; derivatives are right-multiplied
//   by it), and its own feasible set: box_limits(), motor_limits(k, lo, hi) (section k's bounding
//   box), feasible(q) and project(q) (arm/feasible_set.hpp reaches the set through these).
// The algorithms are written once for both (the mapped case reduces to the chain through A), so a
// mapped arm writes only what differs.

#include <type_traits>

namespace modalkin {

namespace detail {
template <class A, class = void>
struct MapsJoints : std::false_type {};
template <class A>
struct MapsJoints<A, std::void_t<typename A::Chain>> : std::true_type {};
}  // namespace detail

// True for a joint-mapped arm, false for a chain.
template <class A>
inline constexpr bool kMapsJoints = detail::MapsJoints<A>::value;

// The chain an arm's kinematics runs on: the arm itself, or the one it maps its joints onto.
template <class A>
const auto& chain_of(const A& arm) noexcept {
  if constexpr (kMapsJoints<A>) {
    return arm.chain();
  } else {
    return arm;
  }
}

}  // namespace modalkin
