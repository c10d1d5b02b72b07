#pragma once
// PositionWorkspace<Arm>: the position solver's scratch (ik/position.hpp).

#include "modalkin/ik/result.hpp"
#include "modalkin/kinematics/workspace.hpp"

namespace modalkin {

// The position solver's scratch for one arm, sized once (the kinematics workspace, the Jacobians,
// the joint vectors and the result): solve_position given one allocates nothing, for a runtime section
// count too. For one thread at a time.
template <class Arm>
struct PositionWorkspace {
  using Joints = typename Arm::Joints;
  using Jacobian = typename Arm::PositionJacobian;
  explicit PositionWorkspace(const Arm& arm)
      : kinematics(arm),
        J(3, arm.num_joints()),
        J_try(3, arm.num_joints()),
        Jf(3, arm.num_joints()),
        q(arm.num_joints()),
        q_try(arm.num_joints()),
        dq(arm.num_joints()),
        q_best(arm.num_joints()),
        gradient(arm.num_joints()) {
    result.q.resize(arm.num_joints());
  }

  // Whether it was made for an arm of arm's size.
  bool fits(const Arm& arm) const noexcept { return kinematics.fits(arm) && q.size() == arm.num_joints(); }

  Workspace<Arm> kinematics;
  Jacobian J, J_try, Jf;  // dp/dq at q, at the trial point, and with the held joints' columns removed
  Joints q, q_try, dq, q_best, gradient;
  SolveResult<Joints, typename Arm::Scalar> result;
};

}  // namespace modalkin
