#pragma once
// Forward kinematics: the pose T(xi) of the frame at xi in [0, N] along any arm, in the base frame
// {B} (the world, when the arm has a base mount); at an integer xi = k, `frame` chooses section k's
// tip before or after its joint offset (core/xi.hpp).
//
// try_pose is the hot path: noexcept, no allocation, Status::invalid_input for q of the wrong size or
// not finite, xi outside [0, N], or a result that overflowed (|q| many orders beyond any actuator).
// The models are evaluated for any finite q, inside the limits or not; the CP model returns its NaN
// at the straight pose with Status::ok, as the paper describes it. pose and tip_pose throw
// std::invalid_argument naming the argument at fault instead.

#include "modalkin/arm/arm_traits.hpp"
#include "modalkin/core/detail/hot_path.hpp"
#include "modalkin/kinematics/detail/chain.hpp"
#include "modalkin/kinematics/diagnose.hpp"
#include "modalkin/kinematics/workspace.hpp"

namespace modalkin {

template <class A>
MODALKIN_KERNEL_INLINE Status try_pose(const A& arm, Workspace<A>& ws, const typename A::Joints& q,
                                       const typename A::Scalar& xi, typename A::Transform& out,
                                       JointFrame frame = JointFrame::after_offset) noexcept {
  if constexpr (kMapsJoints<A>) {
    if (q.size() != arm.num_joints() || !ws.fits(arm)) return Status::invalid_input;
    arm.chain_joints(q, ws.q);
    return try_pose(arm.chain(), ws.chain, ws.q, xi, out, frame);
  } else {
    (void)ws;  // a chain's pose needs no scratch
    return detail::run_hot<typename A::Scalar>([&] { return detail::chain_pose(arm, q, xi, frame, out); });
  }
}

template <class A>
MODALKIN_KERNEL_INLINE Status try_pose(const A& arm, const typename A::Joints& q, const typename A::Scalar& xi,
                                       typename A::Transform& out,
                                       JointFrame frame = JointFrame::after_offset) noexcept {
  if constexpr (kMapsJoints<A>) {
    if (q.size() != arm.num_joints()) return Status::invalid_input;
    typename A::Chain::Joints chain_q(arm.num_joints());
    arm.chain_joints(q, chain_q);
    return try_pose(arm.chain(), chain_q, xi, out, frame);
  } else {
    return detail::run_hot<typename A::Scalar>([&] { return detail::chain_pose(arm, q, xi, frame, out); });
  }
}

template <class A>
typename A::Transform pose(const A& arm, const typename A::Joints& q, const typename A::Scalar& xi,
                           JointFrame frame = JointFrame::after_offset) {
  typename A::Transform T;
  detail::require_ok(try_pose(arm, q, xi, T, frame), arm, "pose", q, xi);
  return T;
}

// The pose at xi = N.
template <class A>
typename A::Transform tip_pose(const A& arm, const typename A::Joints& q, JointFrame frame = JointFrame::after_offset) {
  return pose(arm, q, typename A::Scalar(arm.num_sections()), frame);
}

}  // namespace modalkin
