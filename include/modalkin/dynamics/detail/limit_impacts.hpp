#pragma once
// Rigid limits in a step (docs/dynamics.md, "Rigid limits"): a step that would leave a section's
// feasible set is split where its chord leaves it, the impact resolved there (detail/impact_law.hpp),
// and the step goes on from there with the rest of its time.

#include "modalkin/dynamics/detail/impact_law.hpp"
#include "modalkin/dynamics/integrators/step_status.hpp"

namespace modalkin::detail {

// The fraction s of the chord from q0 (inside) to q1 (outside) at which it leaves a rigid set, to 1e-10
// by bisection (the sets are convex: the chord is inside up to s, outside after). Scratch: ws.normal.
template <class A>
typename A::Scalar exit_fraction(const ArmDynamics<A>& dyn, DynamicsWorkspace<A>& ws, const typename A::Joints& q0,
                                 const typename A::Joints& q1) noexcept {
  using Scalar = typename A::Scalar;
  Scalar inside(0), outside(1);
  while (outside - inside > Scalar(1e-10)) {
    const Scalar s = Scalar(0.5) * (inside + outside);
    ws.normal = q0 + s * (q1 - q0);
    (outside_rigid_sets(dyn, ws.normal) ? outside : inside) = s;
  }
  return outside;
}

// The speed out of the rigid sets that q_out is outside of, along the way out of each, of v.
template <class A>
typename A::Scalar outward_speed(const ArmDynamics<A>& dyn, const typename A::Joints& q_out,
                                 const typename A::Joints& v) noexcept {
  using Scalar = typename A::Scalar;
  constexpr int kDof = A::kDof;
  Scalar speed(0);
  for (int k = 0; k < dyn.num_sections(); ++k) {
    if (!dyn.physics(k).has_rigid_limits() || !section_beyond(dyn, k, q_out, Scalar(kRigidSlack))) continue;
    const typename A::SectionJoints out =
        beyond_feasible_set(dyn, k, typename A::SectionJoints(q_out.template segment<kDof>(kDof * k)));
    speed += out.dot(v.template segment<kDof>(kDof * k)) / out.norm();
  }
  return speed;
}

// How many impacts one step locates before it takes the rest of the step in one piece (and resolves
// what it then ends beyond at its end), and the smallest piece it splits off: a crossing within 1e-9
// of a step from its start is an impact there if the state moves into the set at least half as fast
// as at the step's end, and a resting contact otherwise (held against the limit by a force), resolved
// at the step's end.
inline constexpr int kMaxImpactsPerStep = 16;
inline constexpr double kSmallestImpactPiece = 1e-9;

// One step of `integrate(q, v, h)` with the rigid limits held: the pieces up to each crossing, their
// impacts, and the rest. A state that starts outside a rigid set is first put on it (with its impact),
// and the step then says beyond_limits if it was beyond the section's tolerance.
template <class A, class Integrate>
StepStatus step_with_rigid_limits(const ArmDynamics<A>& dyn, DynamicsWorkspace<A>& ws, typename A::Joints& q,
                                  typename A::Joints& v, const typename A::Scalar& dt, Integrate&& integrate) noexcept {
  using Scalar = typename A::Scalar;
  bool started_beyond = false;
  ws.event_q = q;
  ws.event_v = v;
  if (outside_rigid_sets(dyn, ws.event_q)) {
    started_beyond = beyond_tolerance(dyn, ws.event_q);
    resolve_impacts(dyn, ws, ws.event_q, ws.event_v);
  }
  Scalar remaining = dt;
  for (int impact = 0; remaining > Scalar(0); ++impact) {
    ws.event_end_q = ws.event_q;
    ws.event_end_v = ws.event_v;
    StepStatus s = integrate(ws.event_end_q, ws.event_end_v, remaining);
    if (s != StepStatus::ok) return s;
    if (!outside_rigid_sets(dyn, ws.event_end_q)) {
      ws.event_q = ws.event_end_q;
      ws.event_v = ws.event_end_v;
      break;
    }
    const Scalar fraction = exit_fraction(dyn, ws, ws.event_q, ws.event_end_q), piece = remaining * fraction;
    const bool last = impact + 1 == kMaxImpactsPerStep;
    bool resting = false;
    if (!last && piece > Scalar(kSmallestImpactPiece) * dt && piece < remaining) {
      ws.event_end_q = ws.event_q;
      ws.event_end_v = ws.event_v;
      s = integrate(ws.event_end_q, ws.event_end_v, piece);
      if (s != StepStatus::ok) return s;
      remaining -= piece;
    } else if (!last && piece < remaining &&
               outward_speed(dyn, ws.event_end_q, ws.event_v) >
                   Scalar(0.5) * outward_speed(dyn, ws.event_end_q, ws.event_end_v)) {
      // At the contact already (a piece ended just short of it) and moving into it: the impact here.
      ws.event_end_q = ws.event_q + fraction * (ws.event_end_q - ws.event_q);
      ws.event_end_v = ws.event_v;
    } else {  // held against the limit, slower than the step's own acceleration moves it (or the last)
      resting = !last;
      remaining = Scalar(0);
    }
    // The piece may end just short of the set (its path is not the chord): the next piece goes on.
    if (outside_rigid_sets(dyn, ws.event_end_q)) resolve_impacts(dyn, ws, ws.event_end_q, ws.event_end_v, resting);
    ws.event_q = ws.event_end_q;
    ws.event_v = ws.event_end_v;
  }
  if (!ws.event_q.allFinite() || !ws.event_v.allFinite()) return StepStatus::diverged;
  q = ws.event_q;
  v = ws.event_v;
  return started_beyond ? StepStatus::beyond_limits : StepStatus::ok;
}

}  // namespace modalkin::detail
