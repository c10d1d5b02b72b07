#pragma once
// simulate: a rollout over a horizon with fixed steps (dynamics/integrator.hpp), the generalised force
// from a callback force(t, q, v, tau) per step (a controller, a recorded command, zero). Set-up code:
// it allocates the trajectory it returns; a control loop calls try_step itself.

#include <stdexcept>
#include <vector>

#include <Eigen/StdVector>

#include "modalkin/dynamics/integrator.hpp"

namespace modalkin {

template <class A>
struct Trajectory {
  std::vector<double> t;                                                            // s, from 0
  std::vector<typename A::Joints, Eigen::aligned_allocator<typename A::Joints>> q;  // one per time
  std::vector<typename A::Joints, Eigen::aligned_allocator<typename A::Joints>> v;
  // ok; beyond_limits if some step was (the rollout went on); invalid_input or diverged if a step
  // was, where the rollout stopped (the last state recorded is the last finite one).
  StepStatus status = StepStatus::ok;
  int failed_step = -1;  // the step that gave the status, -1 for ok
};

// From (q0, v0) at t = 0 for `duration` s in steps of dt; records every `record_every`-th state (the
// first and the last always). Stops at invalid_input or diverged.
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
  auto record = [&](int i) {
    out.t.push_back(i * dt);
    out.q.push_back(q);
    out.v.push_back(v);
  };
  record(0);
  for (int i = 0; i < steps; ++i) {
    force(i * dt, q, v, tau);
    const StepStatus s = try_step(dyn, ws, q, v, tau, typename A::Scalar(dt), integrator);
    const bool stops = s == StepStatus::invalid_input || s == StepStatus::diverged;
    if (stops || (s == StepStatus::beyond_limits && out.status == StepStatus::ok)) {
      out.status = s;
      out.failed_step = i;
    }
    if (stops) {
      if (out.t.back() != i * dt) record(i);  // the last finite state
      break;
    }
    if ((i + 1) % record_every == 0 || i + 1 == steps) record(i + 1);
  }
  return out;
}

}  // namespace modalkin
