#pragma once
// One fixed time step of the equations of motion (docs/dynamics.md, "Integration"), one integrator a
// file in integrators/:
//
//   Integrator::implicit_midpoint     second order, symmetric, no numerical damping (a linear mode
//       keeps its energy at any omega dt), implicit in every force: Newton's method on the midpoint's
//       equations of motion. For simulations whose energy matters.
//   Integrator::semi_implicit_euler   the default: first order, the stiff forces implicit to first
//       order, one factorisation a step; stable for any stiffness and damps every mode by
//       exp(-omega^2 dt t).
//   Integrator::rk4                   classical Runge-Kutta, fourth order, explicit: accurate where the
//       step resolves the fastest mode (stable for omega dt < 2.83), for accuracy studies.
//
// Sections with rigid limits (SectionPhysics::with_rigid_limits) stop at their feasible sets: the step
// is split at each impact (detail/limit_impacts.hpp). try_step is noexcept and allocation-free given a
// DynamicsWorkspace. On failure the state is left as it was and the status says why.

#include <cstdint>

#include "modalkin/dynamics/detail/limit_impacts.hpp"
#include "modalkin/dynamics/equations_of_motion.hpp"
#include "modalkin/dynamics/integrators/implicit_midpoint.hpp"
#include "modalkin/dynamics/integrators/rk4.hpp"
#include "modalkin/dynamics/integrators/semi_implicit_euler.hpp"
#include "modalkin/dynamics/integrators/step_status.hpp"

namespace modalkin {

enum class Integrator : std::uint8_t { semi_implicit_euler, rk4, implicit_midpoint };

constexpr const char* to_string(Integrator i) {
  switch (i) {
    case Integrator::semi_implicit_euler: return "semi_implicit_euler";
    case Integrator::rk4: return "rk4";
    case Integrator::implicit_midpoint: return "implicit_midpoint";
  }
  return "?";
}

// Advances (q, v) by dt under the generalised force tau (held over the step).
template <class A>
StepStatus try_step(const ArmDynamics<A>& dyn, DynamicsWorkspace<A>& ws, typename A::Joints& q, typename A::Joints& v,
                    const typename A::Joints& tau, const typename A::Scalar& dt,
                    Integrator integrator = Integrator::semi_implicit_euler) noexcept {
  if (!ws.fits(dyn) || !detail::valid_joint_vector(dyn, q) || !detail::valid_joint_vector(dyn, v) ||
      !detail::valid_joint_vector(dyn, tau) || !(dt > typename A::Scalar(0)) || !detail::is_finite(dt)) {
    return StepStatus::invalid_input;
  }
  auto integrate = [&](typename A::Joints& qs, typename A::Joints& vs, const typename A::Scalar& h) noexcept {
    switch (integrator) {
      case Integrator::semi_implicit_euler: return detail::semi_implicit_euler_step(dyn, ws, qs, vs, tau, h);
      case Integrator::rk4: return detail::rk4_step(dyn, ws, qs, vs, tau, h);
      case Integrator::implicit_midpoint: return detail::implicit_midpoint_step(dyn, ws, qs, vs, tau, h);
    }
    return StepStatus::invalid_input;
  };
  const StepStatus s = detail::has_rigid_limits(dyn) ? detail::step_with_rigid_limits(dyn, ws, q, v, dt, integrate)
                                                     : integrate(q, v, dt);
  if (s != StepStatus::ok) return s;
  return detail::beyond_tolerance(dyn, q) ? StepStatus::beyond_limits : StepStatus::ok;
}

}  // namespace modalkin
