#pragma once
// Pose inverse kinematics with NLopt (sections 4.6 and 5.4): position and orientation, orientation
// alone, with the actuator limits as bounds. Link modalkin::nlopt.
//
// Objective, singularity-free (no Euler angles): f(q) = |p(q) - p*|^2 + w^2 |R(q) - R*|_F^2 / 2,
// where |R - R*|_F^2 / 2 = 2 (1 - cos theta) ~ theta^2 for the angle theta of R*^T R. The gradient is
// analytic from the arm Jacobian: df/dq_j = 2 (p - p*) . Jv_j + w^2 Jw_j . v with v = 2 vee(skew(R R*^T)).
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

template <class Arm>
struct PoseProblem {
  using Scalar = typename Arm::Scalar;
  using Joints = typename Arm::Joints;
  const Arm& arm;
  Eigen::Matrix<Scalar, 3, 1> position;
  Eigen::Matrix<Scalar, 3, 3> rotation;
  Scalar xi;
  PoseTask task;
  double weight2;
  // best point seen by the objective, whatever NLopt reports
  Joints best_q;
  double best_f = INFINITY;
  int evaluations = 0;
  typename Arm::Jacobian J;

  double evaluate(const double* x, double* gradient) noexcept {
    ++evaluations;
    Joints q(arm.num_joints());
    for (int j = 0; j < arm.num_joints(); ++j) q[j] = Scalar(x[j]);
    typename Arm::Transform T;
    if (arm.try_jacobian(q, xi, J, &T) != Status::ok) return HUGE_VAL;
    // Orientation term and the vector its gradient is dotted with the angular velocity columns:
    // rotation: |R - R*|^2 / 2 with v = 2 vee(skew(R R*^T)); aim, z* = column 2 of `rotation`:
    // |z - z*|^2, and dz/dq_j = w_j x z gives d/dq_j = 2 (w_j x z) . (z - z*) = w_j . v, v = 2 z x (z - z*).
    double f;
    Eigen::Matrix<Scalar, 3, 1> v;
    if (task == PoseTask::aim) {
      const Eigen::Matrix<Scalar, 3, 1> z = T.linear().col(2), dz = z - rotation.col(2);
      f = weight2 * double(dz.squaredNorm());
      v = Scalar(2) * z.cross(dz);  // (w x z) . dz = w . (z x dz)
    } else {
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
    if (!std::isfinite(f)) return HUGE_VAL;
    if (f < best_f) {
      best_f = f;
      best_q = q;
    }
    return f;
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

inline bool valid_options(const PoseOptions& o) noexcept {
  return o.position_tolerance > 0 && o.orientation_tolerance > 0 && o.orientation_weight > 0 &&
         std::isfinite(o.orientation_weight) && o.max_evaluations >= 1 && o.max_time > 0 && o.restarts >= 0 &&
         std::isfinite(o.xi);
}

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
  arm.clamp_to_limits(result.q);
  const Scalar xi = options.xi < 0 ? Scalar(arm.num_sections()) : Scalar(options.xi);
  // A target a little off SO(3) is taken as it is (a truncated MSF's own rotations are off by their
  // truncation error, and the arm can meet them exactly); one far off is not a rotation.
  const bool target_ok = position.allFinite() && rotation.allFinite() &&
                         (rotation.transpose() * rotation - Eigen::Matrix<Scalar, 3, 3>::Identity()).norm() < Scalar(1e-2) &&
                         rotation.determinant() > Scalar(0);
  if (!start_ok || !target_ok || !valid_options(options) || xi > Scalar(arm.num_sections())) {
    result.status = SolveStatus::invalid_input;
    return result;
  }
  const Eigen::Matrix<Scalar, 3, 3>& target_rotation = rotation;

  PoseProblem<Arm> problem{arm, position, target_rotation, xi, task,
                           options.orientation_weight * options.orientation_weight, result.q, INFINITY, 0,
                           typename Arm::Jacobian(6, arm.num_joints())};
  const unsigned n = static_cast<unsigned>(arm.num_joints());
  Eigen::VectorXd lower(n), upper(n), x(n);  // NLopt works in double whatever the arm's scalar
  for (int j = 0; j < arm.num_joints(); ++j) {
    lower[j] = double(arm.sections()[static_cast<std::size_t>(j / 3)].l_min);
    upper[j] = double(arm.sections()[static_cast<std::size_t>(j / 3)].l_max);
  }
  const auto residuals = [&](const Joints& q, Scalar& dp, Scalar& dtheta) {
    typename Arm::Transform T;
    arm.try_pose(q, xi, T);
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
    if (within_tolerance(dp, dtheta)) break;
    if (out_of_time) break;
  }
  result.q = problem.best_q;
  arm.clamp_to_limits(result.q);  // NLopt keeps bounds; this makes it a guarantee
  residuals(result.q, result.position_error, result.orientation_error);
  result.iterations = problem.evaluations;
  if (within_tolerance(result.position_error, result.orientation_error)) {
    result.status = SolveStatus::converged;
  } else if (out_of_time) {
    result.status = SolveStatus::time_limit;
  } else {
    result.status = out_of_evaluations ? SolveStatus::iteration_limit : SolveStatus::unreachable;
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
