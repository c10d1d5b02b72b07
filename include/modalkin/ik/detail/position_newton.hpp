#pragma once
// One attempt of the position solver (ik/position.hpp): the damped or the paper's Newton-Raphson
// iteration from a feasible start, with the active set at the limits.

#include <chrono>
#include <cmath>
#include <cstdint>

#include <Eigen/Core>
#include <Eigen/LU>

#include "modalkin/arm/feasible_set.hpp"
#include "modalkin/core/status.hpp"
#include "modalkin/ik/detail/active_set.hpp"
#include "modalkin/ik/position_options.hpp"
#include "modalkin/ik/position_workspace.hpp"
#include "modalkin/kinematics/jacobian.hpp"
#include "modalkin/kinematics/pose.hpp"

namespace modalkin::detail {

// |e| without overflow for far-away targets (a 1e300 m target has a finite distance too).
template <class Derived>
typename Derived::Scalar distance(const Eigen::MatrixBase<Derived>& e) noexcept {
  const typename Derived::Scalar n = e.norm();
  return n < typename Derived::Scalar(INFINITY) ? n : e.stableNorm();
}

enum class AttemptEnd : std::uint8_t { converged, stalled, iteration_limit, time_limit };

template <class Arm>
struct PositionProblem {
  using Scalar = typename Arm::Scalar;
  using Joints = typename Arm::Joints;
  const Arm& arm;
  Eigen::Matrix<Scalar, 3, 1> target;
  Scalar xi;
  const PositionOptions& options;
  PositionWorkspace<Arm>& ws;
  std::chrono::steady_clock::time_point deadline;  // max() for no budget

  // Read once per iteration, and only under a budget: a few percent of an iteration's cost, and at
  // most one iteration past the budget.
  bool out_of_time() const noexcept {
    return deadline != std::chrono::steady_clock::time_point::max() && std::chrono::steady_clock::now() >= deadline;
  }

  // Residual e = target - p(q), and dp/dq when asked.
  bool residual(const Joints& q, Eigen::Matrix<Scalar, 3, 1>& e, typename Arm::PositionJacobian* J) const noexcept {
    typename Arm::Transform T;
    const Status s = J != nullptr ? try_position_jacobian(arm, ws.kinematics, q, xi, *J, &T, options.frame)
                                  : try_pose(arm, ws.kinematics, q, xi, T, options.frame);
    if (s != Status::ok) return false;
    e = target - T.translation();
    return e.allFinite();
  }

  // One attempt from q (already within limits); q holds its best point on return.
  AttemptEnd run(Joints& q, Scalar& error, int& iterations) const noexcept {
    using std::abs;
    using std::sqrt;
    const Scalar tolerance(options.tolerance);
    auto &J = ws.J, &J_try = ws.J_try, &Jf = ws.Jf;
    auto &q_try = ws.q_try, &dq = ws.dq, &q_best = ws.q_best, &gradient = ws.gradient;
    Eigen::Matrix<Scalar, 3, 1> e, e_try;
    if (!residual(q, e, &J)) {
      error = Scalar(INFINITY);
      return AttemptEnd::stalled;
    }
    error = distance(e);
    Scalar mu(1e-4);  // damping relative to the mean eigenvalue of J J^T
    q_try = q;
    dq = q;
    q_best = q;  // the undamped iteration does not descend monotonically
    Scalar error_best = error;
    int slow_steps = 0;  // consecutive accepted steps that gained under 1e-10 of the error
    for (int it = 0; it < options.max_iterations; ++it) {
      if (error <= tolerance) return AttemptEnd::converged;
      if (out_of_time()) {
        if (options.method == PositionMethod::pseudo_inverse) {
          q = q_best;
          error = error_best;
        }
        return AttemptEnd::time_limit;
      }
      ++iterations;
      const auto& Jv = J;
      const bool damped = options.method == PositionMethod::damped_least_squares;
      // Active set: a joint on its limit whose descent direction points outward is held there (for
      // the bending disk: only the tangent is free). In the solvers' coordinates (active_set.hpp).
      Jf = Jv;
      detail::to_solver_columns(arm, Jf);
      if (damped) {
        gradient.noalias() = Jf.transpose() * e;
        detail::hold_at_limits(arm, q, gradient, Jf);
        // Stationary on the realizable set (projected gradient ~ 0) above tolerance: a local minimum.
        gradient.noalias() = Jf.transpose() * e;
        if (gradient.norm() <= Scalar(1e-12) * e.norm() * (Scalar(1) + Jf.norm())) return AttemptEnd::stalled;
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
      detail::to_arm_step(arm, dq);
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

}  // namespace modalkin::detail
