#pragma once
// Shape sensing: the joints q of any arm that explain a tracker's observations (sensing/observations.hpp)
// best, by Levenberg-Marquardt on the residuals whitened by the tracker's noise, the arm's own model
// and Jacobians throughout (docs/sensing.md). So the base mount and the earlier sections are taken into
// account, a kind of fixed length is read with its length held, and any marker layout (tracked frames,
// rings of points, points along the backbone) is one problem.
//
// The fit starts from each section's closed-form reading (detail/first_reading.hpp) and, in a time
// series, from the previous estimate too: two readings that fit equally well and differ beyond the
// noise are reported `ambiguous` with the one nearest the previous returned, so that a bend through
// 180 degrees and on follows by continuity and a wrong branch is never silent. The estimate carries the
// covariance of q from the stated noise and the fit's whitened RMS residual, checked against
// options.max_residual.
//
// try_estimate_shape is the hot path: noexcept; given a SensingWorkspace and an estimate reused from
// the last call it allocates nothing. estimate_shape throws std::invalid_argument for invalid input.

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "modalkin/arm/arm_traits.hpp"
#include "modalkin/sensing/detail/first_reading.hpp"
#include "modalkin/sensing/detail/marker_residuals.hpp"
#include "modalkin/sensing/detail/shape_report.hpp"
#include "modalkin/sensing/observations.hpp"
#include "modalkin/sensing/sensing_workspace.hpp"
#include "modalkin/sensing/shape_estimate.hpp"

namespace modalkin {

namespace detail {

template <class Scalar>
struct FitOutcome {
  Scalar cost = std::numeric_limits<Scalar>::infinity();
  int iterations = 0;
  bool converged = false;
};

// Levenberg-Marquardt from ws.q (Marquardt's scaling: the joints' units drop out); ws.q ends at the best.
template <class C, class Work>
FitOutcome<typename C::Scalar> levenberg_marquardt(const C& chain, Work& ws,
                                                   const Observations<typename C::Scalar>& obs,
                                                   const SensingOptions<typename C::Scalar>& options) noexcept {
  using Scalar = typename C::Scalar;
  FitOutcome<Scalar> out;
  ResidualSummary<Scalar> at = accumulate_residuals(chain, ws, ws.q, obs, options, &ws.normal, &ws.gradient);
  if (at.status != Status::ok) return out;
  out.cost = at.cost;
  Scalar damping(1e-3);
  while (out.iterations < options.max_iterations) {
    ++out.iterations;
    ws.damped = ws.normal;
    const Scalar floor = Scalar(1e-12) * (Scalar(1) + ws.normal.diagonal().maxCoeff());
    ws.damped.diagonal().array() += damping * ws.normal.diagonal().array() + floor;
    ws.solver.compute(ws.damped);
    ws.step = ws.solver.solve(ws.gradient);
    ws.trial = ws.q - ws.step;
    const ResidualSummary<Scalar> next =
        accumulate_residuals(chain, ws, ws.trial, obs, options, &ws.trial_normal, &ws.trial_gradient);
    if (next.status == Status::ok && next.cost < out.cost) {
      const Scalar gain = out.cost - next.cost;
      ws.q.swap(ws.trial);
      ws.normal.swap(ws.trial_normal);
      ws.gradient.swap(ws.trial_gradient);
      out.cost = next.cost;
      damping = std::max(damping / Scalar(10), Scalar(1e-12));
      if (gain <= Scalar(1e-12) * out.cost + Scalar(1e-20)) return out.converged = true, out;
    } else {
      damping *= Scalar(10);
      if (damping > Scalar(1e12)) return out.converged = true, out;  // no step lowers the cost: at its minimum
    }
  }
  return out;
}

// Finite, and every frame rigid to 1e-2: a rotation, not a scaled or sheared matrix (a truncated
// MSF's own pose, which a test may pass as a measurement, is rigid to 1.4e-3 over the prototype's limits).
template <class Scalar>
bool rigid_frame(const Eigen::Transform<Scalar, 3, Eigen::Isometry>& T) noexcept {
  if (!T.matrix().allFinite()) return false;
  const Eigen::Matrix<Scalar, 3, 3> R = T.linear();
  return (R.transpose() * R - Eigen::Matrix<Scalar, 3, 3>::Identity()).cwiseAbs().maxCoeff() < Scalar(1e-2) &&
      R.determinant() > Scalar(0);
}

template <class Scalar>
bool valid_observations(const Observations<Scalar>& obs, int sections) noexcept {
  const auto on_arm = [sections](const Scalar& xi) { return xi >= Scalar(0) && xi <= Scalar(sections); };
  if (obs.size() == 0 || !rigid_frame(obs.world_from_tracker)) return false;
  for (const auto& o : obs.frames) {
    if (!on_arm(o.xi) || !rigid_frame(o.measured) || !rigid_frame(o.offset)) return false;
  }
  for (const auto& o : obs.points) {
    if (!on_arm(o.xi) || !o.measured.allFinite() || !o.offset.allFinite()) return false;
  }
  return true;
}

}  // namespace detail

// `previous`: the last estimate's q in a time series, or null. The status says how far to trust the
// result (SensingStatus); q is the best found unless it is invalid_input.
template <class A>
SensingStatus try_estimate_shape(const A& arm, SensingWorkspace<A>& ws, const Observations<typename A::Scalar>& obs,
                                 const typename A::Joints* previous, ShapeEstimateOf<A>& out,
                                 const SensingOptions<typename A::Scalar>& options = {}) noexcept {
  using Scalar = typename A::Scalar;
  const auto& chain = chain_of(arm);
  const auto fail = [&out] { return out.status = SensingStatus::invalid_input; };
  if (!ws.fits(arm) || !detail::valid_observations(obs, arm.num_sections())) return fail();
  if (!(options.position_sigma > Scalar(0)) || !(options.rotation_sigma > Scalar(0)) || options.max_iterations < 1) {
    return fail();
  }
  if (previous != nullptr && (previous->size() != arm.num_joints() || !previous->allFinite())) return fail();

  // From the closed-form reading, then from the previous estimate; the better fit is kept in ws.best.
  detail::first_reading(chain, obs, ws.q);
  detail::FitOutcome<Scalar> best = detail::levenberg_marquardt(chain, ws, obs, options);
  ws.best = ws.q;
  bool ambiguous = false;
  if (previous != nullptr) {
    if constexpr (kMapsJoints<A>) {
      arm.chain_joints(*previous, ws.q);
    } else {
      ws.q = *previous;
    }
    const detail::FitOutcome<Scalar> tracked = detail::levenberg_marquardt(chain, ws, obs, options);
    // Distinct readings (beyond three sigma apart) whose costs differ by less than a chi-square unit
    // are both what the markers say: continuity decides, and says so.
    ws.step = ws.q - ws.best;
    ws.trial.noalias() = ws.normal * ws.step;
    const Scalar separation = ws.step.dot(ws.trial);
    if (std::isfinite(tracked.cost) && separation > Scalar(9) && std::abs(tracked.cost - best.cost) < Scalar(1))
      ambiguous = true;
    if (tracked.cost <= best.cost || ambiguous) {
      best = tracked;
      ws.best = ws.q;
    }
  }
  if (!std::isfinite(best.cost)) return fail();
  ws.q = ws.best;
  return detail::report_shape(arm, ws, obs, options, best.iterations, best.converged, ambiguous, out);
}

template <class A>
ShapeEstimateOf<A> estimate_shape(const A& arm, const Observations<typename A::Scalar>& obs,
                                  const typename A::Joints* previous = nullptr,
                                  const SensingOptions<typename A::Scalar>& options = {}) {
  SensingWorkspace<A> ws(arm);
  ShapeEstimateOf<A> out;
  if (try_estimate_shape(arm, ws, obs, previous, out, options) == SensingStatus::invalid_input) {
    throw std::invalid_argument(
        "modalkin: estimate_shape: invalid input (no observations, one not finite, a frame not rigid, xi outside [0, " +
        std::to_string(arm.num_sections()) + "], a sigma <= 0, or previous of the wrong size)");
  }
  return out;
}

}  // namespace modalkin
