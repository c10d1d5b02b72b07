#pragma once
// Pose inverse kinematics with NLopt (sections 4.6 and 5.4): position and orientation, orientation
// alone, within the joint limits: NLopt's bounds are the box of limits, and a smaller feasible set (a
// bending disk) is met by projection inside the objective (PoseProblem::evaluate). Link modalkin::nlopt.
//
// Objective, singularity-free (no Euler angles): f(q) = |p(q) - p*|^2 + w^2 |R(q) - R*|_F^2 / 2,
// where |R - R*|_F^2 / 2 = 2 (1 - cos theta) ~ theta^2 for the angle theta of R*^T R. Each attempt runs
// Levenberg-Marquardt on the six residuals [p - p*; w 2 sin(theta / 2) axis] with the exact pose
// derivatives first (options.lm_iterations); where it stalls, NLopt descends on f with the analytic
// gradient from the geometric Jacobian, and the same Levenberg-Marquardt finishes what it leaves near
// a solution. A target is called unreachable only where the arm's reach bound shows it (arm/reach.hpp);
// a search that ends above tolerance otherwise says so (search_exhausted, time_limit) with the reason.
// NLopt's C API is used so nothing throws; the solver keeps the best point it evaluated itself,
// re-checks the residuals against the tolerances rather than trusting NLopt's status, clamps the
// start into the bounds and bounds every run by evaluations and wall time. Deterministic restarts
// from Halton points run while the budget lasts. Not allocation-free: NLopt allocates its workspace.

#include <Eigen/Geometry>

#include "modalkin/ik/detail/pose_driver.hpp"
#include "modalkin/ik/pose_options.hpp"
#include "modalkin/ik/result.hpp"
#include "modalkin/shape/euler_zxz.hpp"

namespace modalkin {

// Tip (or options.xi) at position p* with rotation R*.
template <class Arm>
SolveResult<typename Arm::Joints, typename Arm::Scalar> solve_pose(
    const Arm& arm, const Eigen::Matrix<typename Arm::Scalar, 3, 1>& position,
    const Eigen::Matrix<typename Arm::Scalar, 3, 3>& rotation, const typename Arm::Joints& q0,
    const PoseOptions& options = {}) noexcept {
  return detail::solve_pose_task(arm, position, rotation, PoseTask::pose, q0, options);
}

template <class Arm>
SolveResult<typename Arm::Joints, typename Arm::Scalar> solve_pose(const Arm& arm,
                                                                   const typename Arm::Transform& target,
                                                                   const typename Arm::Joints& q0,
                                                                   const PoseOptions& options = {}) noexcept {
  return solve_pose(arm, Eigen::Matrix<typename Arm::Scalar, 3, 1>(target.translation()),
                    Eigen::Matrix<typename Arm::Scalar, 3, 3>(target.linear()), q0, options);
}

template <class Arm>
SolveResult<typename Arm::Joints, typename Arm::Scalar> solve_pose(
    const Arm& arm, const Eigen::Matrix<typename Arm::Scalar, 3, 1>& position,
    const Eigen::Quaternion<typename Arm::Scalar>& orientation, const typename Arm::Joints& q0,
    const PoseOptions& options = {}) noexcept {
  const typename Arm::Scalar n = orientation.norm();
  if (!(n > typename Arm::Scalar(0.5) && n < typename Arm::Scalar(2))) {  // not a rotation: invalid input
    return solve_pose(arm, position, Eigen::Matrix<typename Arm::Scalar, 3, 3>::Zero().eval(), q0, options);
  }
  return solve_pose(arm, position, orientation.normalized().toRotationMatrix(), q0, options);
}

// The paper's ZXZ Euler angles [alpha, beta, gamma] (eq. 14) as the target orientation.
template <class Arm>
SolveResult<typename Arm::Joints, typename Arm::Scalar> solve_pose_zxz(
    const Arm& arm, const Eigen::Matrix<typename Arm::Scalar, 3, 1>& position,
    const Eigen::Matrix<typename Arm::Scalar, 3, 1>& zxz, const typename Arm::Joints& q0,
    const PoseOptions& options = {}) noexcept {
  if (!zxz.allFinite())
    return solve_pose(arm, position, Eigen::Matrix<typename Arm::Scalar, 3, 3>::Zero().eval(), q0, options);
  return solve_pose(arm, position, rotation_from_zxz(zxz), q0, options);
}

// Position, and the tip's z axis along `direction` (any length > 0), the rotation about it left free:
// aiming a camera or a tool (the inspection task of section 5.5).
template <class Arm>
SolveResult<typename Arm::Joints, typename Arm::Scalar> solve_aim(
    const Arm& arm, const Eigen::Matrix<typename Arm::Scalar, 3, 1>& position,
    const Eigen::Matrix<typename Arm::Scalar, 3, 1>& direction, const typename Arm::Joints& q0,
    const PoseOptions& options = {}) noexcept {
  using Scalar = typename Arm::Scalar;
  Eigen::Matrix<Scalar, 3, 3> frame = Eigen::Matrix<Scalar, 3, 3>::Zero();  // invalid unless direction is
  const Scalar n = direction.norm();
  if (n > Scalar(0) && direction.allFinite()) {
    const Eigen::Matrix<Scalar, 3, 1> z = direction / n;
    const Eigen::Matrix<Scalar, 3, 1> x = z.unitOrthogonal();
    frame << x, z.cross(x), z;  // any frame with that z: only column 2 is used
  }
  return detail::solve_pose_task(arm, position, frame, PoseTask::aim, q0, options);
}

// Orientation only, the position left free (the decoupling of section 5.4).
template <class Arm>
SolveResult<typename Arm::Joints, typename Arm::Scalar> solve_orientation(
    const Arm& arm, const Eigen::Matrix<typename Arm::Scalar, 3, 3>& rotation, const typename Arm::Joints& q0,
    const PoseOptions& options = {}) noexcept {
  return detail::solve_pose_task(arm, Eigen::Matrix<typename Arm::Scalar, 3, 1>::Zero().eval(), rotation,
                                 PoseTask::orientation, q0, options);
}

}  // namespace modalkin
