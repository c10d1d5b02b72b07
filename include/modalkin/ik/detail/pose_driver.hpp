#pragma once
// The pose solvers' driver (ik/pose.hpp): from the start and from Halton restarts while the budget
// lasts, Levenberg-Marquardt on the residuals, then NLopt's C API on the objective
// (ik/detail/pose_objective.hpp) and the polish; the best point kept, and the status decided from the
// residuals, the reach bound and the stationarity test rather than from NLopt's status.

#include <chrono>
#include <cmath>

#include <nlopt.h>

#include <Eigen/Core>

#include "modalkin/arm/feasible_set.hpp"
#include "modalkin/ik/detail/pose_objective.hpp"
#include "modalkin/ik/detail/unreachable.hpp"
#include "modalkin/ik/pose_options.hpp"
#include "modalkin/ik/result.hpp"
#include "modalkin/ik/start_points.hpp"
#include "modalkin/shape/euler_zxz.hpp"

namespace modalkin::detail {

inline nlopt_algorithm to_nlopt(PoseAlgorithm a) noexcept {
  switch (a) {
    case PoseAlgorithm::slsqp: return NLOPT_LD_SLSQP;
    case PoseAlgorithm::mma: return NLOPT_LD_MMA;
    case PoseAlgorithm::lbfgs: break;
  }
  return NLOPT_LD_LBFGS;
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
  project_to_limits(arm, result.q);
  const Scalar xi = options.xi < 0 ? Scalar(arm.num_sections()) : Scalar(options.xi);
  const char* invalid = !start_ok ? "q0 must be finite with the arm's joint count" : option_error(options);
  if (invalid == nullptr && xi > Scalar(arm.num_sections())) invalid = "options.xi must be <= the section count";
  if (invalid == nullptr && !position.allFinite()) invalid = "the target position must be finite";
  if (invalid == nullptr) {
    if (!is_rotation(rotation)) {
      invalid = task == PoseTask::aim ? "the aim direction must be finite and non-zero"
                                      : "the target is not a rotation (finite, det > 0, max |R^T R - I| < 0.1)";
    }
  }
  if (invalid != nullptr) {
    result.status = SolveStatus::invalid_input;
    result.detail = invalid;
    result.seconds = std::chrono::duration<double>(Clock::now() - started).count();
    return result;
  }
  const Eigen::Matrix<Scalar, 3, 3>& target_rotation = rotation;

  PoseProblem<Arm> problem{arm,
                           position,
                           target_rotation,
                           xi,
                           options.frame,
                           task,
                           options.orientation_weight * options.orientation_weight,
                           result.q,
                           INFINITY,
                           0,
                           typename Arm::Jacobian(6, arm.num_joints()),
                           typename Arm::PoseDerivatives(12, arm.num_joints())};
  const unsigned n = static_cast<unsigned>(arm.num_joints());
  Eigen::VectorXd lower(n), upper(n), x(n);  // NLopt works in double whatever the arm's scalar
  const Joints lowest = lower_limits(arm), highest = upper_limits(arm);
  for (int j = 0; j < arm.num_joints(); ++j) {
    lower[j] = double(lowest[j]);
    upper[j] = double(highest[j]);
  }
  const auto residuals = [&](const Joints& q, Scalar& dp, Scalar& dtheta) {
    typename Arm::Transform T;
    try_pose(arm, q, xi, T, options.frame);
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

  // f at the tolerances, with margin: stop as soon as both residuals are surely met
  const double stop = 0.01 *
      std::min(options.position_tolerance * options.position_tolerance,
               problem.weight2 * options.orientation_tolerance * options.orientation_tolerance);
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
    // Levenberg-Marquardt on the six residuals first: from most starts it converges in a few dozen
    // evaluations, a fraction of NLopt's; NLopt's descent takes the starts it leaves (docs/ik.md).
    if (options.lm_iterations > 0) {
      problem.polish(start, stop, options.lm_iterations);
      Scalar dp, dtheta;
      residuals(problem.best_q, dp, dtheta);
      if (within_tolerance(dp, dtheta)) break;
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
    // which keeps to the set by its active set, finishes from farther (f below 1e-2; docs/ik.md).
    const double polish_below = box_limits(arm) ? 1e-6 : 1e-2;
    if (!within_tolerance(dp, dtheta) && problem.best_f < polish_below) {
      problem.polish(problem.best_q, stop, 30);
      residuals(problem.best_q, dp, dtheta);
    }
    if (within_tolerance(dp, dtheta)) break;
    if (out_of_time) break;
  }
  result.q = problem.best_q;
  project_to_limits(arm, result.q);  // every recorded point is feasible; this makes it a guarantee
  residuals(result.q, result.position_error, result.orientation_error);
  result.iterations = problem.evaluations;
  result.seconds = std::chrono::duration<double>(Clock::now() - started).count();
  const char* beyond = nullptr;
  if (within_tolerance(result.position_error, result.orientation_error)) {
    result.status = SolveStatus::converged;
  } else if ((beyond = shown_unreachable(arm, position, &target_rotation, task)) != nullptr) {
    result.status = SolveStatus::unreachable;
    result.detail = beyond;
  } else if (out_of_time) {
    result.status = SolveStatus::time_limit;
    result.detail = "options.max_time was spent before the residuals met the tolerances";
  } else {
    result.status = SolveStatus::search_exhausted;
    result.detail = !out_of_evaluations && problem.stationary(result.q)
        ? "every start ended above tolerance; the best point is a local minimum within the limits "
          "(more restarts, or another start, may find the target)"
        : "every start ended above tolerance; the last descent was cut by options.max_evaluations";
  }
  return result;
}

}  // namespace modalkin::detail
