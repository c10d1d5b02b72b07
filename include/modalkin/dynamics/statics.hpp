#pragma once
// Statics (docs/dynamics.md, "Statics"): where the arm settles, and what holds it.
//
//   try_holding_forces(dyn, ws, q, tau)        inverse statics: the generalised force that holds q
//                                              against gravity and elasticity, tau = h(q, 0)
//   try_equilibrium(dyn, ws, tau, q, options)  forward statics: from q (the start), the q where
//                                              h(q, 0) = tau, the minimum of V(q) - tau . q nearest it,
//                                              by Newton with a line search on that energy
//   try_static_stability(dyn, ws, q, out)      whether an equilibrium under constant forces is stable:
//                                              the smallest eigenvalue of the Hessian of V at q
//
// The least tendon tensions >= 0 that give a tau are TendonDrive's (dynamics/tendon_drive.hpp).
//
// Newton's matrix is the elastic stiffness (exact, dual numbers) plus gravity's, by central
// differences of the gravity forces; the residual is exact, so the answer is too. The limit penalty
// is part of the energy: an equilibrium past a limit by more than its tolerance says beyond_limits.

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "modalkin/dynamics/energy.hpp"
#include "modalkin/dynamics/integrator.hpp"

namespace modalkin {

enum class StaticsStatus : std::uint8_t {
  converged,      // |h(q, 0) - tau| within the tolerance
  invalid_input,  // wrong sizes or non-finite inputs: q untouched
  not_converged,  // the iteration limit came first: q is the best found (lowest energy)
  beyond_limits,  // converged, past a joint limit by more than its tolerance
  unstable,       // converged to a saddle or a maximum of V - tau . q: the arm would not stay there
};

constexpr const char* to_string(StaticsStatus s) {
  switch (s) {
    case StaticsStatus::converged: return "converged";
    case StaticsStatus::invalid_input: return "invalid_input";
    case StaticsStatus::not_converged: return "not_converged";
    case StaticsStatus::beyond_limits: return "beyond_limits";
    case StaticsStatus::unstable: return "unstable";
  }
  return "?";
}

struct StaticsOptions {
  int max_iterations = 100;
  double tolerance = 1e-11;  // on max |h(q, 0) - tau|, relative to the largest gravity, elastic or applied force
};

struct StaticsReport {
  int iterations = 0;
  double residual = 0;            // max |h(q, 0) - tau| at the answer, in the joints' force units
  double smallest_curvature = 0;  // the smallest eigenvalue of the Hessian of V at the answer
};

// The curvature of the static energy V(q) - tau . q at q (tau constant: the Hessian of V, gravity and
// elasticity with the limit penalty). Negative somewhere: no force that is constant in q holds the arm
// at q against a small push (a tendon's tension is such a force: its pull is linear in q).
struct StaticStability {
  double smallest_curvature = 0;  // the Hessian's smallest eigenvalue, in force units per joint unit
  double largest_curvature = 0;   // its largest in magnitude: the scale of the rounding
  bool stable = false;            // no eigenvalue below -1e-7 of the largest
};

namespace detail {

// The Hessian of V at q into ws.K: central differences of the exact static forces, symmetrised
// (their error is about 1e-12 of the stiffness). ws.q2, k2q and k2v are its scratch.
template <class A>
bool static_hessian(const ArmDynamics<A>& dyn, DynamicsWorkspace<A>& ws, const typename A::Joints& q) noexcept {
  using Scalar = typename A::Scalar;
  for (int j = 0; j < dyn.num_joints(); ++j) {
    const Scalar step = Scalar(1e-6) * (dyn.upper_limits()[j] - dyn.lower_limits()[j]);
    ws.q2 = q;
    ws.q2[j] += step;
    if (try_holding_forces(dyn, ws, ws.q2, ws.k2q) != Status::ok) return false;
    ws.q2[j] -= Scalar(2) * step;
    if (try_holding_forces(dyn, ws, ws.q2, ws.k2v) != Status::ok) return false;
    ws.S.col(j) = (ws.k2q - ws.k2v) / (Scalar(2) * step);
  }
  ws.K = (ws.S + ws.S.transpose()) / Scalar(2);
  return true;
}

template <class A>
StaticStability stability_of_hessian(DynamicsWorkspace<A>& ws) noexcept {
  ws.curvatures.compute(ws.K, Eigen::EigenvaluesOnly);
  StaticStability out;
  if (ws.curvatures.info() != Eigen::Success) return out;
  const auto& eigenvalues = ws.curvatures.eigenvalues();  // ascending
  out.smallest_curvature = double(eigenvalues[0]);
  out.largest_curvature = double(eigenvalues.cwiseAbs().maxCoeff());
  out.stable = out.smallest_curvature >= -1e-7 * out.largest_curvature;
  return out;
}

}  // namespace detail

template <class A>
Status try_holding_forces(const ArmDynamics<A>& dyn, DynamicsWorkspace<A>& ws, const typename A::Joints& q,
                          typename A::Joints& tau) noexcept {
  if (!ws.fits(dyn)) return Status::invalid_input;
  ws.v2.setZero(dyn.num_joints());
  return try_bias_forces(dyn, ws, q, ws.v2, tau);
}

template <class A>
StaticsStatus try_equilibrium(const ArmDynamics<A>& dyn, DynamicsWorkspace<A>& ws, const typename A::Joints& tau,
                              typename A::Joints& q, const StaticsOptions& options = {},
                              StaticsReport* report = nullptr) noexcept {
  using Scalar = typename A::Scalar;
  using Joints = typename A::Joints;
  const int n = dyn.num_joints();
  if (!ws.fits(dyn) || !detail::valid_joint_vector(dyn, q) || !detail::valid_joint_vector(dyn, tau)) {
    return StaticsStatus::invalid_input;
  }
  // The objective V(q) - tau . q and its gradient h(q, 0) - tau; ws.k1q, k2*, k3*, q2, a1 are free here.
  auto residual = [&](const Joints& x, Joints& r) { return try_holding_forces(dyn, ws, x, r) == Status::ok; };
  auto energy = [&](const Joints& x, Scalar& e) {
    Energies<Scalar> parts;
    ws.v1.setZero(n);
    if (try_energies(dyn, ws, x, ws.v1, parts) != Status::ok) return false;
    e = parts.gravity + parts.elastic - tau.dot(x);
    return true;
  };
  Joints& r = ws.k1q;
  Scalar e = 0;
  if (!residual(q, r) || !energy(q, e)) return StaticsStatus::invalid_input;
  Joints& range = ws.a1;  // workspace storage: nothing allocates for a runtime section count
  range = dyn.upper_limits() - dyn.lower_limits();
  const Scalar scale =
      std::max({r.cwiseAbs().maxCoeff(), tau.cwiseAbs().maxCoeff(), (r - tau).cwiseAbs().maxCoeff(), Scalar(1e-300)});
  StaticsStatus status = StaticsStatus::not_converged;
  int iteration = 0;
  for (; iteration < options.max_iterations; ++iteration) {
    r -= tau;
    if (r.cwiseAbs().maxCoeff() <= Scalar(options.tolerance) * scale) {
      status = StaticsStatus::converged;
      break;
    }
    // Newton's matrix: the Hessian of the energy (gravity and elasticity).
    if (!detail::static_hessian(dyn, ws, q)) return StaticsStatus::invalid_input;
    ws.implicit.compute(ws.K);
    Scalar shift = 0;  // Levenberg: away from a minimum the Hessian may not be positive definite
    while (ws.implicit.info() != Eigen::Success || !ws.implicit.isPositive() ||
           (ws.implicit.vectorD().array() <= Scalar(0)).any()) {
      shift = shift == Scalar(0) ? Scalar(1e-8) * ws.K.diagonal().cwiseAbs().maxCoeff() : shift * Scalar(10);
      ws.S = ws.K;
      ws.S.diagonal().array() += shift;
      ws.implicit.compute(ws.S);
      if (!(shift < Scalar(1e300))) return StaticsStatus::not_converged;
    }
    ws.k3q = ws.implicit.solve(r);  // straight into its storage (a negated solve would evaluate a temporary)
    ws.k3q = -ws.k3q;
    // A trust region: no joint moves more than a quarter of its range in one step (a model may be
    // unbounded far outside its feasible set, and an energy there is no guide).
    const Scalar longest = ws.k3q.cwiseAbs().cwiseQuotient(range).maxCoeff();
    if (longest > Scalar(0.25)) ws.k3q *= Scalar(0.25) / longest;
    // Accept a step that lowers the energy enough (Armijo) or, near the answer, where the energy's
    // change is below its rounding, one that lowers the residual.
    Scalar alpha = 1, trial_energy = 0;
    const Scalar now = r.cwiseAbs().maxCoeff();
    bool accepted = false;
    for (int halving = 0; halving < 40; ++halving, alpha /= Scalar(2)) {
      ws.k3v = q + alpha * ws.k3q;
      if (!energy(ws.k3v, trial_energy)) continue;
      if (trial_energy <= e + Scalar(1e-4) * alpha * r.dot(ws.k3q)) {
        accepted = true;
        break;
      }
      if (residual(ws.k3v, ws.k2q) && (ws.k2q - tau).cwiseAbs().maxCoeff() < Scalar(0.5) * now &&
          trial_energy <= e + Scalar(1e-12) * std::abs(e)) {
        accepted = true;
        break;
      }
    }
    if (!accepted) {  // no descent left at rounding: the answer is as good as the energy resolves
      residual(q, r);
      r -= tau;
      status = r.cwiseAbs().maxCoeff() <= Scalar(1e3 * options.tolerance) * scale ? StaticsStatus::converged
                                                                                  : StaticsStatus::not_converged;
      break;
    }
    q = ws.k3v;
    e = trial_energy;
    if (!residual(q, r)) return StaticsStatus::invalid_input;
  }
  // A start at a saddle (the upright arm under gravity) has no descent to follow: say so.
  StaticStability stability;
  if (status == StaticsStatus::converged) {
    if (!detail::static_hessian(dyn, ws, q)) return StaticsStatus::invalid_input;
    stability = detail::stability_of_hessian(ws);
  }
  if (report != nullptr) {
    report->iterations = iteration;
    residual(q, r);
    report->residual = double((r - tau).cwiseAbs().maxCoeff());
    report->smallest_curvature = stability.smallest_curvature;
  }
  if (status == StaticsStatus::converged && detail::beyond_tolerance(dyn, q)) return StaticsStatus::beyond_limits;
  if (status == StaticsStatus::converged && !stability.stable) return StaticsStatus::unstable;
  return status;
}

// Inverse statics' other half: is q, held by the constant forces try_holding_forces gives, a minimum
// of the static energy (stable) or a saddle? Allocation-free, like the rest.
template <class A>
Status try_static_stability(const ArmDynamics<A>& dyn, DynamicsWorkspace<A>& ws, const typename A::Joints& q,
                            StaticStability& out) noexcept {
  if (!ws.fits(dyn) || !detail::valid_joint_vector(dyn, q)) return Status::invalid_input;
  if (!detail::static_hessian(dyn, ws, q)) return Status::invalid_input;
  out = detail::stability_of_hessian(ws);
  return Status::ok;
}

}  // namespace modalkin
