#pragma once
// Workspace<Arm>: the scratch memory of the kinematics (Pinocchio's Data): the partial frames of the
// Jacobian recursion and the per-section transforms of the position Jacobian, sized once for an arm.
// Given one, every kinematics function allocates nothing, for a runtime section count too; without
// one, the function makes its own (on the stack for a compile-time count, on the heap otherwise).
// A workspace is for one thread at a time and for arms of its arm's size.

#include <cstddef>

#include <Eigen/Core>

#include "modalkin/arm/arm_traits.hpp"
#include "modalkin/core/detail/frame_product.hpp"
#include "modalkin/core/status.hpp"

namespace modalkin {

template <class A, bool Mapped = kMapsJoints<A>>
class Workspace;

// For a chain (Arm).
template <class A>
class Workspace<A, false> {
 public:
  using Scalar = typename A::Scalar;
  using Frame = detail::Frame<Scalar>;
  using Local = detail::LocalTransform<Scalar>;

  Workspace() = default;  // for a compile-time section count
  explicit Workspace(const A& arm) { resize(arm.num_sections(), arm.num_joints()); }

  // Whether it is large enough for arm (always, for a compile-time section count).
  bool fits(const A& arm) const noexcept {
    return static_cast<int>(before.size()) >= arm.num_sections() && static_cast<int>(dT.size()) >= arm.num_joints() &&
        static_cast<int>(L.size()) >= arm.num_sections() && static_cast<int>(dL.size()) >= arm.num_joints();
  }

  // Scratch, left uninitialised: every entry is written before it is read.
  typename A::template PerJoint<Frame> dT;        // dT/dq_j for the joints so far, [dTheta dPsi; 0 0]
  typename A::template PerSection<Local> L;       // each section's transform, its offset folded in
  typename A::template PerJoint<Local> dL;        // and its partials
  typename A::template PerSection<Frame> before;  // the product of the sections before each

 private:
  void resize(int sections, int joints) {
    if constexpr (A::kSections == Eigen::Dynamic) {
      dT.resize(static_cast<std::size_t>(joints));
      L.resize(static_cast<std::size_t>(sections));
      dL.resize(static_cast<std::size_t>(joints));
      before.resize(static_cast<std::size_t>(sections));
    }
  }
};

// For a joint-mapped arm (RoutedArm): the chain's workspace and the chain-side results.
template <class A>
class Workspace<A, true> {
 public:
  using Chain = typename A::Chain;

  Workspace() = default;
  explicit Workspace(const A& arm)
      : chain(arm.chain()),
        q(arm.num_joints()),
        J(6, arm.num_joints()),
        Jp(3, arm.num_joints()),
        D(12, arm.num_joints()) {}

  bool fits(const A& arm) const noexcept {
    return chain.fits(arm.chain()) && q.size() == arm.num_joints() && J.cols() == arm.num_joints() &&
        Jp.cols() == arm.num_joints() && D.cols() == arm.num_joints();
  }

  Workspace<Chain> chain;
  typename Chain::Joints q;  // the chain's joints
  typename Chain::Jacobian J;
  typename Chain::PositionJacobian Jp;
  typename Chain::PoseDerivatives D;
};

namespace detail {
// A derivative of a joint-mapped arm through its chain: q_chain = A q into the workspace, then
// chain_call(q_chain) fills chain_out (the derivative along q_chain), and out = chain_out A. chain_out is
// taken by non-const reference: it is scratch that chain_call writes, not an input.
template <class A, class ChainOut, class Out, class ChainCall>
Status through_joint_map(const A& arm, Workspace<A>& ws, const typename A::Joints& q, ChainOut& chain_out, Out& out,
                         ChainCall&& chain_call) noexcept {
  if (q.size() != arm.num_joints() || !ws.fits(arm)) return Status::invalid_input;
  arm.chain_joints(q, ws.q);
  const Status s = chain_call(ws.q);
  if (s == Status::ok) out.noalias() = chain_out.lazyProduct(arm.chain_joint_map());
  return s;
}
}  // namespace detail

}  // namespace modalkin
