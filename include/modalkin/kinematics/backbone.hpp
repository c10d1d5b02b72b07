#pragma once
// The backbone: frames at `count` points evenly spaced in xi over [0, N] (count >= 2), at integer xi
// after the joint offset. try_backbone writes caller storage (hot path, no allocation); backbone
// returns them and throws on bad input.

#include <string>

#include "modalkin/arm/arm_traits.hpp"
#include "modalkin/core/detail/hot_path.hpp"
#include "modalkin/kinematics/detail/chain.hpp"
#include "modalkin/kinematics/diagnose.hpp"
#include "modalkin/kinematics/workspace.hpp"

namespace modalkin {

template <class A>
MODALKIN_KERNEL_INLINE Status try_backbone(const A& arm, Workspace<A>& ws, const typename A::Joints& q,
                                           typename A::Transform* frames, int count) noexcept {
  if constexpr (kMapsJoints<A>) {
    if (q.size() != arm.num_joints() || !ws.fits(arm)) return Status::invalid_input;
    arm.chain_joints(q, ws.q);
    return try_backbone(arm.chain(), ws.chain, ws.q, frames, count);
  } else {
    (void)ws;
    return detail::run_hot<typename A::Scalar>([&] { return detail::chain_backbone(arm, q, frames, count); });
  }
}

template <class A>
MODALKIN_KERNEL_INLINE Status try_backbone(const A& arm, const typename A::Joints& q, typename A::Transform* frames,
                                           int count) noexcept {
  if constexpr (kMapsJoints<A>) {
    if (q.size() != arm.num_joints()) return Status::invalid_input;
    typename A::Chain::Joints chain_q(arm.num_joints());
    arm.chain_joints(q, chain_q);
    return try_backbone(arm.chain(), chain_q, frames, count);
  } else {
    return detail::run_hot<typename A::Scalar>([&] { return detail::chain_backbone(arm, q, frames, count); });
  }
}

template <class A>
typename A::Frames backbone(const A& arm, const typename A::Joints& q, int count) {
  if (count < 2) {
    throw std::invalid_argument("modalkin: backbone: count = " + std::to_string(count) +
                                ": at least 2 points (base and tip)");
  }
  typename A::Frames frames(static_cast<std::size_t>(count));
  detail::require_ok(try_backbone(arm, q, frames.data(), count), arm, "backbone", q, typename A::Scalar(0));
  return frames;
}

}  // namespace modalkin
