#pragma once
// One fixed time step of the equations of motion (docs/dynamics.md, "Integration"):
//
//   Integrator::semi_implicit_euler   the default: velocity first, then position (symplectic Euler),
//       with the stiff forces (elasticity, the limit penalty, damping) taken implicitly to first order:
//       (M + dt D + dt^2 K) dv = dt (tau - h(q, v) - dt K v),  v+ = v + dv,  q+ = q + dt v+.
//       Unconditionally stable for those forces, so a 1e6 N/m limit penalty holds at 1 ms; first order,
//       and it damps the stiff modes it cannot resolve.
//   Integrator::rk4                   classical Runge-Kutta, fourth order: accurate where the step
//       resolves the fastest mode (stable for omega dt < 2.8), what the energy checks use.
//
// try_step is noexcept and allocation-free given a DynamicsWorkspace. On failure the state is left
// as it was and the status says why.

#include <cstdint>

#include "modalkin/dynamics/equations_of_motion.hpp"

namespace modalkin {

enum class Integrator : std::uint8_t { semi_implicit_euler, rk4 };

enum class StepStatus : std::uint8_t {
  ok,             // the state advanced
  invalid_input,  // wrong sizes, a non-finite state or force, dt not finite and > 0: state untouched
  diverged,       // the step produced a non-finite state (or a singular system): state untouched
  beyond_limits,  // the state advanced, but a joint is past its limit by more than its tolerance
};

constexpr const char* to_string(Integrator i) { return i == Integrator::rk4 ? "rk4" : "semi_implicit_euler"; }
constexpr const char* to_string(StepStatus s) {
  switch (s) {
    case StepStatus::ok: return "ok";
    case StepStatus::invalid_input: return "invalid_input";
    case StepStatus::diverged: return "diverged";
    case StepStatus::beyond_limits: return "beyond_limits";
  }
  return "?";
}

namespace detail {
// Whether some joint is past its limit by more than its section's tolerance times the joint's range.
template <class A>
bool beyond_tolerance(const ArmDynamics<A>& dyn, const typename A::Joints& q) noexcept {
  for (int j = 0; j < dyn.num_joints(); ++j) {
    const auto lo = dyn.lower_limits()[j], hi = dyn.upper_limits()[j];
    const auto slack = dyn.physics(j / A::kDof).limit_tolerance * (hi - lo);
    if (q[j] > hi + slack || q[j] < lo - slack) return true;
  }
  return false;
}

template <class A>
StepStatus semi_implicit_step(const ArmDynamics<A>& dyn, DynamicsWorkspace<A>& ws, typename A::Joints& q,
                              typename A::Joints& v, const typename A::Joints& tau,
                              const typename A::Scalar& dt) noexcept {
  detail::inertial_forces(dyn, ws, q, v, nullptr, true, ws.h);
  elastic_stiffness(dyn, q, ws.K);
  damping_matrix(dyn, ws.D);
  ws.S = ws.M + dt * ws.D + dt * dt * ws.K;
  ws.implicit.compute(ws.S);
  if (ws.implicit.info() != Eigen::Success) return StepStatus::diverged;
  ws.rhs.noalias() = dt * (tau - ws.h);
  ws.rhs.noalias() -= (dt * dt) * (ws.K * v);
  ws.implicit.solveInPlace(ws.rhs);
  ws.v1 = v + ws.rhs;
  ws.q1 = q + dt * ws.v1;
  if (!ws.q1.allFinite() || !ws.v1.allFinite()) return StepStatus::diverged;
  q = ws.q1;
  v = ws.v1;
  return StepStatus::ok;
}

template <class A>
StepStatus rk4_step(const ArmDynamics<A>& dyn, DynamicsWorkspace<A>& ws, typename A::Joints& q, typename A::Joints& v,
                    const typename A::Joints& tau, const typename A::Scalar& dt) noexcept {
  using Scalar = typename A::Scalar;
  // k_i = (v_i, a_i) at (q_i, v_i); the stages' q and v in q2/v2.
  if (try_forward_dynamics(dyn, ws, q, v, tau, ws.k1v) != Status::ok) return StepStatus::diverged;
  ws.k1q = v;
  ws.q2 = q + Scalar(0.5) * dt * ws.k1q;
  ws.v2 = v + Scalar(0.5) * dt * ws.k1v;
  if (try_forward_dynamics(dyn, ws, ws.q2, ws.v2, tau, ws.k2v) != Status::ok) return StepStatus::diverged;
  ws.k2q = ws.v2;
  ws.q2 = q + Scalar(0.5) * dt * ws.k2q;
  ws.v2 = v + Scalar(0.5) * dt * ws.k2v;
  if (try_forward_dynamics(dyn, ws, ws.q2, ws.v2, tau, ws.k3v) != Status::ok) return StepStatus::diverged;
  ws.k3q = ws.v2;
  ws.q2 = q + dt * ws.k3q;
  ws.v2 = v + dt * ws.k3v;
  if (try_forward_dynamics(dyn, ws, ws.q2, ws.v2, tau, ws.a1) != Status::ok) return StepStatus::diverged;
  ws.q1 = q + (dt / Scalar(6)) * (ws.k1q + Scalar(2) * ws.k2q + Scalar(2) * ws.k3q + ws.v2);
  ws.v1 = v + (dt / Scalar(6)) * (ws.k1v + Scalar(2) * ws.k2v + Scalar(2) * ws.k3v + ws.a1);
  if (!ws.q1.allFinite() || !ws.v1.allFinite()) return StepStatus::diverged;
  q = ws.q1;
  v = ws.v1;
  return StepStatus::ok;
}
}  // namespace detail

// Advances (q, v) by dt under the generalised force tau (held over the step).
template <class A>
StepStatus try_step(const ArmDynamics<A>& dyn, DynamicsWorkspace<A>& ws, typename A::Joints& q, typename A::Joints& v,
                    const typename A::Joints& tau, const typename A::Scalar& dt,
                    Integrator integrator = Integrator::semi_implicit_euler) noexcept {
  if (!ws.fits(dyn) || !detail::valid_joint_vector(dyn, q) || !detail::valid_joint_vector(dyn, v) ||
      !detail::valid_joint_vector(dyn, tau) || !(dt > typename A::Scalar(0)) || !detail::is_finite(dt)) {
    return StepStatus::invalid_input;
  }
  const StepStatus s = integrator == Integrator::rk4 ? detail::rk4_step(dyn, ws, q, v, tau, dt)
                                                     : detail::semi_implicit_step(dyn, ws, q, v, tau, dt);
  if (s != StepStatus::ok) return s;
  return detail::beyond_tolerance(dyn, q) ? StepStatus::beyond_limits : StepStatus::ok;
}

}  // namespace modalkin
