#pragma once
// The exact derivatives of the pose at xi, dR/dq_j and dp/dq_j (Arm::PoseDerivatives: vec(dR/dq_j) in
// rows 0-8, dp/dq_j in rows 9-11), and optionally the pose. For an orthonormal model (exact,
// ModalFull) dR/dq_j = [w_j]x R with w_j the Jacobian's angular column; a truncated MSF's R is
// orthonormal only to its truncation error, and gradients that must be exact (the pose solver's
// objective) use these instead. Hot path and throwing form as kinematics/jacobian.hpp.

#include "modalkin/arm/arm_traits.hpp"
#include "modalkin/core/detail/hot_path.hpp"
#include "modalkin/kinematics/detail/chain.hpp"
#include "modalkin/kinematics/diagnose.hpp"
#include "modalkin/kinematics/workspace.hpp"

namespace modalkin {

namespace detail {
// The chain's pose derivatives into D, flattened (core/detail/hot_path.hpp), with dT the per-joint scratch.
template <class A>
MODALKIN_KERNEL_INLINE Status chain_pose_derivatives(const A& arm,
                                                     typename A::template PerJoint<Frame<typename A::Scalar>>& dT,
                                                     const typename A::Joints& q, const typename A::Scalar& xi,
                                                     typename A::PoseDerivatives& D, typename A::Transform* pose,
                                                     JointFrame frame) noexcept {
  return run_hot<typename A::Scalar>([&] {
    return chain_derivatives<9>(arm, dT, q, xi, frame, D, pose, [&D](int j, const auto& dTj, const auto&) {
      for (int c = 0; c < 3; ++c) D.template block<3, 1>(3 * c, j) = dTj.template block<3, 1>(0, c);
    });
  });
}
}  // namespace detail

template <class A>
inline Status try_pose_derivatives(const A& arm, Workspace<A>& ws, const typename A::Joints& q,
                                   const typename A::Scalar& xi, typename A::PoseDerivatives& D,
                                   typename A::Transform* pose = nullptr,
                                   JointFrame frame = JointFrame::after_offset) noexcept {
  if constexpr (kMapsJoints<A>) {
    return detail::through_joint_map(arm, ws, q, ws.D, D, [&](const auto& qc) {
      return try_pose_derivatives(arm.chain(), ws.chain, qc, xi, ws.D, pose, frame);
    });
  } else {
    if (!ws.fits(arm)) return Status::invalid_input;
    return detail::chain_pose_derivatives(arm, ws.dT, q, xi, D, pose, frame);
  }
}

template <class A>
inline Status try_pose_derivatives(const A& arm, const typename A::Joints& q, const typename A::Scalar& xi,
                                   typename A::PoseDerivatives& D, typename A::Transform* pose = nullptr,
                                   JointFrame frame = JointFrame::after_offset) noexcept {
  if constexpr (kMapsJoints<A>) {
    Workspace<A> ws(arm);
    return try_pose_derivatives(arm, ws, q, xi, D, pose, frame);
  } else {  // only the scratch the derivatives use
    typename A::template PerJoint<detail::Frame<typename A::Scalar>> dT;
    detail::size_scratch<A>(dT, arm.num_joints());
    return detail::chain_pose_derivatives(arm, dT, q, xi, D, pose, frame);
  }
}

template <class A>
typename A::PoseDerivatives pose_derivatives(const A& arm, const typename A::Joints& q, const typename A::Scalar& xi,
                                             JointFrame frame = JointFrame::after_offset) {
  typename A::PoseDerivatives D(12, arm.num_joints());
  detail::require_ok(try_pose_derivatives(arm, q, xi, D, nullptr, frame), arm, "pose_derivatives", q, xi);
  return D;
}

}  // namespace modalkin
