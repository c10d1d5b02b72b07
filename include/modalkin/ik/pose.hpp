#pragma once
// Pose inverse kinematics with NLopt (sections 4.6 and 5.4): position and orientation, orientation
// alone, within the joint limits: NLopt's bounds are the box of limits, and a smaller feasible set (a
// bending disk) is met by projection inside the objective (PoseProblem::evaluate). Link modalkin::nlopt.
//
// Objective, singularity-free (no Euler angles): f(q) = |p(q) - p*|^2 + w^2 |R(q) - R*|_F^2 / 2,
// where |R - R*|_F^2 / 2 = 2 (1 - cos theta) ~ theta^2 for the angle theta of R*^T R. NLopt descends
// with the analytic gradient from the geometric Jacobian; a Levenberg-Marquardt polish on the residual
// vector with the exact pose derivatives finishes what it leaves near a solution, and the same exact
// derivatives decide whether an unconverged point is a real (stationary) minimum: "unreachable".
// NLopt's C API is used so nothing throws; the solver keeps the best point it evaluated itself,
// re-checks the residuals against the tolerances rather than trusting NLopt's status, clamps the
// start into the bounds and bounds every run by evaluations and wall time. Deterministic restarts
// from Halton points run while the budget lasts. Not allocation-free: NLopt allocates its workspace.

#include <chrono>
#include <cmath>
#include <cstdint>

#include <nlopt.h>

#include <Eigen/Geometry>

#include "modalkin/euler_zxz.hpp"
#include "modalkin/ik/result.hpp"
#include "modalkin/ik/start_points.hpp"
#include "modalkin/status.hpp"
#include "modalkin/xi.hpp"

namespace modalkin {

// Measured on 300 random reachable poses of the prototype, cold-started (bench_ik, README): L-BFGS
// converged on all with 0.1-0.3 restarts per solve and ~70-110 us; SLSQP on all with ~1.4 restarts and
// ~320-470 us; MMA on under half within 1000 evaluations. Hence L-BFGS by default.
enum class PoseAlgorithm : std::uint8_t {
  lbfgs,  // NLOPT_LD_LBFGS: limited-memory BFGS with bound constraints (default)
  slsqp,  // NLOPT_LD_SLSQP: sequential quadratic programming
  mma,    // NLOPT_LD_MMA: method of moving asymptotes
};

struct PoseOptions {
  double position_tolerance = 1e-7;     // m
  double orientation_tolerance = 1e-6;  // rad
  double orientation_weight = 0.1;      // m per rad: how much one radian of error weighs against a metre
  PoseAlgorithm algorithm = PoseAlgorithm::lbfgs;
  int max_evaluations = 300;            // per attempt
  double max_time = 0.05;               // s, for the whole solve including restarts
  int restarts = 20;                    // further attempts from Halton start points
  double xi = -1.0;                     // point along the arm; negative means the tip
  JointFrame frame = JointFrame::after_offset;  // at an integer xi: before or after that joint's offset
};

// Angle of R_a^T R_b, accurate at 0 and at pi.
template <class Scalar>
Scalar rotation_angle_between(const Eigen::Matrix<Scalar, 3, 3>& Ra, const Eigen::Matrix<Scalar, 3, 3>& Rb) {
  using std::atan2;
  const Eigen::Matrix<Scalar, 3, 3> M = Ra.transpose() * Rb;
  const Eigen::Matrix<Scalar, 3, 1> v(M(2, 1) - M(1, 2), M(0, 2) - M(2, 0), M(1, 0) - M(0, 1));
  return atan2(v.norm() / Scalar(2), (M.trace() - Scalar(1)) / Scalar(2));
}

namespace detail {

enum class PoseTask : std::uint8_t {
  pose,         // position and rotation
  orientation,  // rotation only
  aim,          // position, and the tip's z axis along a direction (rotation about it free)
};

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
  typename Arm::Jacobian J;          // NLopt's objective
  typename Arm::PoseDerivatives D;   // the polish and the stationarity test

  // f(q) and, when asked, NLopt's gradient: df/dq_j = 2 (p - p*) . Jv_j + w^2 Jw_j . v with
  // v = vee(R R*^T - R* R^T), from the geometric Jacobian. That is the exact gradient for an orthonormal
  // model; for a truncated MSF it is the gradient of the nearest orthonormal surrogate, and it is the
  // faster descent: measured on 300 cold-started prototype poses (Modal<11>), the exact gradient took
  // 107 evaluations and 200 us per solve against 80 and 86 us. Where the surrogate's inconsistency
  // shows (near the solution, on a model far from orthonormal), polish() and stationary() use the exact
  // derivatives.
  double objective(const Joints& q, double* gradient) noexcept {
    typename Arm::Transform T;
    if (arm.try_jacobian(q, xi, J, &T, frame) != Status::ok) return HUGE_VAL;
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
    arm.project_to_limits(q);
    const double f = objective(q, gradient);
    if (gradient != nullptr && !(q == x_in)) {
      Joints g(arm.num_joints());
      for (int j = 0; j < arm.num_joints(); ++j) g[j] = Scalar(gradient[j]);
      arm.pull_back_through_projection(x_in, g);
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
    ResidualJacobian Jr(12, arm.num_joints());
    if (!residual(q, r, &Jr)) return false;
    Scalar size2(0);  // |dr/dq|_F, by a plain loop (Eigen's packet reduction trips GCC 12 under AVX-512)
    for (int j = 0; j < arm.num_joints(); ++j) {
      for (int i = 0; i < 12; ++i) size2 += Jr(i, j) * Jr(i, j);
    }
    const Scalar size = std::sqrt(size2);
    Joints g = Scalar(2) * Jr.transpose().lazyProduct(r);
    arm.hold_at_limits(q, Joints(-g), Jr);  // the projected gradient: held directions out
    g = Scalar(2) * Jr.transpose().lazyProduct(r);
    return double(g.norm()) <= 1e-4 * 2.0 * double(size) * double(r.norm());
  }

  // The residual vector r with f = |r|^2 and its exact Jacobian dr/dq: [p - p*; w vec(R - R*) / sqrt 2]
  // for a pose, [p - p*; w (z - z*)] for an aim, [0; w vec(R - R*) / sqrt 2] for an orientation.
  using Residual = Eigen::Matrix<Scalar, 12, 1>;
  using ResidualJacobian = typename Arm::PoseDerivatives;
  bool residual(const Joints& q, Residual& r, ResidualJacobian* Jr) noexcept {
    typename Arm::Transform T;
    if (arm.try_pose_derivatives(q, xi, D, &T, frame) != Status::ok) return false;
    const Scalar w(std::sqrt(weight2)), half(std::sqrt(0.5));
    r.setZero();
    if (task != PoseTask::orientation) r.template head<3>() = T.translation() - position;
    const Eigen::Matrix<Scalar, 3, 3> E = T.linear() - rotation;
    if (task == PoseTask::aim) {
      r.template segment<3>(3) = w * E.col(2);
    } else {
      r.template tail<9>() = w * half * Eigen::Map<const Eigen::Matrix<Scalar, 9, 1>>(E.data());
    }
    if (Jr != nullptr) {
      Jr->setZero(12, arm.num_joints());
      if (task != PoseTask::orientation) Jr->template topRows<3>() = D.template bottomRows<3>();
      if (task == PoseTask::aim) {
        Jr->template middleRows<3>(3) = w * D.template middleRows<3>(6);  // rows of dR/dq's column 2
      } else {
        Jr->template bottomRows<9>() = w * half * D.template topRows<9>();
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
    ResidualJacobian Jr(12, arm.num_joints());
    if (!residual(q, r, &Jr)) return;
    ++evaluations;
    double f = double(r.squaredNorm()), mu = 1e-6;
    record(q, f);
    using Square = Eigen::Matrix<Scalar, Arm::kJoints, Arm::kJoints>;
    for (int it = 0; it < max_iterations && f > stop; ++it) {
      Joints g = Jr.transpose().lazyProduct(r);
      arm.hold_at_limits(q, Joints(-g), Jr);  // held by a limit: out of the step
      g = Jr.transpose().lazyProduct(r);
      Square A = Jr.transpose().lazyProduct(Jr);  // small: coefficient-based, no GEMM
      const Scalar damping = Scalar(mu) * (A.diagonal().maxCoeff() + Scalar(1e-30));
      A.diagonal().array() += damping;
      Joints dq = -g;
      const bool solved = solve_positive_definite(A, dq);
      Joints q_try = q + dq;
      arm.project_to_limits(q_try);
      ++evaluations;
      if (solved && dq.allFinite() && residual(q_try, r_try, nullptr) && double(r_try.squaredNorm()) < f) {
        q = q_try;
        f = double(r_try.squaredNorm());
        record(q, f);
        if (!residual(q, r, &Jr)) return;
        ++evaluations;
        mu = std::max(mu * 0.1, 1e-15);
      } else {
        mu *= 10;
        if (mu > 1e6) return;  // no descent left here
        residual(q, r, &Jr);   // Jr's held directions were projected out: restore them
        ++evaluations;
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

inline nlopt_algorithm to_nlopt(PoseAlgorithm a) noexcept {
  switch (a) {
    case PoseAlgorithm::slsqp: return NLOPT_LD_SLSQP;
    case PoseAlgorithm::mma: return NLOPT_LD_MMA;
    case PoseAlgorithm::lbfgs: break;
  }
  return NLOPT_LD_LBFGS;
}

// nullptr when the options are valid, else what is wrong with them.
inline const char* invalid_option(const PoseOptions& o) noexcept {
  if (!(o.position_tolerance > 0)) return "options.position_tolerance must be > 0";
  if (!(o.orientation_tolerance > 0)) return "options.orientation_tolerance must be > 0";
  if (!(o.orientation_weight > 0 && std::isfinite(o.orientation_weight))) {
    return "options.orientation_weight must be finite and > 0";
  }
  if (o.max_evaluations < 1) return "options.max_evaluations must be >= 1";
  if (!(o.max_time > 0)) return "options.max_time must be > 0";
  if (o.restarts < 0) return "options.restarts must be >= 0";
  if (!std::isfinite(o.xi)) return "options.xi must be finite (negative for the tip)";
  return nullptr;
}

// A target rotation is taken as it is when within kTargetRotationDefect of SO(3) (max |R^T R - I|,
// det > 0): a truncated MSF's own rotations are off by their truncation error (3e-2 for Modal<11> at
// 200 degrees of bend), and the arm can meet them exactly; anything further off is not a rotation.
inline constexpr double kTargetRotationDefect = 0.1;

template <class Arm>
SolveResult<typename Arm::Joints, typename Arm::Scalar> solve_pose_task(
    const Arm& arm, const Eigen::Matrix<typename Arm::Scalar, 3, 1>& position,
    const Eigen::Matrix<typename Arm::Scalar, 3, 3>& rotation, PoseTask task, const typename Arm::Joints& q0,
    const PoseOptions& options) noexcept {
  using Scalar = typename Arm::Scalar;
  using Joints = typename Arm::Joints;
  using Clock = std::chrono::steady_clock;
  const auto started = Clock::now();
  SolveResult<Joints, Scalar> result;
  const bool start_ok = q0.size() == arm.num_joints() && q0.allFinite();
  result.q = start_ok ? Joints(q0) : Joints(Joints::Zero(arm.num_joints()));
  arm.project_to_limits(result.q);
  const Scalar xi = options.xi < 0 ? Scalar(arm.num_sections()) : Scalar(options.xi);
  const char* invalid = !start_ok ? "q0 must be finite with the arm's joint count" : invalid_option(options);
  if (invalid == nullptr && xi > Scalar(arm.num_sections())) invalid = "options.xi must be <= the section count";
  if (invalid == nullptr && !position.allFinite()) invalid = "the target position must be finite";
  if (invalid == nullptr) {
    const bool rotation_ok =
        rotation.allFinite() && rotation.determinant() > Scalar(0) &&
        (rotation.transpose() * rotation - Eigen::Matrix<Scalar, 3, 3>::Identity()).cwiseAbs().maxCoeff() <
            Scalar(kTargetRotationDefect);
    if (!rotation_ok) {
      invalid = task == PoseTask::aim ? "the aim direction must be finite and non-zero"
                                      : "the target is not a rotation (finite, det > 0, max |R^T R - I| < 0.1)";
    }
  }
  if (invalid != nullptr) {
    result.status = SolveStatus::invalid_input;
    result.detail = invalid;
    return result;
  }
  const Eigen::Matrix<Scalar, 3, 3>& target_rotation = rotation;

  PoseProblem<Arm> problem{arm, position, target_rotation, xi, options.frame, task,
                           options.orientation_weight * options.orientation_weight, result.q, INFINITY, 0,
                           typename Arm::Jacobian(6, arm.num_joints()), typename Arm::PoseDerivatives(12, arm.num_joints())};
  const unsigned n = static_cast<unsigned>(arm.num_joints());
  Eigen::VectorXd lower(n), upper(n), x(n);  // NLopt works in double whatever the arm's scalar
  const Joints lower_limits = arm.lower_limits(), upper_limits = arm.upper_limits();
  for (int j = 0; j < arm.num_joints(); ++j) {
    lower[j] = double(lower_limits[j]);
    upper[j] = double(upper_limits[j]);
  }
  const auto residuals = [&](const Joints& q, Scalar& dp, Scalar& dtheta) {
    typename Arm::Transform T;
    arm.try_pose(q, xi, T, options.frame);
    dp = task != PoseTask::orientation ? Scalar((T.translation() - position).stableNorm()) : Scalar(0);
    if (task == PoseTask::aim) {
      using std::atan2;
      const Eigen::Matrix<Scalar, 3, 1> z = T.linear().col(2), d = target_rotation.col(2);
      dtheta = atan2(z.cross(d).norm(), z.dot(d));
    } else {
      dtheta = rotation_angle_between<Scalar>(target_rotation, T.linear());
    }
  };
  const auto within_tolerance = [&](Scalar dp, Scalar dtheta) {
    return dp <= Scalar(options.position_tolerance) && dtheta <= Scalar(options.orientation_tolerance);
  };

  bool out_of_time = false, out_of_evaluations = true;
  Joints start = result.q;
  for (int attempt = 0; attempt <= options.restarts; ++attempt) {
    const double elapsed = std::chrono::duration<double>(Clock::now() - started).count();
    if (elapsed >= options.max_time) {
      out_of_time = true;
      break;
    }
    if (attempt > 0) {
      halton_start(arm, attempt, start, joints_up_to(arm, double(xi)));
      ++result.restarts;
    }
    nlopt_opt opt = nlopt_create(to_nlopt(options.algorithm), n);
    if (opt == nullptr) break;
    nlopt_set_lower_bounds(opt, lower.data());
    nlopt_set_upper_bounds(opt, upper.data());
    nlopt_set_min_objective(opt, &PoseProblem<Arm>::callback, &problem);
    nlopt_set_maxeval(opt, options.max_evaluations);
    nlopt_set_maxtime(opt, options.max_time - elapsed);
    nlopt_set_xtol_abs1(opt, 1e-15);
    nlopt_set_ftol_abs(opt, 1e-30);
    // f at the tolerances, with margin: stop as soon as both residuals are surely met
    const double stop = 0.01 * std::min(options.position_tolerance * options.position_tolerance,
                                        problem.weight2 * options.orientation_tolerance * options.orientation_tolerance);
    nlopt_set_stopval(opt, stop);
    for (unsigned j = 0; j < n; ++j) x[j] = std::min(upper[j], std::max(lower[j], double(start[j])));
    double minf = HUGE_VAL;
    const nlopt_result code = nlopt_optimize(opt, x.data(), &minf);  // any code: the best point is ours
    nlopt_destroy(opt);
    out_of_evaluations = code == NLOPT_MAXEVAL_REACHED;
    if (code == NLOPT_MAXTIME_REACHED) out_of_time = true;
    Scalar dp, dtheta;
    residuals(problem.best_q, dp, dtheta);
    // Finish a descent NLopt left close to a solution (f below 1e-6: about a millimetre); from farther
    // away a restart does better than polishing a local minimum. Where the feasible set is not NLopt's
    // box (a bending disk), L-BFGS stalls against the projection near the solution, and the polish,
    // which keeps to the set by its active set, finishes from farther (f below 1e-2: measured, 1000
    // random poses of two 90-degree inextensible sections: 951 solved with 1e-6, 1000 with 1e-2).
    const double polish_below = Arm::kBoxLimits ? 1e-6 : 1e-2;
    if (!within_tolerance(dp, dtheta) && problem.best_f < polish_below) {
      problem.polish(problem.best_q, stop, 30);
      residuals(problem.best_q, dp, dtheta);
    }
    if (within_tolerance(dp, dtheta)) break;
    if (out_of_time) break;
  }
  result.q = problem.best_q;
  arm.project_to_limits(result.q);  // every recorded point is feasible; this makes it a guarantee
  residuals(result.q, result.position_error, result.orientation_error);
  result.iterations = problem.evaluations;
  if (within_tolerance(result.position_error, result.orientation_error)) {
    result.status = SolveStatus::converged;
  } else if (out_of_time) {
    result.status = SolveStatus::time_limit;
  } else if (!out_of_evaluations && problem.stationary(result.q)) {
    result.status = SolveStatus::unreachable;
  } else {
    result.status = SolveStatus::iteration_limit;  // budget spent, or a descent left unfinished
  }
  return result;
}

}  // namespace detail

// Tip (or options.xi) at position p* with rotation R*.
template <class Arm>
SolveResult<typename Arm::Joints, typename Arm::Scalar> solve_pose(
    const Arm& arm, const Eigen::Matrix<typename Arm::Scalar, 3, 1>& position,
    const Eigen::Matrix<typename Arm::Scalar, 3, 3>& rotation, const typename Arm::Joints& q0,
    const PoseOptions& options = {}) noexcept {
  return detail::solve_pose_task(arm, position, rotation, detail::PoseTask::pose, q0, options);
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
  if (!zxz.allFinite()) return solve_pose(arm, position, Eigen::Matrix<typename Arm::Scalar, 3, 3>::Zero().eval(), q0, options);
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
  return detail::solve_pose_task(arm, position, frame, detail::PoseTask::aim, q0, options);
}

// Orientation only, the position left free (the decoupling of section 5.4).
template <class Arm>
SolveResult<typename Arm::Joints, typename Arm::Scalar> solve_orientation(
    const Arm& arm, const Eigen::Matrix<typename Arm::Scalar, 3, 3>& rotation, const typename Arm::Joints& q0,
    const PoseOptions& options = {}) noexcept {
  return detail::solve_pose_task(arm, Eigen::Matrix<typename Arm::Scalar, 3, 1>::Zero().eval(), rotation,
                                 detail::PoseTask::orientation, q0, options);
}

}  // namespace modalkin
