#pragma once
// DynamicsWorkspace<A>: the scratch of the dynamics (Pinocchio's Data), sized once for an arm. Given
// one, every dynamics function allocates nothing, for a runtime section count too. For one thread at
// a time, and for arms of its arm's size.

#include <array>
#include <type_traits>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include "modalkin/dynamics/arm_dynamics.hpp"

namespace modalkin {

template <class A>
class DynamicsWorkspace {
 public:
  using Scalar = typename A::Scalar;
  static constexpr int kDof = A::kDof;
  static constexpr int kJoints = A::kJoints;
  using Matrix4 = Eigen::Matrix<Scalar, 4, 4>;
  using PerJointMatrix4 = std::array<Matrix4, kDof>;
  template <class T>
  using PerSection = typename A::template PerSection<T>;
  using MassMatrix = Eigen::Matrix<Scalar, kJoints, kJoints>;
  using Joints = typename A::Joints;

  DynamicsWorkspace() = default;  // for a compile-time section count
  explicit DynamicsWorkspace(const ArmDynamics<A>& dynamics) { resize(dynamics.num_sections()); }

  bool fits(const ArmDynamics<A>& dynamics) const noexcept {
    return static_cast<int>(E.size()) >= dynamics.num_sections() && M.rows() == dynamics.num_joints();
  }

  // Per section k: its tip transform E_k = H_k(1) O_k, dE/dq_k,m, E_dot and E_ddot's velocity part.
  PerSection<Matrix4> E, E_dot, E_ddot;
  PerSection<PerJointMatrix4> dE;
  // Its base frame B_k and time derivatives (B_ddot with gravity: A_k = B_ddot - Gamma).
  PerSection<Matrix4> B, B_dot, B_acc;
  // Moments over its slices: S0 (pseudo-inertia in its base frame), N0_m, the force summed over
  // its slices times H^T, the composite pseudo-inertia C_k and the composite force P_k.
  PerSection<Matrix4> S0, force, C, P;
  PerSection<PerJointMatrix4> N0;
  PerSection<Eigen::Matrix<Scalar, kDof, kDof>> own;  // the section's own block of M from its slices
  MassMatrix M, K, D, S;  // mass, elastic stiffness, damping; S the semi-implicit step's matrix
  Eigen::LLT<MassMatrix> cholesky;
  Eigen::LDLT<MassMatrix> implicit;
  // The static energy's Hessian's eigenvalues (statics' stability), for a real scalar: Eigen's solver
  // has no dual-number or AutoDiff form, and the derivatives' workspaces need none.
  struct NoEigenvalues {};
  std::conditional_t<std::is_floating_point_v<Scalar>, Eigen::SelfAdjointEigenSolver<MassMatrix>, NoEigenvalues>
      curvatures;
  Joints h, rhs, q1, v1, a1, q2, v2;  // bias forces and the integrators' stages
  Joints k1q, k1v, k2q, k2v, k3q, k3v;
  Joints event_q, event_v, event_end_q, event_end_v, normal, impulse;  // a step's limit impacts

  void resize(int sections) {
    const int joints = kDof * sections;
    if constexpr (A::kSections == Eigen::Dynamic) {
      for (auto* v : {&E, &E_dot, &E_ddot, &B, &B_dot, &B_acc, &S0, &force, &C, &P}) {
        v->resize(static_cast<std::size_t>(sections));
      }
      dE.resize(static_cast<std::size_t>(sections));
      N0.resize(static_cast<std::size_t>(sections));
      own.resize(static_cast<std::size_t>(sections));
    }
    for (auto* m : {&M, &K, &D, &S}) m->setZero(joints, joints);
    // Factorising the identity sizes the decompositions' storage (and leaves them in a valid state:
    // a decomposition made with a size alone holds an uninitialised status).
    S.setIdentity(joints, joints);
    cholesky.compute(S);
    implicit.compute(S);
    if constexpr (std::is_floating_point_v<Scalar>) curvatures.compute(S, Eigen::EigenvaluesOnly);
    for (auto* v : {&h, &rhs, &q1, &v1, &a1, &q2, &v2, &k1q, &k1v, &k2q, &k2v, &k3q, &k3v, &event_q, &event_v,
                    &event_end_q, &event_end_v, &normal, &impulse})
      v->setZero(joints);
  }
};

}  // namespace modalkin
