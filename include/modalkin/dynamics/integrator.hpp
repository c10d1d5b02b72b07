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
// try_step is noexcept and allocation-free given a DynamicsWorkspace. On failure the state is left
// as it was and the status says why.

#include <cstdint>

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

namespace detail {
// Whether some joint is further from its section's feasible set (q_k - P(q_k), per joint) than the
// section's tolerance times the joint's range.
template <class A>
bool beyond_tolerance(const ArmDynamics<A>& dyn, const typename A::Joints& q) noexcept {
  for (int k = 0; k < dyn.num_sections(); ++k) {
    const typename A::SectionJoints beyond =
        beyond_feasible_set(dyn, k, typename A::SectionJoints(q.template segment<A::kDof>(A::kDof * k)));
    for (int m = 0; m < A::kDof; ++m) {
      const int j = A::kDof * k + m;
      const auto slack = dyn.physics(k).limit_tolerance * (dyn.upper_limits()[j] - dyn.lower_limits()[j]);
      if (beyond[m] > slack || beyond[m] < -slack) return true;
    }
  }
  return false;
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
  StepStatus s = StepStatus::invalid_input;
  switch (integrator) {
    case Integrator::semi_implicit_euler: s = detail::semi_implicit_euler_step(dyn, ws, q, v, tau, dt); break;
    case Integrator::rk4: s = detail::rk4_step(dyn, ws, q, v, tau, dt); break;
    case Integrator::implicit_midpoint: s = detail::implicit_midpoint_step(dyn, ws, q, v, tau, dt); break;
  }
  if (s != StepStatus::ok) return s;
  return detail::beyond_tolerance(dyn, q) ? StepStatus::beyond_limits : StepStatus::ok;
}

}  // namespace modalkin
