#pragma once
// The pose solvers' objective (ik/pose.hpp): f(q) = |p(q) - p*|^2 + w^2 |R(q) - R*|_F^2 / 2 and its
// gradient from the geometric Jacobian, the residual vector and its exact derivatives for the
// Levenberg-Marquardt polish and the stationarity test.

#include <cmath>

#include <Eigen/Core>

#include "modalkin/arm/feasible_set.hpp"
#include "modalkin/ik/detail/active_set.hpp"
#include "modalkin/ik/pose_options.hpp"
#include "modalkin/kinematics/jacobian.hpp"
#include "modalkin/kinematics/pose.hpp"
#include "modalkin/kinematics/pose_derivatives.hpp"

namespace modalkin::detail {

// x <- A^-1 x for a symmetric positive definite A (the damped normal equations, 3N x 3N), by Cholesky
// in place. Written out: Eigen's LLT/LDLT go through its general matrix-vector kernels, which GCC 12
// warns about (a false positive) at -march=native with AVX-512; for these sizes the plain loops are as
// fast. False when A is not positive definite.
template <class Square, class Vector>
bool solve_positive_definite(Square& A, Vector& x) noexcept {
  using std::sqrt;
  const int n = static_cast<int>(A.rows());
  for (int j = 0; j < n; ++j) {  // A = L L^T, L in the lower triangle
    auto d = A(j, j);
    for (int k = 0; k < j; ++k) d -= A(j, k) * A(j, k);
    if (!(d > 0)) return false;
    A(j, j) = sqrt(d);
    for (int i = j + 1; i < n; ++i) {
      auto v = A(i, j);
      for (int k = 0; k < j; ++k) v -= A(i, k) * A(j, k);
      A(i, j) = v / A(j, j);
    }
  }
  for (int i = 0; i < n; ++i) {  // L y = x
    for (int k = 0; k < i; ++k) x[i] -= A(i, k) * x[k];
    x[i] /= A(i, i);
  }
  for (int i = n - 1; i >= 0; --i) {  // L^T x = y
    for (int k = i + 1; k < n; ++k) x[i] -= A(k, i) * x[k];
    x[i] /= A(i, i);
  }
  return true;
}

template <class Arm>
struct PoseProblem {
  using Scalar = typename Arm::Scalar;
  using Joints = typename Arm::Joints;
  const Arm& arm;
  Eigen::Matrix<Scalar, 3, 1> position;
  Eigen::Matrix<Scalar, 3, 3> rotation;
  Scalar xi;
  JointFrame frame;
  PoseTask task;
  double weight2;
  // best point seen by the objective, whatever NLopt reports
  Joints best_q;
  double best_f = INFINITY;
  int evaluations = 0;
  typename Arm::Jacobian J;         // NLopt's objective
  typename Arm::PoseDerivatives D;  // the polish and the stationarity test

  // f(q) and, when asked, NLopt's gradient: df/dq_j = 2 (p - p*) . Jv_j + w^2 Jw_j . v with
  // v = vee(R R*^T - R* R^T), from the geometric Jacobian. That is the exact gradient for an orthonormal
  // model; for a truncated MSF it is the gradient of the nearest orthonormal surrogate, the faster
  // descent (docs/ik.md). Where the surrogate's inconsistency shows (near the solution, on a model far
  // from orthonormal), polish() and stationary() use the exact derivatives.
  double objective(const Joints& q, double* gradient) noexcept {
    typename Arm::Transform T;
    if (try_jacobian(arm, q, xi, J, &T, frame) != Status::ok) return HUGE_VAL;
    double f;
    Eigen::Matrix<Scalar, 3, 1> v;
    if (task == PoseTask::aim) {  // |z - z*|^2, dz/dq_j = w_j x z: d/dq_j = w_j . (2 z x (z - z*))
      const Eigen::Matrix<Scalar, 3, 1> z = T.linear().col(2), dz = z - rotation.col(2);
      f = weight2 * double(dz.squaredNorm());
      v = Scalar(2) * z.cross(dz);
    } else {  // |R - R*|_F^2 / 2
      const Eigen::Matrix<Scalar, 3, 3> M = T.linear() * rotation.transpose();
      v = Eigen::Matrix<Scalar, 3, 1>(M(2, 1) - M(1, 2), M(0, 2) - M(2, 0), M(1, 0) - M(0, 1));
      f = weight2 * double((T.linear() - rotation).squaredNorm()) / 2.0;
    }
    const bool with_position = task != PoseTask::orientation;
    Eigen::Matrix<Scalar, 3, 1> e = Eigen::Matrix<Scalar, 3, 1>::Zero();
    if (with_position) {
      e = T.translation() - position;
      f += double(e.squaredNorm());
    }
    if (gradient != nullptr) {
      for (int j = 0; j < arm.num_joints(); ++j) {
        gradient[j] = weight2 * double(J.col(j).template tail<3>().dot(v)) +
            (with_position ? 2.0 * double(J.col(j).template head<3>().dot(e)) : 0.0);
      }
    }
    return std::isfinite(f) ? f : HUGE_VAL;
  }

  // NLopt keeps x in the box of joint limits; where the feasible set is smaller (a bending disk), the
  // objective is f(project(x)) with its gradient pulled back through the projection: continuous, and
  // every point it records is feasible.
  double evaluate(const double* x, double* gradient) noexcept {
    ++evaluations;
    Joints q(arm.num_joints());
    for (int j = 0; j < arm.num_joints(); ++j) q[j] = Scalar(x[j]);
    const Joints x_in = q;
    project_to_limits(arm, q);
    const double f = objective(q, gradient);
    if (gradient != nullptr && !(q == x_in)) {
      Joints g(arm.num_joints());
      for (int j = 0; j < arm.num_joints(); ++j) g[j] = Scalar(gradient[j]);
      detail::pull_back_through_projection(arm, x_in, g);
      for (int j = 0; j < arm.num_joints(); ++j) gradient[j] = double(g[j]);
    }
    record(q, f);
    return f;
  }

  // First-order stationary on the box of actuator limits, by the exact gradient g = 2 (dr/dq)^T r: the
  // projected gradient is negligible against 2 |dr/dq| |r|, the size it has while r still has a descent
  // direction.
  bool stationary(const Joints& q) noexcept {
    Residual r;
    ResidualJacobian Jr(6, arm.num_joints());
    if (!residual(q, r, &Jr)) return false;
    detail::to_solver_columns(arm, Jr);
    Scalar size2(0);  // |dr/dq|_F, by a plain loop (Eigen's packet reduction trips GCC 12 under AVX-512)
    for (int j = 0; j < arm.num_joints(); ++j) {
      for (int i = 0; i < 6; ++i) size2 += Jr(i, j) * Jr(i, j);
    }
    const Scalar size = std::sqrt(size2);
    Joints g = Scalar(2) * Jr.transpose().lazyProduct(r);
    detail::hold_at_limits(arm, q, Joints(-g), Jr);  // the projected gradient: held directions out
    g = Scalar(2) * Jr.transpose().lazyProduct(r);
    return double(g.norm()) <= 1e-4 * 2.0 * double(size) * double(r.norm());
  }

  // The residual vector r with f = |r|^2 and its exact Jacobian dr/dq: [p - p*; w rho] for a pose,
  // [p - p*; w (z - z*)] for an aim, [0; w rho] for an orientation, where rho = 2 sin(theta / 2) times
  // the axis of M = R*^T R (vee(M - M^T) / (2 c), c = sqrt(1 + tr M) / 2 = cos(theta / 2)): six
  // residuals, zero only where the angle the solvers judge is zero (a truncated MSF's R is not
  // orthonormal, and the nine of R - R* cannot all vanish near the target), and no false zero at
  // theta = pi (sin theta has one). |w rho|^2 = w^2 |R - R*|_F^2 / 2 for a rotation.
  using Residual = Eigen::Matrix<Scalar, 6, 1>;
  using ResidualJacobian = Eigen::Matrix<Scalar, 6, Arm::kJoints>;
  bool residual(const Joints& q, Residual& r, ResidualJacobian* Jr) noexcept {
    using std::sqrt;
    typename Arm::Transform T;
    if (try_pose_derivatives(arm, q, xi, D, &T, frame) != Status::ok) return false;
    const Scalar w(std::sqrt(weight2));
    r.setZero();
    if (Jr != nullptr) Jr->setZero(6, arm.num_joints());
    if (task != PoseTask::orientation) {
      r.template head<3>() = T.translation() - position;
      if (Jr != nullptr) Jr->template topRows<3>() = D.template bottomRows<3>();
    }
    if (task == PoseTask::aim) {
      r.template tail<3>() = w * (T.linear().col(2) - rotation.col(2));
      if (Jr != nullptr) Jr->template bottomRows<3>() = w * D.template middleRows<3>(6);  // dR/dq's column 2
      return r.allFinite();
    }
    const Eigen::Matrix<Scalar, 3, 3> M = rotation.transpose() * T.linear();
    const Eigen::Matrix<Scalar, 3, 1> a(M(2, 1) - M(1, 2), M(0, 2) - M(2, 0), M(1, 0) - M(0, 1));
    const Scalar c = sqrt(std::max(Scalar(1) + M.trace(), Scalar(1e-24))) / Scalar(2);
    r.template tail<3>() = w * a / (Scalar(2) * c);
    if (Jr != nullptr) {
      for (int j = 0; j < arm.num_joints(); ++j) {
        const Eigen::Matrix<Scalar, 3, 3> dM =
            rotation.transpose() * Eigen::Map<const Eigen::Matrix<Scalar, 3, 3>>(D.col(j).data());
        const Eigen::Matrix<Scalar, 3, 1> da(dM(2, 1) - dM(1, 2), dM(0, 2) - dM(2, 0), dM(1, 0) - dM(0, 1));
        const Scalar dc = dM.trace() / (Scalar(8) * c);
        Jr->col(j).template tail<3>() = w * (da / (Scalar(2) * c) - a * dc / (Scalar(2) * c * c));
      }
    }
    return r.allFinite();
  }

  // Levenberg-Marquardt on r from q, inside the limits (active set: a joint on a bound that the step
  // pushes outward is held), until f <= stop or no descent is left. L-BFGS creeps along the flat
  // directions of an ill-conditioned pose problem; this finishes such a descent in a few steps, and its
  // end point is a minimum the stationarity test can trust. Updates best_q / best_f.
  void polish(Joints q, double stop, int max_iterations) noexcept {
    Residual r, r_try;
    ResidualJacobian Jr(6, arm.num_joints()), Jr_try(6, arm.num_joints()), held(6, arm.num_joints());
    if (!residual(q, r, &Jr)) return;
    ++evaluations;
    double f = double(r.squaredNorm()), mu = 1e-6;
    record(q, f);
    using Square = Eigen::Matrix<Scalar, Arm::kJoints, Arm::kJoints>;
    for (int it = 0; it < max_iterations && f > stop; ++it) {
      held = Jr;
      detail::to_solver_columns(arm, held);
      Joints g = held.transpose().lazyProduct(r);
      detail::hold_at_limits(arm, q, Joints(-g), held);  // held by a limit: out of the step
      g = held.transpose().lazyProduct(r);
      Square A = held.transpose().lazyProduct(held);  // small: coefficient-based, no GEMM
      const Scalar damping = Scalar(mu) * (A.diagonal().maxCoeff() + Scalar(1e-30));
      A.diagonal().array() += damping;
      Joints dq = -g;
      const bool solved = solve_positive_definite(A, dq);
      detail::to_arm_step(arm, dq);
      Joints q_try = q + dq;
      project_to_limits(arm, q_try);
      ++evaluations;
      if (solved && dq.allFinite() && residual(q_try, r_try, &Jr_try) && double(r_try.squaredNorm()) < f) {
        q = q_try;
        r = r_try;
        Jr = Jr_try;
        f = double(r.squaredNorm());
        record(q, f);
        mu = std::max(mu * 0.1, 1e-15);
      } else {
        mu *= 10;
        if (mu > 1e6) return;  // no descent left here
      }
    }
  }

  void record(const Joints& q, double f) noexcept {
    if (f < best_f) {
      best_f = f;
      best_q = q;
    }
  }

  static double callback(unsigned, const double* x, double* gradient, void* data) {
    return static_cast<PoseProblem*>(data)->evaluate(x, gradient);
  }
};

}  // namespace modalkin::detail
