#pragma once
// The recursion of docs/dynamics.md, "Recursion over sections": the sections' tips and base frames
// out, the slices' forces and moments section by section, the composite force back; and the mass
// matrix's columns from the moments. Inputs are checked by the callers (dynamics/*.hpp).

#include <algorithm>
#include <array>

#include <Eigen/Core>

#include "modalkin/dynamics/detail/section_nodes.hpp"
#include "modalkin/dynamics/dynamics_workspace.hpp"

namespace modalkin::detail {

template <class Scalar>
Scalar frobenius(const Eigen::Matrix<Scalar, 4, 4>& X, const Eigen::Matrix<Scalar, 4, 4>& Y) noexcept {
  return X.cwiseProduct(Y).sum();
}

// Out, base to tip: E_k and its derivatives, B_k, B_dot_k and A_k = B_ddot_k - Gamma (docs/dynamics.md).
// v == nullptr: at rest (velocities zero); a == nullptr: no accelerations.
template <class A>
void forward_frames(const ArmDynamics<A>& dyn, DynamicsWorkspace<A>& ws, const typename A::Joints& q,
                    const typename A::Joints* v, const typename A::Joints* a, bool gravity) noexcept {
  using Scalar = typename A::Scalar;
  using Matrix4 = Eigen::Matrix<Scalar, 4, 4>;
  constexpr int kDof = A::kDof;
  const int n = dyn.num_sections();
  SectionNode<Scalar, kDof> tip;
  tip.H_dot.setZero();  // unread without v, but GCC 12 cannot see that (-Wmaybe-uninitialized)
  tip.H_ddot.setZero();
  Matrix4 B = dyn.arm().base().matrix(), B_dot = Matrix4::Zero(), A_k = Matrix4::Zero();
  if (gravity) A_k.template topRightCorner<3, 1>() = -dyn.gravity();
  for (int k = 0; k < n; ++k) {
    const typename A::SectionJoints qk = q.template segment<kDof>(kDof * k);
    typename A::SectionJoints vk;
    if (v != nullptr) vk = v->template segment<kDof>(kDof * k);
    SectionMotion<A> motion;
    section_motion(dyn, k, qk, v != nullptr ? &vk : nullptr, motion);
    section_tip(motion, tip);
    const Matrix4& O = dyn.offset_matrix(k);
    ws.E[k].noalias() = tip.H * O;
    for (int m = 0; m < kDof; ++m) ws.dE[k][m].noalias() = tip.dH[m] * O;
    if (v != nullptr) {
      ws.E_dot[k].noalias() = tip.H_dot * O;
      ws.E_ddot[k].noalias() = tip.H_ddot * O;
    } else {
      ws.E_dot[k].setZero();
      ws.E_ddot[k].setZero();
    }
    if (a != nullptr) {
      for (int m = 0; m < kDof; ++m) ws.E_ddot[k] += ws.dE[k][m] * (*a)[kDof * k + m];
    }
    ws.B[k] = B;
    ws.B_dot[k] = B_dot;
    ws.B_acc[k] = A_k;
    if (k + 1 < n) {
      const Matrix4 next_acc = A_k * ws.E[k] + Scalar(2) * B_dot * ws.E_dot[k] + B * ws.E_ddot[k];
      B_dot = (B_dot * ws.E[k] + B * ws.E_dot[k]).eval();
      B = (B * ws.E[k]).eval();
      A_k = next_acc;
    }
  }
}

// X J for a point's weight-scaled pseudo-inertia J (diagonal as a vector, or a full 4 x 4).
template <class Scalar, class Inertia>
Eigen::Matrix<Scalar, 4, 4> times_inertia(const Eigen::Matrix<Scalar, 4, 4>& X, const Inertia& J) noexcept {
  if constexpr (Inertia::ColsAtCompileTime == 1) {
    return X * J.asDiagonal();
  } else {
    return X * J;
  }
}

// One point of section k (a slice or its tip body): its force into force_sum and Q (the section's own
// joints), and, when mass is asked, the moments S0, N0 and the section's own block of M.
template <class A, class Inertia>
void add_point(const DynamicsWorkspace<A>& ws, int k, const SectionNode<typename A::Scalar, A::kDof>& node,
               const typename A::SectionJoints* ak, const Inertia& J, bool force, bool mass,
               Eigen::Matrix<typename A::Scalar, 4, 4>& force_sum, Eigen::Matrix<typename A::Scalar, A::kDof, 1>& Q,
               Eigen::Matrix<typename A::Scalar, 4, 4>& S0,
               std::array<Eigen::Matrix<typename A::Scalar, 4, 4>, A::kDof>& N0,
               Eigen::Matrix<typename A::Scalar, A::kDof, A::kDof>& own) noexcept {
  using Scalar = typename A::Scalar;
  using Matrix4 = Eigen::Matrix<Scalar, 4, 4>;
  constexpr int kDof = A::kDof;
  std::array<Matrix4, kDof> V;  // the world derivatives B dH_m, when the mass needs them anyway
  if (mass) {
    for (int m = 0; m < kDof; ++m) V[m].noalias() = ws.B[k] * node.dH[m];
  }
  if (force) {
    Matrix4 H_ddot = node.H_ddot;
    if (ak != nullptr) {
      for (int m = 0; m < kDof; ++m) H_ddot += node.dH[m] * (*ak)[m];
    }
    const Matrix4 acceleration = ws.B_acc[k] * node.H + Scalar(2) * ws.B_dot[k] * node.H_dot + ws.B[k] * H_ddot;
    const Matrix4 phi = times_inertia<Scalar>(acceleration, J);
    force_sum.noalias() += phi * node.H.transpose();
    if (mass) {  // <dH_m, B^T phi> = <B dH_m, phi>
      for (int m = 0; m < kDof; ++m) Q[m] += frobenius(V[m], phi);
    } else {
      const Matrix4 Y = ws.B[k].transpose() * phi;
      for (int m = 0; m < kDof; ++m) Q[m] += frobenius(node.dH[m], Y);
    }
  }
  if (mass) {
    const Matrix4 HJ = times_inertia<Scalar>(node.H, J);
    S0.noalias() += HJ * node.H.transpose();
    for (int m = 0; m < kDof; ++m) N0[m].noalias() += node.dH[m] * HJ.transpose();
    for (int m = 0; m < kDof; ++m) {
      const Matrix4 VJ = times_inertia<Scalar>(V[m], J);
      for (int l = 0; l <= m; ++l) own(l, m) += frobenius(V[l], VJ);
    }
  }
}

template <class A>
void section_pass(const ArmDynamics<A>& dyn, DynamicsWorkspace<A>& ws, int k, const typename A::Joints& q,
                  const typename A::Joints* v, const typename A::Joints* a, bool force, bool mass,
                  Eigen::Matrix<typename A::Scalar, A::kDof, 1>& Q) noexcept {
  using Scalar = typename A::Scalar;
  constexpr int kDof = A::kDof;
  const typename A::SectionJoints qk = q.template segment<kDof>(kDof * k);
  typename A::SectionJoints vk, ak;
  if (v != nullptr) vk = v->template segment<kDof>(kDof * k);
  if (a != nullptr) ak = a->template segment<kDof>(kDof * k);
  const typename A::SectionJoints* ak_ptr = a != nullptr ? &ak : nullptr;
  ws.force[k].setZero();
  ws.S0[k].setZero();
  for (auto& N : ws.N0[k]) N.setZero();
  ws.own[k].setZero();
  Q.setZero();
  SectionMotion<A> motion;
  section_motion(dyn, k, qk, v != nullptr ? &vk : nullptr, motion);
  std::array<SectionNode<Scalar, kDof>, kNodeBlock<A>> block;
  for (int first = 0; first < dyn.num_nodes(); first += kNodeBlock<A>) {
    const int count = std::min(kNodeBlock<A>, dyn.num_nodes() - first);
    section_nodes(dyn, motion, first, count, block.data());
    for (int l = 0; l < count; ++l) {
      add_point(ws, k, block[l], ak_ptr, (dyn.weight(first + l) * dyn.slice_pseudo_inertia(k)).eval(), force, mass,
                ws.force[k], Q, ws.S0[k], ws.N0[k], ws.own[k]);
    }
  }
  SectionNode<Scalar, kDof>& node = block[0];
  if (dyn.has_tip_body(k)) {  // a point at the tip frame E_k, its derivatives those of E_k
    node.H = ws.E[k];
    node.H_dot = ws.E_dot[k];
    node.H_ddot = ws.E_ddot[k];  // its accelerations are in already
    for (int m = 0; m < kDof; ++m) node.dH[m] = ws.dE[k][m];
    add_point(ws, k, node, static_cast<const typename A::SectionJoints*>(nullptr), dyn.tip_pseudo_inertia(k), force,
              mass, ws.force[k], Q, ws.S0[k], ws.N0[k], ws.own[k]);
  }
  for (int m = 0; m < kDof; ++m) {
    for (int l = 0; l < m; ++l) ws.own[k](m, l) = ws.own[k](l, m);
  }
}

// Back, tip to base: the composite force P, and Q += <B_k dE_m, P_(k+1)> for every joint.
template <class A, class Forces>
void backward_forces(const ArmDynamics<A>& dyn, DynamicsWorkspace<A>& ws, Forces& Q) noexcept {
  using Matrix4 = Eigen::Matrix<typename A::Scalar, 4, 4>;
  constexpr int kDof = A::kDof;
  Matrix4 P = Matrix4::Zero();
  for (int k = dyn.num_sections() - 1; k >= 0; --k) {
    const Matrix4 Y = ws.B[k].transpose() * P;
    for (int m = 0; m < kDof; ++m) Q[kDof * k + m] += frobenius(ws.dE[k][m], Y);
    P = (ws.force[k] + P * ws.E[k].transpose()).eval();
  }
}

// M from the moments: column (b, m) is one pass back over the sections before b (CRBA's shape).
template <class A>
void assemble_mass_matrix(const ArmDynamics<A>& dyn, DynamicsWorkspace<A>& ws) noexcept {
  using Scalar = typename A::Scalar;
  using Matrix4 = Eigen::Matrix<Scalar, 4, 4>;
  constexpr int kDof = A::kDof;
  const int n = dyn.num_sections();
  Matrix4 beyond = Matrix4::Zero();  // C_(k+1): everything beyond section k, in section k+1's base frame
  for (int b = n - 1; b >= 0; --b) {
    ws.C[b] = beyond;
    beyond = (ws.S0[b] + ws.E[b] * beyond * ws.E[b].transpose()).eval();
  }
  for (int b = 0; b < n; ++b) {
    const Matrix4 W = ws.B[b].transpose() * ws.B[b];
    for (int m = 0; m < kDof; ++m) {
      const int col = kDof * b + m;
      const Matrix4 X = ws.dE[b][m] * ws.C[b];
      for (int l = 0; l <= m; ++l) {
        ws.M(kDof * b + l, col) = ws.own[b](l, m) + frobenius((W * ws.dE[b][l]).eval(), X);
      }
      Matrix4 P = ws.B[b] * (ws.N0[b][m] + X * ws.E[b].transpose());
      for (int j = b - 1; j >= 0; --j) {
        const Matrix4 Y = ws.B[j].transpose() * P;
        for (int l = 0; l < kDof; ++l) ws.M(kDof * j + l, col) = frobenius(ws.dE[j][l], Y);
        P = (P * ws.E[j].transpose()).eval();
      }
    }
  }
  for (int c = 0; c < ws.M.cols(); ++c) {
    for (int r = c + 1; r < ws.M.rows(); ++r) ws.M(r, c) = ws.M(c, r);
  }
}

}  // namespace modalkin::detail
