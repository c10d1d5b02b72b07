#pragma once
// Rollouts: fixed steps (dynamics/integrator.hpp) over a horizon, the generalised force from a
// callback per step (a controller of dynamics/controllers.hpp, a recorded command, zero).
//
//   try_rollout(dyn, ws, q, v, tau, steps, dt, force, record)   the loop, into the caller's storage:
//       noexcept and allocation-free given a workspace (and a force and record that are)
//   simulate(dyn, q0, v0, duration, dt, force)                  set-up code: the trajectory, allocated
//
// force(t, q, v, tau), or force(step, t, q, v, tau) when it needs the step's index, writes tau; a
// force that returns bool stops the rollout with invalid_input by returning false. try_rollout is
// noexcept: its force and record must not throw (a Python callable's error is caught and reported).

#include <stdexcept>
#include <type_traits>
#include <vector>

#include <Eigen/StdVector>

#include "modalkin/dynamics/integrator.hpp"

namespace modalkin {

// How many states a rollout of `steps` records every `record_every` steps: the first, every
// record_every-th, and the last always.
constexpr int recorded_states(int steps, int record_every) noexcept {
  return 1 + steps / record_every + (steps % record_every != 0 ? 1 : 0);
}

struct RolloutReport {
  // ok; beyond_limits if some step was (the rollout went on); invalid_input, diverged or not_converged
  // if a step was, where the rollout stopped with (q, v) its last finite state.
  StepStatus status = StepStatus::ok;
  int failed_step = -1;  // the step that gave the status, -1 for ok
  int steps_taken = 0;
};

namespace detail {
template <class Force, class Joints>
bool apply_force(Force& force, int step, double t, const Joints& q, const Joints& v, Joints& tau) {
  if constexpr (std::is_invocable_v<Force&, int, double, const Joints&, const Joints&, Joints&>) {
    using R = std::invoke_result_t<Force&, int, double, const Joints&, const Joints&, Joints&>;
    if constexpr (std::is_same_v<R, bool>) {
      return force(step, t, q, v, tau);
    } else {
      force(step, t, q, v, tau);
      return true;
    }
  } else {
    using R = std::invoke_result_t<Force&, double, const Joints&, const Joints&, Joints&>;
    if constexpr (std::is_same_v<R, bool>) {
      return force(t, q, v, tau);
    } else {
      force(t, q, v, tau);
      return true;
    }
  }
}
}  // namespace detail

// From (q, v) at t = 0, `steps` steps of dt; record(j, q, v) gets recorded state j of
// recorded_states(steps, record_every) (state j at step min(j * record_every, steps)). q and v end
// as the last state; tau as the last force.
template <class A, class Force, class Record>
RolloutReport try_rollout(const ArmDynamics<A>& dyn, DynamicsWorkspace<A>& ws, typename A::Joints& q,
                          typename A::Joints& v, typename A::Joints& tau, int steps, double dt, Force&& force,
                          Record&& record, Integrator integrator = Integrator::semi_implicit_euler,
                          int record_every = 1) noexcept {
  RolloutReport report;
  if (steps < 0 || record_every < 1) {
    report.status = StepStatus::invalid_input;
    return report;
  }
  int recorded = 0;
  record(recorded++, q, v);
  for (int i = 0; i < steps; ++i) {
    StepStatus s = StepStatus::invalid_input;
    if (detail::apply_force(force, i, i * dt, q, v, tau)) {
      s = try_step(dyn, ws, q, v, tau, typename A::Scalar(dt), integrator);
    }
    const bool stops = s == StepStatus::invalid_input || s == StepStatus::diverged || s == StepStatus::not_converged;
    if (stops || (s == StepStatus::beyond_limits && report.status == StepStatus::ok)) {
      report.status = s;
      report.failed_step = i;
    }
    if (stops) return report;
    report.steps_taken = i + 1;
    if ((i + 1) % record_every == 0 || i + 1 == steps) record(recorded++, q, v);
  }
  return report;
}

template <class A>
struct Trajectory {
  std::vector<double> t;                                                            // s, from 0
  std::vector<typename A::Joints, Eigen::aligned_allocator<typename A::Joints>> q;  // one per time
  std::vector<typename A::Joints, Eigen::aligned_allocator<typename A::Joints>> v;
  // As RolloutReport's; where the rollout stopped, the last state recorded is the last finite one.
  StepStatus status = StepStatus::ok;
  int failed_step = -1;
};

// From (q0, v0) at t = 0 for `duration` s in steps of dt; records every `record_every`-th state (the
// first and the last always). Stops at invalid_input, diverged or not_converged.
template <class A, class Force>
Trajectory<A> simulate(const ArmDynamics<A>& dyn, const typename A::Joints& q0, const typename A::Joints& v0,
                       double duration, double dt, Force&& force,
                       Integrator integrator = Integrator::semi_implicit_euler, int record_every = 1) {
  if (!(duration >= 0) || !(dt > 0) || record_every < 1) {
    throw std::invalid_argument("modalkin: simulate: duration >= 0, dt > 0 and record_every >= 1");
  }
  DynamicsWorkspace<A> ws(dyn);
  Trajectory<A> out;
  typename A::Joints q = q0, v = v0, tau = A::Joints::Zero(dyn.num_joints());
  const int steps = static_cast<int>(duration / dt + 0.5);
  auto record = [&](int j, const typename A::Joints& qj, const typename A::Joints& vj) {
    out.t.push_back(std::min(j * record_every, steps) * dt);
    out.q.push_back(qj);
    out.v.push_back(vj);
  };
  const RolloutReport report = try_rollout(dyn, ws, q, v, tau, steps, dt, force, record, integrator, record_every);
  out.status = report.status;
  out.failed_step = report.failed_step;
  if (report.failed_step >= 0 && report.status != StepStatus::beyond_limits &&
      out.t.back() != report.failed_step * dt) {
    out.t.push_back(report.failed_step * dt);  // the last finite state
    out.q.push_back(q);
    out.v.push_back(v);
  }
  return out;
}

}  // namespace modalkin
