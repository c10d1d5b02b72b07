#pragma once
// Position IK with the least holding effort. A redundant arm reaches one target with many joint
// vectors, held against gravity and elasticity by very different forces; of the feasible x with
// p(x) = p*, this takes the one held with the least:
//
//   minimise E(x) = |f(x)|^2 / 2   subject to   p(x) = p*,  x within the box of limits,
//
// x the arm's joints and f the actuator forces conjugate to them (docs/dynamics.md, "Least effort"):
// a chain's holding forces h(q, 0); for a RoutedArm (motors x, q = R^-1 x) f = R^-T h(q, 0), for
// tendon pairs each opposite pair's tension difference, so |f| is the norm of the least tendon
// tensions. Each local minimisation is NLopt's SLSQP from a reaching start (the position IK's answer
// from q0, then from spread Halton points), with dE/dx = (df/dx)^T f, df/dx by central differences of
// the holding forces, and the position Jacobian for the constraint; its end is polished onto the
// target by the position IK, and the least effort of those that reach is kept. Box-limited kinds (a
// bending disk is refused); a RoutedArm's section pulls are its chain's box, searched in the chain's
// joints. noexcept; allocates (NLopt's workspace). Link modalkin::nlopt.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <type_traits>

#include <nlopt.h>

#include <Eigen/Core>

#include "modalkin/arm/arm_traits.hpp"
#include "modalkin/arm/feasible_set.hpp"
#include "modalkin/effort/detail/least_effort_problem.hpp"
#include "modalkin/ik/position.hpp"
#include "modalkin/ik/start_points.hpp"

namespace modalkin {

struct LeastEffortOptions {
  PositionOptions position;   // the reach (tolerance, xi, frame) and the solver of the starts
  int starts = 8;             // local minimisations: from the position IK's answer from q0, then Halton points
  int max_evaluations = 400;  // per local minimisation
};

// |f(x)| (N, or the joints' force units) at the arm's joints x; +infinity where the model gives none.
template <class Arm, class Chain>
double holding_effort(const ArmDynamics<Chain>& dyn, const Arm& arm, const typename Arm::Joints& x) {
  detail::LeastEffortProblem<Arm, Chain> problem(dyn, arm, Eigen::Vector3d::Zero(), 0.0, JointFrame::after_offset);
  return x.size() == arm.num_joints() && x.allFinite() ? problem.effort(x) : std::numeric_limits<double>::infinity();
}

// The tip (or options.position.xi) at target with the least holding effort; dyn is the dynamics of
// chain_of(arm). The result's q reaches the target (converged) or is the position IK's best from q0,
// with its status, when no start reached it.
template <class Arm, class Chain>
SolveResult<typename Arm::Joints, double> solve_position_least_effort(const ArmDynamics<Chain>& dyn, const Arm& arm,
                                                                      const Eigen::Vector3d& target,
                                                                      const typename Arm::Joints& q0,
                                                                      const LeastEffortOptions& options = {}) noexcept {
  static_assert(std::is_same_v<std::decay_t<decltype(chain_of(arm))>, Chain>, "dyn: the dynamics of the arm's chain");
  static_assert(std::is_same_v<typename Arm::Scalar, double>, "least effort: an arm of doubles (NLopt's)");
  using Result = SolveResult<typename Arm::Joints, double>;
  const auto started = std::chrono::steady_clock::now();
  const auto seconds = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  };
  Result best;
  try {
    best.q = arm.zero_joints();
    const char* invalid = nullptr;
    if constexpr (!kMapsJoints<Arm> && !Arm::kBoxLimits) {
      invalid = "least-effort IK: box-limited kinds only (a bending disk is not a box)";
    } else if (q0.size() != arm.num_joints() || !q0.allFinite()) {
      invalid = "q0 must be finite with the arm's joint count";
    } else if (!target.allFinite()) {
      invalid = "target must be finite";
    } else if (options.starts < 1 || options.max_evaluations < 1) {
      invalid = "options.starts and options.max_evaluations must be >= 1";
    } else if (dyn.num_joints() != arm.num_joints()) {
      invalid = "dyn: the dynamics of another arm";
    } else {
      invalid = option_error(options.position);
    }
    if (invalid != nullptr) {
      if (q0.size() == arm.num_joints() && q0.allFinite()) best.q = q0;
      project_to_limits(arm, best.q);
      best.detail = invalid;
      return best;
    }
    const double xi = options.position.xi < 0 ? double(arm.num_sections()) : options.position.xi;
    detail::LeastEffortProblem<Arm, Chain> problem(dyn, arm, target, xi, options.position.frame);
    const typename Arm::Joints lower = lower_limits(arm), upper = upper_limits(arm);
    if ((upper - lower).minCoeff() <= 0) {
      best.q = q0;
      best.detail = "least-effort IK: a joint with no range";
      return best;
    }
    const unsigned n = static_cast<unsigned>(arm.num_joints());
    PositionOptions polish = options.position;
    polish.restarts = 0;
    double least = std::numeric_limits<double>::infinity();
    typename Arm::Joints start = q0, x = q0, z = q0;  // z: x scaled onto [0, 1]
    Result first;
    for (int s = 0; s < options.starts; ++s) {
      if (s > 0) detail::halton_start(arm, 101 + s, start, arm.num_joints());
      const Result reached = solve_position(arm, target, start, options.position);
      if (s == 0) first = reached;
      best.iterations += reached.iterations;
      if (!reached.ok()) continue;
      const double at_start = problem.effort(reached.q);
      problem.set_scale(std::max(0.5 * at_start * at_start, 1e-300));
      problem.to_unit(reached.q, z.data());
      nlopt_opt opt = nlopt_create(NLOPT_LD_SLSQP, n);
      if (opt == nullptr) continue;  // out of memory: this start's reaching point is all it gives
      nlopt_set_lower_bounds1(opt, 0.0);
      nlopt_set_upper_bounds1(opt, 1.0);
      nlopt_set_min_objective(opt, &detail::LeastEffortProblem<Arm, Chain>::objective, &problem);
      const double tol = 0.1 * options.position.tolerance, tolerances[3] = {tol, tol, tol};
      nlopt_add_equality_mconstraint(opt, 3, &detail::LeastEffortProblem<Arm, Chain>::reach, &problem, tolerances);
      nlopt_set_maxeval(opt, options.max_evaluations);
      nlopt_set_xtol_rel(opt, 1e-10);
      nlopt_set_ftol_rel(opt, 1e-12);
      double minimum = 0;
      nlopt_optimize(opt, z.data(), &minimum);  // any code: the end is checked below
      nlopt_destroy(opt);
      problem.to_joints(z.data(), x);
      project_to_limits(arm, x);
      Result polished = solve_position(arm, target, x.allFinite() ? x : reached.q, polish);
      if (!polished.ok()) polished = reached;  // SLSQP wandered: the reaching start stands
      const double effort = problem.effort(polished.q);
      if (effort < least) {
        least = effort;
        const int iterations = best.iterations;
        best = polished;
        best.iterations = iterations;
      }
    }
    if (!(least < std::numeric_limits<double>::infinity())) {  // none reached: the IK's best from q0
      first.seconds = seconds();
      return first;
    }
    best.restarts = options.starts - 1;
    best.seconds = seconds();
    return best;
  } catch (...) {  // out of memory in a workspace or NLopt
    best.status = SolveStatus::invalid_input;
    best.detail = "least-effort IK: out of memory";
    return best;
  }
}

}  // namespace modalkin
