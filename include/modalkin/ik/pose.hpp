#pragma once
// Pose inverse kinematics with NLopt (sections 4.6 and 5.4): position and orientation, orientation
// alone, with the actuator limits as bounds. Link modalkin::nlopt.
//
// Objective, singularity-free (no Euler angles): f(q) = |p(q) - p*|^2 + w^2 |R(q) - R*|_F^2 / 2,
// where |R - R*|_F^2 / 2 = 2 (1 - cos theta) ~ theta^2 for the angle theta of R*^T R. The gradient is
// analytic from the arm's exact pose derivatives: df/dq_j = 2 (p - p*) . dp/dq_j + w^2 <R - R*, dR/dq_j>_F
// (not from the angular Jacobian, whose [w]x R is dR/dq only for an orthonormal model).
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
  typename Arm::PoseDerivatives D;

  // f(q) and, when asked, its gradient, from the exact pose derivatives dR/dq_j and dp/dq_j (a truncated
  // MSF's R is not orthonormal, so [w_j]x R would not be the derivative of its own f). `scale`, when
  // asked, is |dr/dq|_F of the residual vector r with f = |r|^2: the yardstick of stationarity.
  double objective(const Joints& q, double* gradient, double* scale = nullptr) noexcept {
    typename Arm::Transform T;
    if (arm.try_pose_derivatives(q, xi, D, &T, frame) != Status::ok) return HUGE_VAL;
    const bool with_position = task != PoseTask::orientation;
    const Eigen::Matrix<Scalar, 3, 1> e =
        with_position ? Eigen::Matrix<Scalar, 3, 1>(T.translation() - position) : Eigen::Matrix<Scalar, 3, 1>::Zero();
    // Orientation term: rotation |R - R*|_F^2 / 2 = 2 (1 - cos angle) ~ angle^2; aim |z - z*|^2 with
    // z* = column 2 of `rotation`. E is what dR/dq_j is dotted with (Frobenius) in its gradient.
    Eigen::Matrix<Scalar, 3, 3> E = T.linear() - rotation;
    double f;
    if (task == PoseTask::aim) {
      E.template leftCols<2>().setZero();
      f = weight2 * double(E.col(2).squaredNorm());
      E.col(2) *= Scalar(2);
    } else {
      f = weight2 * double(E.squaredNorm()) / 2.0;
    }
    f += double(e.squaredNorm());
    if (gradient != nullptr) {
      const Eigen::Map<const Eigen::Matrix<Scalar, 9, 1>> E_vec(E.data());
      for (int j = 0; j < arm.num_joints(); ++j) {
        gradient[j] = weight2 * double(D.col(j).template head<9>().dot(E_vec)) +
                      2.0 * double(D.col(j).template tail<3>().dot(e));
      }
    }
    if (scale != nullptr) {
      const double rotation_rows = task == PoseTask::aim ? double(D.template middleRows<3>(6).squaredNorm())
                                                         : double(D.template topRows<9>().squaredNorm()) / 2.0;
      *scale = std::sqrt(weight2 * rotation_rows + (with_position ? double(D.template bottomRows<3>().squaredNorm()) : 0.0));
    }
    return std::isfinite(f) ? f : HUGE_VAL;
  }

  double evaluate(const double* x, double* gradient) noexcept {
    ++evaluations;
    Joints q(arm.num_joints());
    for (int j = 0; j < arm.num_joints(); ++j) q[j] = Scalar(x[j]);
    const double f = objective(q, gradient);
    record(q, f);
    return f;
  }

  // First-order stationary on the box of actuator limits: the projected gradient is negligible
  // against |dr/dq| |r|, the size it has when the residual r still has a descent direction.
  bool stationary(const Joints& q) noexcept {
    Eigen::VectorXd g(arm.num_joints());  // off the hot path: once per solve that did not converge
    double scale = 0;
    const double f = objective(q, g.data(), &scale);
    if (!std::isfinite(f)) return false;
    for (int j = 0; j < arm.num_joints(); ++j) {
      const auto& s = arm.sections()[static_cast<std::size_t>(j / 3)];
      if ((q[j] <= s.l_min && g[j] > 0) || (q[j] >= s.l_max && g[j] < 0)) g[j] = 0;  // held by a bound
    }
    return g.norm() <= 1e-4 * 2.0 * scale * std::sqrt(f);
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
      Joints g = Jr.transpose() * r;
      for (int j = 0; j < arm.num_joints(); ++j) {  // held by a bound: out of the step
        const auto& s = arm.sections()[static_cast<std::size_t>(j / 3)];
        if ((q[j] <= s.l_min && g[j] > Scalar(0)) || (q[j] >= s.l_max && g[j] < Scalar(0))) {
          Jr.col(j).setZero();
          g[j] = Scalar(0);
        }
      }
      Square A = Jr.transpose() * Jr;
      const Scalar damping = Scalar(mu) * (A.diagonal().maxCoeff() + Scalar(1e-30));
      A.diagonal().array() += damping;
      const Joints dq = -A.ldlt().solve(g);
      Joints q_try = q + dq;
      arm.clamp_to_limits(q_try);
      ++evaluations;
      if (dq.allFinite() && residual(q_try, r_try, nullptr) && double(r_try.squaredNorm()) < f) {
        q = q_try;
        f = double(r_try.squaredNorm());
        record(q, f);
        if (!residual(q, r, &Jr)) return;
        ++evaluations;
        mu = std::max(mu * 0.1, 1e-15);
      } else {
        mu *= 10;
        if (mu > 1e6) return;  // no descent left here
        residual(q, r, &Jr);   // Jr's held columns were zeroed: restore them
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
  arm.clamp_to_limits(result.q);
  const Scalar xi = options.xi < 0 ? Scalar(arm.num_sections()) : Scalar(options.xi);
  const char* invalid = !start_ok ? "q0 must be finite with 3 entries per section" : invalid_option(options);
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
                           typename Arm::PoseDerivatives(12, arm.num_joints())};
  const unsigned n = static_cast<unsigned>(arm.num_joints());
  Eigen::VectorXd lower(n), upper(n), x(n);  // NLopt works in double whatever the arm's scalar
  for (int j = 0; j < arm.num_joints(); ++j) {
    lower[j] = double(arm.sections()[static_cast<std::size_t>(j / 3)].l_min);
    upper[j] = double(arm.sections()[static_cast<std::size_t>(j / 3)].l_max);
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
    if (!within_tolerance(dp, dtheta)) {  // finish the descent NLopt left
      problem.polish(problem.best_q, stop, 30);
      residuals(problem.best_q, dp, dtheta);
    }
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
