#pragma once
// The points of a section as the dynamics sees them (docs/dynamics.md): at each node its 4 x 4
// transform H in the section's base frame, dH/dq_m for the section's joints, and, given the joint
// velocities, H_dot and the velocity part of H_ddot (sum over m, n of d2H/dq_m dq_n v_m v_n), both
// exact: the model's first derivatives evaluated in dual numbers along v (core/dual.hpp) carry their
// own time derivatives. What the nodes share (the configuration and its derivatives) is computed once
// per section; a polynomial model evaluates a block of nodes at once on SIMD lanes (core/lanes.hpp).

#include <algorithm>
#include <array>
#include <type_traits>

#include <Eigen/Core>

#include "modalkin/core/configuration.hpp"
#include "modalkin/core/dual.hpp"
#include "modalkin/core/lanes.hpp"
#include "modalkin/core/section_elements.hpp"
#include "modalkin/dynamics/arm_dynamics.hpp"
#include "modalkin/generated/msf.hpp"

namespace modalkin::detail {

template <class Scalar, int Dof>
struct SectionNode {
  using Matrix4 = Eigen::Matrix<Scalar, 4, 4>;
  Matrix4 H, H_dot, H_ddot;  // H_ddot: the velocity part only
  std::array<Matrix4, Dof> dH;
};

// The 4 x 4 matrix of nine elements (or of their derivatives, last = 0), via get(i).
template <class Scalar, class Get>
Eigen::Matrix<Scalar, 4, 4> frame_of_elements(Get&& get, const Scalar& last) noexcept {
  Eigen::Matrix<Scalar, 4, 4> T;
  T(0, 0) = get(kR11), T(0, 1) = get(kR12), T(0, 2) = get(kR13), T(0, 3) = get(kPx);
  T(1, 0) = get(kR12), T(1, 1) = get(kR22), T(1, 2) = get(kR23), T(1, 3) = get(kPy);
  T(2, 0) = -get(kR13), T(2, 1) = -get(kR23), T(2, 2) = get(kR33), T(2, 3) = get(kPz);
  T(3, 0) = T(3, 1) = T(3, 2) = Scalar(0);
  T(3, 3) = last;
  return T;
}

// Section k's configuration and dconfiguration/dq, and along v the same in dual numbers: the part
// every node of the section shares.
template <class A>
struct SectionMotion {
  using Scalar = typename A::Scalar;
  using D = Dual<Scalar>;
  Configuration<Scalar> c;
  ConfigurationJacobian<Scalar, A::kDof> dc;
  bool moving = false;  // v given: the dual parts below are set
  Configuration<D> c_dual;
  ConfigurationJacobian<D, 1> along;  // d(configuration)/dq v, in duals along v
};

template <class A>
void section_motion(const ArmDynamics<A>& dynamics, int k, const typename A::SectionJoints& qk,
                    const typename A::SectionJoints* vk, SectionMotion<A>& out) noexcept {
  using Kind = typename A::Kind;
  using D = Dual<typename A::Scalar>;
  constexpr int kDof = A::kDof;
  const auto& map = dynamics.arm().configuration_map(k);
  out.c = Kind::configuration(map, qk);
  out.dc = Kind::configuration_jacobian(map, qk);
  out.moving = vk != nullptr;
  if (!out.moving) return;
  Eigen::Matrix<D, kDof, 1> q;
  for (int m = 0; m < kDof; ++m) q[m] = D(qk[m], (*vk)[m]);
  const auto& dual_map = dynamics.dual_map(k);
  const ConfigurationJacobian<D, kDof> dc = Kind::configuration_jacobian(dual_map, q);
  out.c_dual = Kind::configuration(dual_map, q);
  out.along.setZero();
  for (int m = 0; m < kDof; ++m) out.along += dc.col(m) * D((*vk)[m]);
}

// How many nodes section_nodes takes at once: a SIMD register of them for a polynomial model in
// double, one otherwise (an autodiff or dual scalar, or a model with sines and square roots).
template <class A>
inline constexpr bool kNodesOnLanes = bool(A::Model::evaluates_on_lanes) && std::is_same_v<typename A::Scalar, double>;
template <class A>
inline constexpr int kNodeBlock = kNodesOnLanes<A> ? simd::kDefaultLanes : 1;

template <class L, int Cols>
struct LaneColumns {  // the same dc in every lane, for the generated MSFs
  L d[4][Cols];
  static constexpr int cols() noexcept { return Cols; }
  const L& operator()(int c, int m) const noexcept { return d[c][m]; }
};
template <class L, int Cols>
struct LanePartials {
  L d[9][Cols];
  L& operator()(int i, int m) noexcept { return d[i][m]; }
};

// The points at xi_at(0 .. count - 1) (count <= W, W = 1 or kNodeBlock<A>) of the section whose
// motion is s.
template <int W, class A, class XiAt>
void section_points(const SectionMotion<A>& s, const XiAt& xi_at, int count,
                    SectionNode<typename A::Scalar, A::kDof>* nodes) noexcept {
  using Scalar = typename A::Scalar;
  using Model = typename A::Model;
  using D = Dual<Scalar>;
  constexpr int kDof = A::kDof;
  const Scalar one(1), zero(0);
  if constexpr (W == 1) {
    (void)count;
    const Scalar xi = xi_at(0);
    ElementVector<Scalar> e;
    ElementPartials<Scalar, kDof> de;
    Model::evaluate(s.c, xi, e, s.dc, de);
    SectionNode<Scalar, kDof>& node = nodes[0];
    node.H = frame_of_elements<Scalar>([&](int i) { return e[i]; }, one);
    for (int m = 0; m < kDof; ++m) node.dH[m] = frame_of_elements<Scalar>([&](int i) { return de(i, m); }, zero);
    if (!s.moving) return;
    // One column of partials along v in dual numbers: its value is H_dot, its derivative H_ddot's
    // velocity part (a third of the work of all three columns in duals).
    ElementVector<D> e_dual;
    ElementPartials<D, 1> de_dual;
    Model::evaluate(s.c_dual, D(xi), e_dual, s.along, de_dual);
    node.H_dot = frame_of_elements<Scalar>([&](int i) { return de_dual(i, 0).v; }, zero);
    node.H_ddot = frame_of_elements<Scalar>([&](int i) { return de_dual(i, 0).d; }, zero);
  } else {  // the same arithmetic, one node per lane (the last one repeated in spare lanes)
    using L = simd::Lanes<Scalar, W>;
    L xi;
    for (int l = 0; l < W; ++l) xi.set(l, xi_at(std::min(l, count - 1)));
    LaneColumns<L, kDof> dc;
    for (int c = 0; c < 4; ++c) {
      for (int m = 0; m < kDof; ++m) dc.d[c][m] = L(s.dc(c, m));
    }
    L e[9];
    LanePartials<L, kDof> de;
    generated::Msf<Model::order>::evaluate(xi, L(s.c.bx), L(s.c.by), L(s.c.s_rest), L(s.c.s_extension), e, dc, de);
    for (int l = 0; l < count; ++l) {
      nodes[l].H = frame_of_elements<Scalar>([&](int i) { return e[i][l]; }, one);
      for (int m = 0; m < kDof; ++m) {
        nodes[l].dH[m] = frame_of_elements<Scalar>([&](int i) { return de.d[i][m][l]; }, zero);
      }
    }
    if (!s.moving) return;
    using DL = Dual<L>;
    const auto lanes_of = [](const D& x) { return DL(L(x.v), L(x.d)); };
    LaneColumns<DL, 1> along;
    for (int c = 0; c < 4; ++c) along.d[c][0] = lanes_of(s.along(c, 0));
    DL e_dual[9];
    LanePartials<DL, 1> de_dual;
    generated::Msf<Model::order>::evaluate(DL(xi), lanes_of(s.c_dual.bx), lanes_of(s.c_dual.by),
                                           lanes_of(s.c_dual.s_rest), lanes_of(s.c_dual.s_extension), e_dual, along,
                                           de_dual);
    for (int l = 0; l < count; ++l) {
      nodes[l].H_dot = frame_of_elements<Scalar>([&](int i) { return de_dual.d[i][0].v[l]; }, zero);
      nodes[l].H_ddot = frame_of_elements<Scalar>([&](int i) { return de_dual.d[i][0].d[l]; }, zero);
    }
  }
}

// Quadrature nodes first .. first + count - 1 of the section, count <= kNodeBlock<A>.
template <class A>
void section_nodes(const ArmDynamics<A>& dynamics, const SectionMotion<A>& s, int first, int count,
                   SectionNode<typename A::Scalar, A::kDof>* nodes) noexcept {
  section_points<kNodeBlock<A>>(
      s, [&](int l) { return dynamics.node(first + l); }, count, nodes);
}

// The section's tip, xi = 1.
template <class A>
void section_tip(const SectionMotion<A>& s, SectionNode<typename A::Scalar, A::kDof>& tip) noexcept {
  section_points<1>(
      s, [](int) { return typename A::Scalar(1); }, 1, &tip);
}

}  // namespace modalkin::detail
