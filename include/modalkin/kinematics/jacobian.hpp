#pragma once
// The Jacobian of any arm at xi, in the base frame: J (6 x joints) with the linear velocity dPsi/dq on
// top and the angular velocity vee(skew(dTheta/dq Theta^T)) below (eq. 15-16); columns of sections
// beyond xi are zero. The position Jacobian is its top rows alone, what position IK needs, computed
// in one pass out and one back with no rotation derivative carried (equal to J's top rows up to
// rounding, tested). Both give the pose at xi too when asked (it comes for free).
//
// The try_ forms are the hot path (noexcept, Status as kinematics/pose.hpp); given a Workspace they
// allocate nothing for any section count. jacobian and position_jacobian throw instead.

#include "modalkin/arm/arm_traits.hpp"
#include "modalkin/core/detail/hot_path.hpp"
#include "modalkin/kinematics/detail/chain.hpp"
#include "modalkin/kinematics/diagnose.hpp"
#include "modalkin/kinematics/workspace.hpp"

namespace modalkin {

namespace detail {
// The chain's Jacobian into J, flattened (core/detail/hot_path.hpp), with dT the per-joint scratch.
template <class A>
MODALKIN_KERNEL_INLINE Status chain_jacobian(const A& arm, typename A::template PerJoint<Frame<typename A::Scalar>>& dT,
                                             const typename A::Joints& q, const typename A::Scalar& xi,
                                             typename A::Jacobian& J, typename A::Transform* pose,
                                             JointFrame frame) noexcept {
  using Scalar = typename A::Scalar;
  return run_hot<Scalar>([&] {
    return chain_derivatives<0>(arm, dT, q, xi, frame, J, pose, [&J](int j, const auto& D, const auto& Theta) {
      angular_column<Scalar>(J, j, D, Theta);
    });
  });
}
}  // namespace detail

template <class A>
inline Status try_jacobian(const A& arm, Workspace<A>& ws, const typename A::Joints& q, const typename A::Scalar& xi,
                           typename A::Jacobian& J, typename A::Transform* pose = nullptr,
                           JointFrame frame = JointFrame::after_offset) noexcept {
  if constexpr (kMapsJoints<A>) {
    return detail::through_joint_map(arm, ws, q, ws.J, J, [&](const auto& qc) {
      return try_jacobian(arm.chain(), ws.chain, qc, xi, ws.J, pose, frame);
    });
  } else {
    if (!ws.fits(arm)) return Status::invalid_input;  // a workspace made for a smaller arm
    return detail::chain_jacobian(arm, ws.dT, q, xi, J, pose, frame);
  }
}

template <class A>
inline Status try_jacobian(const A& arm, const typename A::Joints& q, const typename A::Scalar& xi,
                           typename A::Jacobian& J, typename A::Transform* pose = nullptr,
                           JointFrame frame = JointFrame::after_offset) noexcept {
  if constexpr (kMapsJoints<A>) {
    Workspace<A> ws(arm);
    return try_jacobian(arm, ws, q, xi, J, pose, frame);
  } else {  // only the scratch the Jacobian uses
    typename A::template PerJoint<detail::Frame<typename A::Scalar>> dT;
    detail::size_scratch<A>(dT, arm.num_joints());
    return detail::chain_jacobian(arm, dT, q, xi, J, pose, frame);
  }
}

template <class A>
typename A::Jacobian jacobian(const A& arm, const typename A::Joints& q, const typename A::Scalar& xi,
                              JointFrame frame = JointFrame::after_offset) {
  typename A::Jacobian J(6, arm.num_joints());
  detail::require_ok(try_jacobian(arm, q, xi, J, nullptr, frame), arm, "jacobian", q, xi);
  return J;
}

template <class A>
MODALKIN_KERNEL_INLINE Status try_position_jacobian(const A& arm, Workspace<A>& ws, const typename A::Joints& q,
                                                    const typename A::Scalar& xi, typename A::PositionJacobian& Jp,
                                                    typename A::Transform* pose = nullptr,
                                                    JointFrame frame = JointFrame::after_offset) noexcept {
  if constexpr (kMapsJoints<A>) {
    return detail::through_joint_map(arm, ws, q, ws.Jp, Jp, [&](const auto& qc) {
      return try_position_jacobian(arm.chain(), ws.chain, qc, xi, ws.Jp, pose, frame);
    });
  } else {
    if (!ws.fits(arm)) return Status::invalid_input;
    return detail::run_hot<typename A::Scalar>(
        [&] { return detail::chain_position_jacobian(arm, ws.L, ws.dL, ws.before, q, xi, frame, Jp, pose); });
  }
}

template <class A>
MODALKIN_KERNEL_INLINE Status try_position_jacobian(const A& arm, const typename A::Joints& q,
                                                    const typename A::Scalar& xi, typename A::PositionJacobian& Jp,
                                                    typename A::Transform* pose = nullptr,
                                                    JointFrame frame = JointFrame::after_offset) noexcept {
  if constexpr (kMapsJoints<A>) {
    Workspace<A> ws(arm);
    return try_position_jacobian(arm, ws, q, xi, Jp, pose, frame);
  } else {  // only the scratch the position Jacobian uses
    using Scalar = typename A::Scalar;
    typename A::template PerSection<detail::LocalTransform<Scalar>> L;
    typename A::template PerJoint<detail::LocalTransform<Scalar>> dL;
    typename A::template PerSection<detail::Frame<Scalar>> before;
    detail::size_scratch<A>(L, arm.num_sections());
    detail::size_scratch<A>(dL, arm.num_joints());
    detail::size_scratch<A>(before, arm.num_sections());
    return detail::run_hot<Scalar>(
        [&] { return detail::chain_position_jacobian(arm, L, dL, before, q, xi, frame, Jp, pose); });
  }
}

template <class A>
typename A::PositionJacobian position_jacobian(const A& arm, const typename A::Joints& q, const typename A::Scalar& xi,
                                               JointFrame frame = JointFrame::after_offset) {
  typename A::PositionJacobian Jp(3, arm.num_joints());
  detail::require_ok(try_position_jacobian(arm, q, xi, Jp, nullptr, frame), arm, "position_jacobian", q, xi);
  return Jp;
}

}  // namespace modalkin
