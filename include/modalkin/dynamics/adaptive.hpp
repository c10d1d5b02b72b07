#pragma once
// Error-controlled time stepping for studies (docs/dynamics.md, "Adaptive stepping"): the
// Dormand-Prince 5(4) pair (integrators/dormand_prince.hpp), each step as long as its error estimate
// allows, with the force evaluated at every stage (a function of t, q and v, not held over a step).
// For real-time loops, fixed steps (dynamics/integrator.hpp).
//
//   try_adaptive_step(dyn, ws, t, q, v, dt, t_end, force, options, rejected, taken)   one accepted
//       step: noexcept, allocation-free given an AdaptiveWorkspace
//   try_adaptive_rollout(dyn, ws, q, v, duration, force, record, options)  the loop, into the caller's
//       storage; record(t, q, v, dt) per accepted step
//   simulate_adaptive(dyn, q0, v0, duration, force, options)                set-up code: the trajectory and
//       the step-size history, allocated

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include <Eigen/StdVector>

#include "modalkin/dynamics/integrator.hpp"
#include "modalkin/dynamics/integrators/dormand_prince.hpp"
#include "modalkin/dynamics/simulate.hpp"

namespace modalkin {

// Each step's error estimate e (of q and of v) must meet |e_i| <= absolute + relative max(|y_i|, |y+_i|)
// in every component.
struct AdaptiveOptions {
  double relative_tolerance = 1e-6;
  double absolute_tolerance = 1e-9;  // m, rad, m/s: in the joints' own units
  double initial_step = 1e-4;        // s, the first attempt (the control corrects it)
  double min_step = 1e-12;           // s: a step the tolerance needs shorter fails with not_converged
  double max_step = std::numeric_limits<double>::infinity();

  bool valid() const noexcept {
    return relative_tolerance >= 0 && absolute_tolerance >= 0 && relative_tolerance + absolute_tolerance > 0 &&
        std::isfinite(relative_tolerance) && std::isfinite(absolute_tolerance) && initial_step > 0 &&
        std::isfinite(initial_step) && min_step > 0 && max_step >= min_step;
  }
};

// The dynamics' workspace and the pair's stages, sized once for an arm.
template <class A>
struct AdaptiveWorkspace {
  AdaptiveWorkspace() = default;  // for a compile-time section count
  explicit AdaptiveWorkspace(const ArmDynamics<A>& dyn) : dynamics(dyn) {
    stages.resize(dyn.num_joints());
    tau.setZero(dyn.num_joints());
  }
  bool fits(const ArmDynamics<A>& dyn) const noexcept {
    return dynamics.fits(dyn) && stages.q.size() == dyn.num_joints() && tau.size() == dyn.num_joints();
  }

  // Forgets the last step's end state and derivative, which the next step would reuse.
  void restart() noexcept { stages.first_t = std::numeric_limits<double>::quiet_NaN(); }

  DynamicsWorkspace<A> dynamics;
  detail::DormandPrinceStages<A> stages;
  typename A::Joints tau;
};

// What an adaptive run did: the status as RolloutReport's, the accepted and rejected attempts, the
// shortest and longest accepted step, and the time reached.
struct AdaptiveReport {
  StepStatus status = StepStatus::ok;
  int steps_taken = 0, rejected_steps = 0;
  double shortest_step = std::numeric_limits<double>::infinity(), longest_step = 0, t = 0;
};

namespace detail {
// The error estimate over the tolerance, the largest over q's and v's components.
template <class A>
double scaled_error(const DormandPrinceStages<A>& st, const typename A::Joints& q, const typename A::Joints& v,
                    const AdaptiveOptions& o) noexcept {
  using std::abs;
  double worst = 0;
  for (int i = 0; i < q.size(); ++i) {
    const double sq = o.absolute_tolerance + o.relative_tolerance * std::max(abs(q[i]), abs(st.q_new[i]));
    const double sv = o.absolute_tolerance + o.relative_tolerance * std::max(abs(v[i]), abs(st.v_new[i]));
    // An exact component meets any tolerance, a zero one too (0 / 0 would be NaN).
    if (st.q_error[i] != 0) worst = std::max(worst, abs(st.q_error[i]) / sq);
    if (st.v_error[i] != 0) worst = std::max(worst, abs(st.v_error[i]) / sv);
  }
  return worst;
}
}  // namespace detail

// From (q, v) at time t, one step accepted by the error control, no further than t_end: dt is the
// first attempt's length on entry and the next step's proposal on return, taken the step made, t
// advanced by it, rejected counted up by the attempts the control refused. force(t, q, v, tau) writes
// the force at a stage, a function of its arguments (returning false, if it returns bool, fails the
// step as invalid_input); the first stage is the last accepted step's last, so after changing the
// force call ws.restart(). On failure the state is untouched: invalid_input, not_converged (the
// tolerance needs a step under min_step), diverged (no finite attempt above min_step); beyond_limits
// as try_step. A step that crosses a rigid limit is taken again up to where its chord leaves the set,
// and ends with the impact (dynamics/detail/limit_impacts.hpp).
template <class A, class Force>
StepStatus try_adaptive_step(const ArmDynamics<A>& dyn, AdaptiveWorkspace<A>& ws, double& t, typename A::Joints& q,
                             typename A::Joints& v, double& dt, double t_end, Force&& force,
                             const AdaptiveOptions& options, int& rejected, double& taken) noexcept {
  static_assert(
      std::is_invocable_v<Force&, double, const typename A::Joints&, const typename A::Joints&, typename A::Joints&>,
      "force(t, q, v, tau): an adaptive step evaluates it at its stages' times and states");
  taken = 0;
  if (!ws.fits(dyn) || !options.valid() || !detail::valid_joint_vector(dyn, q) || !detail::valid_joint_vector(dyn, v) ||
      !(dt > 0) || !std::isfinite(dt) || !std::isfinite(t) || !(t_end > t) || !std::isfinite(t_end)) {
    return StepStatus::invalid_input;
  }
  bool force_refused = false;
  auto acceleration = [&](double ts, const typename A::Joints& qs, const typename A::Joints& vs,
                          typename A::Joints& a) noexcept {
    if (!detail::apply_force(force, 0, ts, qs, vs, ws.tau) || !detail::valid_joint_vector(dyn, ws.tau)) {
      force_refused = true;
      return false;
    }
    return try_forward_dynamics(dyn, ws.dynamics, qs, vs, ws.tau, a) == Status::ok;
  };
  double h = std::min({dt, options.max_step, t_end - t});
  bool was_rejected = false, finite = true, aimed = false;
  for (;;) {
    if (h < options.min_step && h < t_end - t) return finite ? StepStatus::not_converged : StepStatus::diverged;
    finite = detail::dormand_prince_attempt(ws.stages, acceleration, t, q, v, h);
    if (force_refused) return StepStatus::invalid_input;
    const double error =
        finite ? detail::scaled_error(ws.stages, q, v, options) : std::numeric_limits<double>::infinity();
    // The classical controller: the error scales as h^5, aimed at 0.9^5 of the tolerance, the change
    // kept within [0.2, 5] (and never growing right after a rejection).
    double factor = error > 0 ? 0.9 * std::pow(error, -0.2) : 5.0;
    factor = factor >= 0.2 ? std::min(factor, was_rejected ? 1.0 : 5.0) : 0.2;  // NaN shrinks too
    if (error <= 1) {
      // A rigid limit crossed within the step: the step again, to where its chord leaves the set.
      if (!aimed && detail::outside_rigid_sets(dyn, ws.stages.q_new)) {
        const double piece = h * detail::exit_fraction(dyn, ws.dynamics, q, ws.stages.q_new);
        aimed = true;
        if (piece >= options.min_step && piece < h) {
          h = piece;
          continue;
        }
      }
      t = h == t_end - t ? t_end : t + h;
      q = ws.stages.q_new;
      v = ws.stages.v_new;
      detail::dormand_prince_accept(ws.stages, t);
      if (detail::outside_rigid_sets(dyn, q)) {  // the impact, and a fresh first stage after it
        detail::resolve_impacts(dyn, ws.dynamics, q, v);
        ws.restart();
      }
      taken = h;
      dt = std::min(h * factor, options.max_step);
      return detail::beyond_tolerance(dyn, q) ? StepStatus::beyond_limits : StepStatus::ok;
    }
    ++rejected;
    was_rejected = true;
    h *= factor;
  }
}

// From (q, v) at t = 0 to `duration`, adaptive steps; record(t, q, v, dt) gets the start (dt = 0) and
// every accepted step. q and v end as the last state. Stops at invalid_input, diverged or
// not_converged (the report says when); beyond_limits is reported and the run goes on.
template <class A, class Force, class Record>
AdaptiveReport try_adaptive_rollout(const ArmDynamics<A>& dyn, AdaptiveWorkspace<A>& ws, typename A::Joints& q,
                                    typename A::Joints& v, double duration, Force&& force, Record&& record,
                                    const AdaptiveOptions& options = {}) noexcept {
  AdaptiveReport report;
  if (!(duration >= 0) || !std::isfinite(duration) || !options.valid()) {
    report.status = StepStatus::invalid_input;
    return report;
  }
  ws.restart();  // this run's force may not be the last run's
  record(0.0, q, v, 0.0);
  double dt = options.initial_step, taken = 0;
  while (report.t < duration) {
    const StepStatus s =
        try_adaptive_step(dyn, ws, report.t, q, v, dt, duration, force, options, report.rejected_steps, taken);
    const bool stops = s != StepStatus::ok && s != StepStatus::beyond_limits;
    if (stops || (s == StepStatus::beyond_limits && report.status == StepStatus::ok)) report.status = s;
    if (stops) return report;
    ++report.steps_taken;
    report.shortest_step = std::min(report.shortest_step, taken);
    report.longest_step = std::max(report.longest_step, taken);
    record(report.t, q, v, taken);
  }
  return report;
}

template <class A>
struct AdaptiveTrajectory {
  std::vector<double> t;                                                            // s, from 0
  std::vector<typename A::Joints, Eigen::aligned_allocator<typename A::Joints>> q;  // one per time
  std::vector<typename A::Joints, Eigen::aligned_allocator<typename A::Joints>> v;
  std::vector<double> dt;  // the step that ended at t[i] (0 for the start): the step-size history
  AdaptiveReport report;
};

// The trajectory of try_adaptive_rollout, every accepted step recorded. Throws std::invalid_argument
// for a negative duration or invalid options.
template <class A, class Force>
AdaptiveTrajectory<A> simulate_adaptive(const ArmDynamics<A>& dyn, const typename A::Joints& q0,
                                        const typename A::Joints& v0, double duration, Force&& force,
                                        const AdaptiveOptions& options = {}) {
  if (!(duration >= 0) || !std::isfinite(duration) || !options.valid()) {
    throw std::invalid_argument(
        "modalkin: simulate_adaptive: a finite duration >= 0, tolerances >= 0 (not both 0), initial_step > 0 "
        "and 0 < min_step <= max_step");
  }
  AdaptiveWorkspace<A> ws(dyn);
  AdaptiveTrajectory<A> out;
  typename A::Joints q = q0, v = v0;
  auto record = [&](double t, const typename A::Joints& qi, const typename A::Joints& vi, double dt) {
    out.t.push_back(t);
    out.q.push_back(qi);
    out.v.push_back(vi);
    out.dt.push_back(dt);
  };
  out.report = try_adaptive_rollout(dyn, ws, q, v, duration, force, record, options);
  return out;
}

}  // namespace modalkin
