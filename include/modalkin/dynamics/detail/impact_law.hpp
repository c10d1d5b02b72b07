#pragma once
// The limits at a state (docs/dynamics.md, "Joint limits" and "Rigid limits"): how far it is beyond
// each section's feasible set, and, at a state just past a rigid set, the impact there: the section
// put on its set and the joint velocity given the impulses of Newton's impact law along the set's
// outward normals n_j in joint space,
//   v+ = v- - M^-1 N lambda,  lambda >= 0,  n_j . v+ <= -e (n_j . v-)  (complementary),
// which for one face reverses its normal speed by the restitution e, keeps the kinetic energy for
// e = 1 and takes (1 - e^2) (n . v-)^2 / (2 n^T M^-1 n) of it otherwise.

#include <algorithm>
#include <cmath>

#include "modalkin/dynamics/detail/potential.hpp"
#include "modalkin/dynamics/dynamics_workspace.hpp"
#include "modalkin/dynamics/equations_of_motion.hpp"

namespace modalkin::detail {

// Whether some joint is further from its section's feasible set (q_k - P(q_k), per joint) than
// `fraction` (the section's limit_tolerance when negative) times the joint's range.
template <class A>
bool section_beyond(const ArmDynamics<A>& dyn, int k, const typename A::Joints& q,
                    typename A::Scalar fraction) noexcept {
  const typename A::SectionJoints beyond =
      beyond_feasible_set(dyn, k, typename A::SectionJoints(q.template segment<A::kDof>(A::kDof * k)));
  if (fraction < typename A::Scalar(0)) fraction = dyn.physics(k).limit_tolerance;
  for (int m = 0; m < A::kDof; ++m) {
    const int j = A::kDof * k + m;
    const auto slack = fraction * (dyn.upper_limits()[j] - dyn.lower_limits()[j]);
    if (beyond[m] > slack || beyond[m] < -slack) return true;
  }
  return false;
}

template <class A>
bool beyond_tolerance(const ArmDynamics<A>& dyn, const typename A::Joints& q) noexcept {
  for (int k = 0; k < dyn.num_sections(); ++k) {
    if (section_beyond(dyn, k, q, typename A::Scalar(-1))) return true;
  }
  return false;
}

// Outside a rigid set: beyond it by more than rounding.
inline constexpr double kRigidSlack = 1e-12;

template <class A>
bool has_rigid_limits(const ArmDynamics<A>& dyn) noexcept {
  for (int k = 0; k < dyn.num_sections(); ++k) {
    if (dyn.physics(k).has_rigid_limits()) return true;
  }
  return false;
}

template <class A>
bool outside_rigid_sets(const ArmDynamics<A>& dyn, const typename A::Joints& q) noexcept {
  for (int k = 0; k < dyn.num_sections(); ++k) {
    if (dyn.physics(k).has_rigid_limits() && section_beyond(dyn, k, q, typename A::Scalar(kRigidSlack))) return true;
  }
  return false;
}

// At q just past where the step reached one or more rigid sets: each such section projected onto its
// set, and the impulses of its faces there. A face is a nonzero column of I - dP (dP the projection's
// Jacobian just outside the contact), turned outward: a box's clamped joints one each, a disk's
// radial direction. The impulses lambda_j >= 0 along M^-1 n_j make each face's speed n_j . v+ at most
// -e u_j, e times its approach speed u_j = n_j . v- back (0 for a face not approaching), and are 0 on
// faces that leave faster: the linear complementarity problem in the Delassus matrix
// G = N^T M^-1 N, solved exactly by its active set (for e = 1 and approaching faces the kinetic energy
// is kept: docs/dynamics.md). A resting
// contact's impulses are plastic (e = 0): a bounce of the speed one step's acceleration gives would
// make a joint held on its limit chatter there. Scratch: ws.K (the faces' normals, by column), ws.D
// (M^-1 N), ws.S and ws.implicit (G on the active set), ws.normal (the targets), ws.impulse (lambda),
// ws.a1 (the active set), ws.rhs.
template <class A>
void resolve_impacts(const ArmDynamics<A>& dyn, DynamicsWorkspace<A>& ws, typename A::Joints& q, typename A::Joints& v,
                     bool resting = false) noexcept {
  using Scalar = typename A::Scalar;
  constexpr int kDof = A::kDof;
  const int n = dyn.num_joints();
  ws.K.setZero();
  ws.normal.setZero();
  for (int k = 0; k < dyn.num_sections(); ++k) {
    if (!dyn.physics(k).has_rigid_limits() || !section_beyond(dyn, k, q, Scalar(kRigidSlack))) continue;
    typename A::SectionJoints qk = q.template segment<kDof>(kDof * k), projected = qk;
    A::Kind::project(dyn.arm().section(k), projected);
    // Just outside the contact, along the way out: by 1e-6 of the section's widest range, so that
    // dP there is the outside's, whatever the overshoot.
    const typename A::SectionJoints out = qk - projected;
    const Scalar widest = (dyn.upper_limits() - dyn.lower_limits()).template segment<kDof>(kDof * k).maxCoeff();
    typename A::SectionJoints near = projected + (Scalar(1e-6) * widest / out.norm()) * out;
    Eigen::Matrix<Scalar, kDof, kDof> dP;
    A::Kind::project(dyn.arm().section(k), near, &dP);
    const Eigen::Matrix<Scalar, kDof, kDof> faces = Eigen::Matrix<Scalar, kDof, kDof>::Identity() - dP;
    for (int m = 0; m < kDof; ++m) {
      const Scalar length = faces.col(m).norm();
      if (!(length > Scalar(1e-3))) continue;  // no face, or a disk's tangent at rounding
      const int j = kDof * k + m;
      const Scalar outward = faces.col(m).dot(out) < Scalar(0) ? Scalar(-1) : Scalar(1);  // a column's sign is either
      const typename A::SectionJoints normal = (outward / length) * faces.col(m);
      bool repeated = false;  // a disk's two columns are one face
      for (int l = 0; l < m; ++l) {
        repeated = repeated || ws.K.col(kDof * k + l).template segment<kDof>(kDof * k).dot(normal) > Scalar(1 - 1e-9);
      }
      if (repeated) continue;
      ws.K.col(j).template segment<kDof>(kDof * k) = normal;
      const Scalar approach = ws.K.col(j).dot(v);
      const Scalar e = resting ? Scalar(0) : dyn.physics(k).limit_restitution;
      ws.normal[j] = approach > Scalar(0) ? -e * approach : Scalar(0);
    }
    q.template segment<kDof>(kDof * k) = projected;
  }
  mass_matrix_into_workspace(dyn, ws, q);
  ws.cholesky.compute(ws.M);
  if (ws.cholesky.info() != Eigen::Success) return;
  ws.a1.setZero();  // the active set: 1 where a face's impulse is on
  for (int j = 0; j < n; ++j) {
    const bool face = ws.K.col(j).squaredNorm() > Scalar(0);
    ws.D.col(j) = ws.K.col(j);
    if (face) ws.cholesky.solveInPlace(ws.D.col(j));  // M^-1 n_j
    if (face && ws.K.col(j).dot(v) > ws.normal[j]) ws.a1[j] = Scalar(1);
  }
  ws.impulse.setZero();
  const Scalar tolerance = Scalar(1e-12) * (Scalar(1) + v.cwiseAbs().maxCoeff());
  for (int pivot = 0; pivot < 4 * n; ++pivot) {
    // lambda on the active set from G_AA lambda_A = N_A^T v- - target_A (the identity elsewhere).
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        ws.S(i, j) =
            ws.a1[i] != Scalar(0) && ws.a1[j] != Scalar(0) ? ws.K.col(i).dot(ws.D.col(j)) : Scalar(i == j ? 1 : 0);
      }
      ws.rhs[i] = ws.a1[i] != Scalar(0) ? ws.K.col(i).dot(v) - ws.normal[i] : Scalar(0);
    }
    ws.implicit.compute(ws.S);
    if (ws.implicit.info() != Eigen::Success) return;
    ws.implicit.solveInPlace(ws.rhs);
    // A negative impulse leaves the set (the most negative first); then a face the others' impulses
    // push out faster than its target joins it.
    int leaves = -1, joins = -1;
    Scalar most_negative(0), worst_excess = tolerance;
    for (int j = 0; j < n; ++j) {
      if (ws.a1[j] != Scalar(0) && ws.rhs[j] < most_negative) most_negative = ws.rhs[j], leaves = j;
    }
    if (leaves >= 0) {
      ws.a1[leaves] = Scalar(0);
      continue;
    }
    ws.impulse = ws.rhs;
    for (int j = 0; j < n; ++j) {
      if (ws.a1[j] != Scalar(0) || ws.K.col(j).squaredNorm() == Scalar(0)) continue;
      Scalar excess = ws.K.col(j).dot(v) - ws.normal[j];
      for (int i = 0; i < n; ++i) {
        if (ws.impulse[i] != Scalar(0)) excess -= ws.impulse[i] * ws.K.col(j).dot(ws.D.col(i));
      }
      if (excess > worst_excess) worst_excess = excess, joins = j;
    }
    if (joins < 0) break;
    ws.a1[joins] = Scalar(1);
  }
  for (int j = 0; j < n; ++j) {
    if (ws.impulse[j] != Scalar(0)) v -= ws.impulse[j] * ws.D.col(j);
  }
}

}  // namespace modalkin::detail
