#pragma once
// Position inverse kinematics (section 4.6): Newton-Raphson on the modal Jacobian with the joint
// limits (each section kind's feasible set) enforced on every iterate, so every returned q is realizable.
//
// Two methods:
//  - pseudo_inverse: the paper's update dq = gain * J^T (J J^T)^-1 e, projected onto the limits;
//  - damped_least_squares (default): dq = J_f^T (J_f J_f^T + mu I)^-1 e with adaptive damping mu
//    (Levenberg-Marquardt), a step limit, and the limits handled as an active set (a joint at a
//    bound whose gradient pushes outward leaves J_f; on the bending disk of a configuration-space
//    kind, the radial direction does). It converges from cold starts where the paper's
//    full steps are clamped away (docs/mathematics.md, "Position IK"), and gives the closest realizable q for unreachable targets.
// An attempt that stalls is restarted from deterministic, well-spread start points (a Halton sequence),
// so the solver is deterministic. noexcept; no allocation for a compile-time section count.

#include <cmath>
#include <cstdint>

#include <Eigen/Core>
#include <Eigen/LU>

#include "modalkin/ik/result.hpp"
#include "modalkin/ik/detail/active_set.hpp"
#include "modalkin/ik/start_points.hpp"
#include "modalkin/arm/feasible_set.hpp"
#include "modalkin/kinematics/jacobian.hpp"
#include "modalkin/kinematics/pose.hpp"
#include "modalkin/core/status.hpp"
#include "modalkin/core/xi.hpp"

namespace modalkin {

enum class PositionMethod : std::uint8_t { damped_least_squares, pseudo_inverse };

struct PositionOptions {
  double tolerance = 1e-9;    // m, on |p(q) - target|
  int max_iterations = 100;   // per attempt
  double gain = 1.0;          // scales every step (the paper's solver gain)
  PositionMethod method = PositionMethod::damped_least_squares;
  double max_step = 0.01;     // m: largest actuator (or arc length) change in one damped step; a
                              // bending joint's is the bend that moves its tip about as much (kinds/*.hpp)
  int restarts = 8;           // further attempts, from Halton start points, after one stalls
  double xi = -1.0;           // point along the arm; negative means the tip (xi = N)
  JointFrame frame = JointFrame::after_offset;  // at an integer xi: before or after that joint's offset
};

namespace detail {

// |e| without overflow for far-away targets (a 1e300 m target has a finite distance too).
template <class Derived>
typename Derived::Scalar distance(const Eigen::MatrixBase<Derived>& e) noexcept {
  const typename Derived::Scalar n = e.norm();
  return n < typename Derived::Scalar(INFINITY) ? n : e.stableNorm();
}

enum class AttemptEnd : std::uint8_t { converged, stalled, iteration_limit };

template <class Arm>
struct PositionProblem {
  using Scalar = typename Arm::Scalar;
  using Joints = typename Arm::Joints;
  const Arm& arm;
  Eigen::Matrix<Scalar, 3, 1> target;
  Scalar xi;
  const PositionOptions& options;

  // Residual e = target - p(q), and dp/dq when asked.
  bool residual(const Joints& q, Eigen::Matrix<Scalar, 3, 1>& e, typename Arm::PositionJacobian* J) const noexcept {
    typename Arm::Transform T;
    const Status s = J != nullptr ? try_position_jacobian(arm, q, xi, *J, &T, options.frame)
                                  : try_pose(arm, q, xi, T, options.frame);
    if (s != Status::ok) return false;
    e = target - T.translation();
    return e.allFinite();
  }

  // One attempt from q (already within limits); q holds its best point on return.
  // J and J_try: dp/dq at q and at the trial point (storage from the caller).
  AttemptEnd run(Joints& q, Scalar& error, int& iterations, typename Arm::PositionJacobian& J,
                 typename Arm::PositionJacobian& J_try) const noexcept {
    using std::abs;
    using std::sqrt;
    const Scalar tolerance(options.tolerance);
    Eigen::Matrix<Scalar, 3, 1> e, e_try;
    if (!residual(q, e, &J)) {
      error = Scalar(INFINITY);
      return AttemptEnd::stalled;
    }
    error = distance(e);
    Scalar mu(1e-4);  // damping relative to the mean eigenvalue of J J^T
    Joints q_try = q, dq = q, q_best = q;  // q_best: the undamped iteration does not descend monotonically
    Scalar error_best = error;
    int slow_steps = 0;  // consecutive accepted steps that gained under 1e-10 of the error
    for (int it = 0; it < options.max_iterations; ++it) {
      if (error <= tolerance) return AttemptEnd::converged;
      ++iterations;
      const auto& Jv = J;
      const bool damped = options.method == PositionMethod::damped_least_squares;
      // Active set: a joint on its limit whose descent direction points outward is held there (for
      // the bending disk: only the tangent is free).
      Eigen::Matrix<Scalar, 3, Arm::kJoints> Jf = Jv;
      if (damped) {
        const Joints gradient = Jv.transpose() * e;
        detail::hold_at_limits(arm, q, gradient, Jf);
      }
      // Stationary on the realizable set (projected gradient ~ 0) above tolerance: a local minimum.
      if (damped && (Jf.transpose() * e).norm() <= Scalar(1e-12) * e.norm() * (Scalar(1) + Jf.norm())) {
        return AttemptEnd::stalled;
      }
      Eigen::Matrix<Scalar, 3, 3> A = Jf * Jf.transpose();
      if (damped) A.diagonal().array() += mu * (A.trace() / Scalar(3) + Scalar(1e-12));
      const Eigen::Matrix<Scalar, 3, 1> y = A.inverse() * e;
      dq.noalias() = Jf.transpose() * y;
      dq *= Scalar(options.gain);
      if (damped) {
        const Scalar size = detail::step_size(arm, dq);
        if (size > Scalar(options.max_step)) dq *= Scalar(options.max_step) / size;
      }
      if (!dq.allFinite()) break;  // the CP model at its singularity: keep the best point
      q_try = q + dq;
      project_to_limits(arm, q_try);
      if (!damped) {  // the paper's iteration: take every step, keep the best point seen
        Eigen::Matrix<Scalar, 3, 1> e_new;
        if (!residual(q_try, e_new, &J)) break;
        q = q_try;
        e = e_new;
        error = distance(e);
        if (error < error_best) {
          error_best = error;
          q_best = q;
        }
        continue;
      }
      // The trial point's dp/dq with its residual: most steps are taken, and then it is the next J
      // (the same numbers as computing it again at the new q, without the second pass).
      Scalar error_try(INFINITY);
      if (residual(q_try, e_try, &J_try)) error_try = distance(e_try);
      if (error_try < error) {
        slow_steps = error - error_try < Scalar(1e-10) * error ? slow_steps + 1 : 0;
        q = q_try;
        e = e_try;
        J = J_try;
        error = error_try;
        if (slow_steps >= 5 && error > tolerance) return AttemptEnd::stalled;  // converging to a minimum > 0
        mu = mu * Scalar(0.3) < Scalar(1e-12) ? Scalar(1e-12) : mu * Scalar(0.3);
      } else {
        mu *= Scalar(10);
        if (mu > Scalar(1e8)) return AttemptEnd::stalled;  // no realizable descent left: local minimum
      }
    }
    if (options.method == PositionMethod::pseudo_inverse) {
      q = q_best;
      error = error_best;
    }
    return error <= tolerance ? AttemptEnd::converged : AttemptEnd::iteration_limit;
  }
};

}  // namespace detail

// nullptr when the options are valid, else what is wrong with them.
inline const char* option_error(const PositionOptions& o) noexcept {
  if (!(o.tolerance > 0 && std::isfinite(o.tolerance))) return "options.tolerance must be finite and > 0";
  if (o.max_iterations < 1) return "options.max_iterations must be >= 1";
  if (!(o.gain > 0 && std::isfinite(o.gain))) return "options.gain must be finite and > 0";
  if (!(o.max_step > 0)) return "options.max_step must be > 0";
  if (o.restarts < 0) return "options.restarts must be >= 0";
  if (!std::isfinite(o.xi)) return "options.xi must be finite (negative for the tip)";
  return nullptr;
}


template <class Arm>
SolveResult<typename Arm::Joints, typename Arm::Scalar> solve_position(
    const Arm& arm, const Eigen::Matrix<typename Arm::Scalar, 3, 1>& target, const typename Arm::Joints& q0,
    const PositionOptions& options = {}) noexcept {
  using Scalar = typename Arm::Scalar;
  using Joints = typename Arm::Joints;
  SolveResult<Joints, Scalar> result;
  const bool start_ok = q0.size() == arm.num_joints() && q0.allFinite();
  result.q = start_ok ? Joints(q0) : Joints(Joints::Zero(arm.num_joints()));
  project_to_limits(arm, result.q);
  const Scalar xi = options.xi < 0 ? Scalar(arm.num_sections()) : Scalar(options.xi);
  const char* invalid = !start_ok ? "q0 must be finite with the arm's joint count"
                        : !target.allFinite() ? "target must be finite"
                        : option_error(options);
  if (invalid == nullptr && xi > Scalar(arm.num_sections())) invalid = "options.xi must be <= the section count";
  if (invalid != nullptr) {
    result.status = SolveStatus::invalid_input;
    result.detail = invalid;
    return result;
  }
  result.orientation_error = Scalar(0);  // not asked for
  const detail::PositionProblem<Arm> problem{arm, target, xi, options};
  typename Arm::PositionJacobian J(3, arm.num_joints()), J_try(3, arm.num_joints());
  Joints q = result.q;
  Scalar error(INFINITY);
  result.position_error = Scalar(INFINITY);
  detail::AttemptEnd end = detail::AttemptEnd::stalled;
  for (int attempt = 0; attempt <= options.restarts; ++attempt) {
    if (attempt > 0) {
      q = result.q;  // the clamped start: joints beyond xi keep it
      detail::halton_start(arm, attempt, q, detail::joints_up_to(arm, double(xi)));
      ++result.restarts;
    }
    end = problem.run(q, error, result.iterations, J, J_try);
    if (error < result.position_error) {
      result.position_error = error;
      result.q = q;
    }
    if (end == detail::AttemptEnd::converged) break;
  }
  if (result.position_error <= Scalar(options.tolerance)) {
    result.status = SolveStatus::converged;
  } else {
    result.status = end == detail::AttemptEnd::stalled ? SolveStatus::unreachable : SolveStatus::iteration_limit;
  }
  if (!(result.position_error < Scalar(INFINITY))) result.position_error = Scalar(INFINITY);
  return result;
}

}  // namespace modalkin
