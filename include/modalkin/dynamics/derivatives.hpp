#pragma once
// Exact derivatives of the equations of motion (docs/dynamics.md, "Derivatives"), for MPC and implicit
// integration:
//
//   try_inverse_dynamics_derivatives(dyn, dws, q, v, a, dtau_dq, dtau_dv)     (dtau/da is M)
//   try_forward_dynamics_derivatives(dyn, dws, q, v, tau, a, da_dq, da_dv, da_dtau)
//
// The partials of inverse dynamics are the recursion itself run in dual numbers, one joint direction
// per pass (O(n N), so O(N^2) for all of them); forward dynamics follows by differentiating
// ID(q, v, FD(q, v, tau)) = tau: da/dx = -M^-1 dID/dx at a = FD, and da/dtau = M^-1, from the one
// Cholesky factor. A DerivativeWorkspace holds the dynamics in dual numbers, built once from the arm
// it is for: given one, these allocate nothing.

#include <utility>

#include <Eigen/Core>

#include "modalkin/core/dual.hpp"
#include "modalkin/core/status.hpp"
#include "modalkin/dynamics/dynamics_workspace.hpp"
#include "modalkin/dynamics/equations_of_motion.hpp"

namespace modalkin {

template <class A>
class DerivativeWorkspace {
 public:
  using Scalar = typename A::Scalar;
  using D = Dual<Scalar>;
  using DualArm = decltype(std::declval<const A&>().template cast<D>());
  using Matrix = typename DynamicsWorkspace<A>::MassMatrix;
  using Joints = typename A::Joints;

  // For dyn alone: the functions below return invalid_input for any other ArmDynamics (a copy included).
  explicit DerivativeWorkspace(const ArmDynamics<A>& dyn)
      : source_(&dyn), dual_(dyn.template cast<D>()), dual_ws_(dual_), ws_(dyn) {
    for (auto* x : {&q_, &v_, &a_, &tau_}) x->resize(dyn.num_joints());
    acceleration_.setZero(dyn.num_joints());
  }

  bool is_for(const ArmDynamics<A>& dyn) const noexcept { return &dyn == source_; }
  // The forward dynamics' scratch: after try_forward_dynamics_derivatives, its cholesky holds M's factor.
  DynamicsWorkspace<A>& workspace() noexcept { return ws_; }

  // dID/dq and dID/dv at (q, v, a), inputs checked by the caller: per joint j, one pass of the
  // recursion in dual numbers along e_j for each.
  void partials(const Joints& q, const Joints& v, const Joints& a, Matrix& dq, Matrix& dv) noexcept {
    const int n = static_cast<int>(q.size());
    for (int i = 0; i < n; ++i) {
      q_[i] = D(q[i]);
      v_[i] = D(v[i]);
      a_[i] = D(a[i]);
    }
    for (int j = 0; j < n; ++j) {
      q_[j].d = Scalar(1);
      detail::inertial_forces(dual_, dual_ws_, q_, v_, &a_, false, tau_);
      q_[j].d = Scalar(0);
      for (int i = 0; i < n; ++i) dq(i, j) = tau_[i].d;
      v_[j].d = Scalar(1);
      detail::inertial_forces(dual_, dual_ws_, q_, v_, &a_, false, tau_);
      v_[j].d = Scalar(0);
      for (int i = 0; i < n; ++i) dv(i, j) = tau_[i].d;
    }
  }
  Joints& acceleration() noexcept { return acceleration_; }

 private:
  const ArmDynamics<A>* source_;
  ArmDynamics<DualArm> dual_;
  DynamicsWorkspace<DualArm> dual_ws_;
  DynamicsWorkspace<A> ws_;
  typename DualArm::Joints q_, v_, a_, tau_;
  Joints acceleration_;
};

namespace detail {
template <class A, class M>
bool fits_square(const ArmDynamics<A>& dyn, const M& m) noexcept {
  return m.rows() == dyn.num_joints() && m.cols() == dyn.num_joints();
}
}  // namespace detail

// dtau/dq and dtau/dv of tau = ID(q, v, a); outputs untouched unless Status::ok. The outputs must be
// n x n already (n = dyn.num_joints()).
template <class A>
Status try_inverse_dynamics_derivatives(const ArmDynamics<A>& dyn, DerivativeWorkspace<A>& dws,
                                        const typename A::Joints& q, const typename A::Joints& v,
                                        const typename A::Joints& a, typename DerivativeWorkspace<A>::Matrix& dtau_dq,
                                        typename DerivativeWorkspace<A>::Matrix& dtau_dv) noexcept {
  DynamicsWorkspace<A>& ws = dws.workspace();
  if (!dws.is_for(dyn) || !detail::valid_joint_vector(dyn, q) || !detail::valid_joint_vector(dyn, v) ||
      !detail::valid_joint_vector(dyn, a) || !detail::fits_square(dyn, dtau_dq) || !detail::fits_square(dyn, dtau_dv)) {
    return Status::invalid_input;
  }
  dws.partials(q, v, a, ws.K, ws.S);  // K and S as scratch: no step is using them here
  if (!ws.K.allFinite() || !ws.S.allFinite()) return Status::invalid_input;
  dtau_dq = ws.K;
  dtau_dv = ws.S;
  return Status::ok;
}

// a = FD(q, v, tau) and its partials da/dq, da/dv, da/dtau (= M^-1); outputs untouched unless
// Status::ok. The matrices must be n x n already.
template <class A>
Status try_forward_dynamics_derivatives(const ArmDynamics<A>& dyn, DerivativeWorkspace<A>& dws,
                                        const typename A::Joints& q, const typename A::Joints& v,
                                        const typename A::Joints& tau, typename A::Joints& a,
                                        typename DerivativeWorkspace<A>::Matrix& da_dq,
                                        typename DerivativeWorkspace<A>::Matrix& da_dv,
                                        typename DerivativeWorkspace<A>::Matrix& da_dtau) noexcept {
  DynamicsWorkspace<A>& ws = dws.workspace();
  if (!dws.is_for(dyn) || !detail::fits_square(dyn, da_dq) || !detail::fits_square(dyn, da_dv) ||
      !detail::fits_square(dyn, da_dtau)) {
    return Status::invalid_input;
  }
  const Status s = try_forward_dynamics(dyn, ws, q, v, tau, dws.acceleration());
  if (s != Status::ok) return s;
  dws.partials(q, v, dws.acceleration(), ws.K, ws.S);
  ws.K = -ws.K;
  ws.S = -ws.S;
  ws.cholesky.solveInPlace(ws.K);
  ws.cholesky.solveInPlace(ws.S);
  ws.D.setIdentity();
  ws.cholesky.solveInPlace(ws.D);
  if (!ws.K.allFinite() || !ws.S.allFinite() || !ws.D.allFinite()) return Status::invalid_input;
  a = dws.acceleration();
  da_dq = ws.K;
  da_dv = ws.S;
  da_dtau = ws.D;
  return Status::ok;
}

template <class A>
struct ForwardDynamicsDerivatives {
  typename A::Joints acceleration;
  typename DerivativeWorkspace<A>::Matrix da_dq, da_dv, da_dtau;
};

// The same, allocating and throwing std::invalid_argument.
template <class A>
ForwardDynamicsDerivatives<A> forward_dynamics_derivatives(const ArmDynamics<A>& dyn, const typename A::Joints& q,
                                                           const typename A::Joints& v, const typename A::Joints& tau) {
  DerivativeWorkspace<A> dws(dyn);
  const int n = dyn.num_joints();
  ForwardDynamicsDerivatives<A> d{typename A::Joints(n), {}, {}, {}};
  for (auto* m : {&d.da_dq, &d.da_dv, &d.da_dtau}) m->setZero(n, n);
  detail::require_dynamics_ok<A>(
      try_forward_dynamics_derivatives(dyn, dws, q, v, tau, d.acceleration, d.da_dq, d.da_dv, d.da_dtau),
      "forward_dynamics_derivatives");
  return d;
}

}  // namespace modalkin
