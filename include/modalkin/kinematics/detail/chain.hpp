#pragma once
// The bodies of the chain's kinematics (kinematics/*.hpp declare them): the pose, the recursive
// derivatives behind the Jacobian and the pose derivatives, the position Jacobian and the backbone,
// for a chain (Arm) and a workspace that fits it. No checks beyond the inputs' sizes and finiteness
// (the public functions are the interface); nothing allocates.

#include <array>

#include "modalkin/core/configuration.hpp"
#include "modalkin/core/section_elements.hpp"
#include "modalkin/core/status.hpp"
#include "modalkin/core/validation.hpp"
#include "modalkin/core/xi.hpp"
#include "modalkin/core/detail/frame_product.hpp"
#include "modalkin/kinematics/workspace.hpp"

namespace modalkin::detail {

// Per-section or per-joint scratch of a runtime-sized arm sized to it (nothing for a compile-time one).
template <class A, class Container>
void size_scratch(Container& c, int count) {
  if constexpr (A::kSections == Eigen::Dynamic) c.resize(static_cast<std::size_t>(count));
}

template <class A>
bool valid_joints(const A& arm, const typename A::Joints& q) noexcept {
  return q.size() == arm.num_joints() && q.allFinite();
}

template <class A>
typename A::SectionJoints joints_of(const typename A::Joints& q, int k) noexcept {
  return q.template segment<A::kDof>(A::kDof * k);
}

template <class A>
Configuration<typename A::Scalar> configuration_of(const A& arm, const typename A::Joints& q, int k) noexcept {
  return A::Kind::configuration(arm.configuration_map(k), joints_of<A>(q, k));
}

// A singularity-free model that still produces a non-finite result has overflowed.
template <class A>
bool finite_result(const Frame<typename A::Scalar>& T) noexcept {
  return !A::Model::singularity_free || T.allFinite();
}

// Section k's transform from its elements (or a derivative of it from their partials), times its
// joint offset when that applies here.
template <class A, class Elements>
LocalTransform<typename A::Scalar> section_transform(const A& arm, int k, const Elements& e,
                                                     bool with_offset) noexcept {
  LocalTransform<typename A::Scalar> L = LocalTransform<typename A::Scalar>::from_elements(e);
  if (with_offset) arm.prepared_offset(k).right_multiply(L);
  return L;
}

// T <- T_B T; nothing for an arm without a base mount.
template <class A>
void apply_base(const A& arm, Frame<typename A::Scalar>& T) noexcept {
  if (arm.has_base()) T = (arm.base().matrix() * T).eval();
}

template <class A>
Status chain_pose(const A& arm, const typename A::Joints& q, const typename A::Scalar& xi, JointFrame frame,
                  typename A::Transform& out) noexcept {
  using Scalar = typename A::Scalar;
  XiLocation<Scalar> at;
  if (!valid_joints(arm, q) || !locate_xi(xi, arm.num_sections(), at)) return Status::invalid_input;
  // Every section first, then their product: the sections are independent, and evaluating them in
  // one pass lets the CPU overlap their polynomial chains instead of waiting on each product.
  // (A runtime section count interleaves them: it must not allocate the elements.)
  Frame<Scalar> T = Frame<Scalar>::Identity();
  if constexpr (A::kSections == Eigen::Dynamic) {
    ElementVector<Scalar> e;
    for (int k = 0; k <= at.section; ++k) {
      A::Model::evaluate(configuration_of(arm, q, k), k < at.section ? Scalar(1) : at.local, e);
      right_multiply(T, section_transform(arm, k, e, offset_applies(k, at, frame)));
    }
  } else {
    std::array<ElementVector<Scalar>, A::kSections> e;
    for (int k = 0; k < at.section; ++k) A::Model::evaluate(configuration_of(arm, q, k), Scalar(1), e[k]);
    A::Model::evaluate(configuration_of(arm, q, at.section), at.local, e[at.section]);
    for (int k = 0; k <= at.section; ++k) {
      right_multiply(T, section_transform(arm, k, e[k], offset_applies(k, at, frame)));  // eq. (11), (13)
    }
  }
  apply_base(arm, T);
  if (!finite_result<A>(T)) return Status::invalid_input;
  out.matrix() = T;
  return Status::ok;
}

// Recursive, reusing the section functions and their partials (section 4.5). Eq. (18) and (21)
// simplify with R_i R_i^T = I, which the exact model satisfies but a truncated MSF only to its
// truncation error, so the recursion is kept in the form before that step (eq. 20 and
// Theta_i,q = Theta_(i-1),q R_i): the derivatives are exact for whichever model the arm uses.
// Out holds dPsi/dq_j in rows LinearRow..LinearRow+2; finish(j, dT/dq_j, T) fills the rest of
// column j (the Jacobian's angular velocity, or vec(dTheta_j)).
template <int LinearRow, class A, class Out, class FinishColumn>
Status chain_derivatives(const A& arm, typename A::template PerJoint<Frame<typename A::Scalar>>& dT,
                         const typename A::Joints& q, const typename A::Scalar& xi, JointFrame frame, Out& out,
                         typename A::Transform* pose, FinishColumn&& finish) noexcept {
  using Scalar = typename A::Scalar;
  constexpr int kDof = A::kDof;
  XiLocation<Scalar> at;
  if (!valid_joints(arm, q) || !locate_xi(xi, arm.num_sections(), at)) return Status::invalid_input;
  if constexpr (A::kJoints == Eigen::Dynamic) {
    if (out.cols() != arm.num_joints()) out.resize(Out::RowsAtCompileTime, arm.num_joints());  // a runtime count only
  }
  out.setZero();
  Frame<Scalar> T = Frame<Scalar>::Identity();
  ElementVector<Scalar> e;
  ElementPartials<Scalar, kDof> de;
  for (int k = 0; k <= at.section; ++k) {
    const typename A::SectionJoints qk = joints_of<A>(q, k);
    A::Model::evaluate(A::Kind::configuration(arm.configuration_map(k), qk), k < at.section ? Scalar(1) : at.local, e,
                       A::Kind::configuration_jacobian(arm.configuration_map(k), qk), de);
    const bool offset_here = offset_applies(k, at, frame);
    const LocalTransform<Scalar> L = section_transform(arm, k, e, offset_here);
    for (int j = 0; j < kDof * k; ++j) right_multiply(dT[j], L);  // earlier joints: carried through
    for (int m = 0; m < kDof; ++m) {                              // this section's joints: d(T L)/dq = T dL
      times_derivative(T, section_transform(arm, k, de.col(m), offset_here), dT[kDof * k + m]);
    }
    right_multiply(T, L);  // eq. (11), (13)
  }
  const int active = kDof * (at.section + 1);
  if (arm.has_base()) {  // everything into the world frame: d(T_B T)/dq = T_B dT/dq
    for (int j = 0; j < active; ++j) dT[j] = (arm.base().matrix() * dT[j]).eval();
    apply_base(arm, T);
  }
  for (int j = 0; j < active; ++j) {
    out.template block<3, 1>(LinearRow, j) = dT[j].template block<3, 1>(0, 3);
    finish(j, dT[j], T);
  }
  if (!finite_result<A>(T) || (A::Model::singularity_free && !out.allFinite())) {
    out.setZero();
    return Status::invalid_input;
  }
  if (pose != nullptr) pose->matrix() = T;
  return Status::ok;
}

// The Jacobian's angular rows from dT/dq_j and T (core/detail/frame_product.hpp).
template <class Scalar, class Jacobian>
void angular_column(Jacobian& J, int j, const Frame<Scalar>& D, const Frame<Scalar>& Theta) noexcept {
  const auto w = angular_velocity([&](int a, int c) -> const Scalar& { return D(a, c); },
                                  [&](int a, int c) -> const Scalar& { return Theta(a, c); });
  J(3, j) = w.x;
  J(4, j) = w.y;
  J(5, j) = w.z;
}

// One pass out (the sections, their partials and the prefixes) and one back (the tip seen from each
// section's end): dPsi/dq_j = Theta_(k-1) (dR_k s_k + dp_k), no rotation derivative carried.
template <class A>
Status chain_position_jacobian(const A& arm, typename A::template PerSection<LocalTransform<typename A::Scalar>>& L,
                               typename A::template PerJoint<LocalTransform<typename A::Scalar>>& dL,
                               typename A::template PerSection<Frame<typename A::Scalar>>& before,
                               const typename A::Joints& q, const typename A::Scalar& xi, JointFrame frame,
                               typename A::PositionJacobian& Jp, typename A::Transform* pose) noexcept {
  using Scalar = typename A::Scalar;
  constexpr int kDof = A::kDof;
  XiLocation<Scalar> at;
  if (!valid_joints(arm, q) || !locate_xi(xi, arm.num_sections(), at)) return Status::invalid_input;
  if constexpr (A::kJoints == Eigen::Dynamic) {
    if (Jp.cols() != arm.num_joints()) Jp.resize(3, arm.num_joints());  // a runtime count only
  }
  Jp.setZero();
  Frame<Scalar> T = Frame<Scalar>::Identity();
  ElementVector<Scalar> e;
  ElementPartials<Scalar, kDof> de;
  for (int k = 0; k <= at.section; ++k) {
    const typename A::SectionJoints qk = joints_of<A>(q, k);
    A::Model::evaluate(A::Kind::configuration(arm.configuration_map(k), qk), k < at.section ? Scalar(1) : at.local, e,
                       A::Kind::configuration_jacobian(arm.configuration_map(k), qk), de);
    const bool offset_here = offset_applies(k, at, frame);
    L[k] = section_transform(arm, k, e, offset_here);
    for (int m = 0; m < kDof; ++m) dL[kDof * k + m] = section_transform(arm, k, de.col(m), offset_here);
    before[k] = T;
    right_multiply(T, L[k]);
  }
  if (arm.has_base()) {
    for (int k = 0; k <= at.section; ++k) apply_base(arm, before[k]);
    apply_base(arm, T);
  }
  Vector3<Scalar> s = Vector3<Scalar>::Zero();  // back: the tip in the frame after section k
  for (int k = at.section; k >= 0; --k) {
    const Matrix3<Scalar> R = before[k].template topLeftCorner<3, 3>();
    for (int m = 0; m < kDof; ++m) {
      const LocalTransform<Scalar>& d = dL[kDof * k + m];
      Vector3<Scalar> v;
      for (int i = 0; i < 3; ++i) v[i] = d.r[i] * s[0] + d.r[3 + i] * s[1] + d.r[6 + i] * s[2] + d.p[i];
      Jp.col(kDof * k + m) = R.lazyProduct(v);
    }
    Vector3<Scalar> carried;
    for (int i = 0; i < 3; ++i) carried[i] = L[k].r[i] * s[0] + L[k].r[3 + i] * s[1] + L[k].r[6 + i] * s[2] + L[k].p[i];
    s = carried;
  }
  if (!finite_result<A>(T) || (A::Model::singularity_free && !Jp.allFinite())) {
    Jp.setZero();
    return Status::invalid_input;
  }
  if (pose != nullptr) pose->matrix() = T;
  return Status::ok;
}

template <class A>
Status chain_backbone(const A& arm, const typename A::Joints& q, typename A::Transform* frames, int count) noexcept {
  using Scalar = typename A::Scalar;
  if (!valid_joints(arm, q) || frames == nullptr || count < 2) return Status::invalid_input;
  Frame<Scalar> T = Frame<Scalar>::Identity();
  ElementVector<Scalar> e;
  int whole = 0;  // sections folded into T so far
  for (int m = 0; m < count; ++m) {
    const Scalar xi = Scalar(arm.num_sections()) * Scalar(m) / Scalar(count - 1);
    XiLocation<Scalar> at{0, Scalar(0)};
    locate_xi(xi, arm.num_sections(), at);  // always in range here
    for (; whole < at.section; ++whole) {
      A::Model::evaluate(configuration_of(arm, q, whole), Scalar(1), e);
      right_multiply(T, section_transform(arm, whole, e, true));
    }
    A::Model::evaluate(configuration_of(arm, q, at.section), at.local, e);
    Frame<Scalar> point = T;
    right_multiply(point, section_transform(arm, at.section, e, at.local == Scalar(1)));
    apply_base(arm, point);
    if (!finite_result<A>(point)) return Status::invalid_input;  // frames before m are written
    frames[m].matrix() = point;
  }
  return Status::ok;
}

}  // namespace modalkin::detail
