#pragma once
// The report of a shape fit at the chain's joints ws.q: the covariance from the whitened normal matrix
// (its pseudo-inverse over the directions the markers determine, infinite along the others), the
// sections' configurations with their standard deviations, the residuals and the status.

#include <cmath>
#include <limits>

#include "modalkin/arm/arm_traits.hpp"
#include "modalkin/core/detail/symmetric_eigen.hpp"
#include "modalkin/sensing/detail/marker_residuals.hpp"
#include "modalkin/sensing/shape_estimate.hpp"

namespace modalkin::detail {

template <class A, class Work>
SensingStatus report_shape(const A& arm, Work& ws, const Observations<typename A::Scalar>& obs,
                           const SensingOptions<typename A::Scalar>& options, int iterations, bool converged,
                           bool ambiguous, ShapeEstimateOf<A>& out) noexcept {
  using Scalar = typename A::Scalar;
  using Kind = typename std::decay_t<decltype(chain_of(arm))>::Kind;
  constexpr int kDof = A::kDof;
  const auto& chain = chain_of(arm);
  const int n = chain.num_joints();
  const Scalar infinity = std::numeric_limits<Scalar>::infinity();
  const ResidualSummary<Scalar> summary = accumulate_residuals(chain, ws, ws.q, obs, options, &ws.normal, &ws.gradient);
  if (summary.status != Status::ok) return out.status = SensingStatus::invalid_input;
  if (out.q.size() != n) {  // the first call with this estimate sizes it
    out.q.resize(n);
    out.joint_sigma.resize(n);
    out.covariance.resize(n, n);
  }
  out.sections.resize(static_cast<std::size_t>(chain.num_sections()));

  // The pseudo-inverse of the normal matrix over its determined directions, in ws.damped.
  ws.trial_normal = ws.normal;
  symmetric_eigen(ws.trial_normal, ws.eigenvalues, ws.eigenvectors);
  const auto& values = ws.eigenvalues;
  const auto& vectors = ws.eigenvectors;
  const Scalar cutoff = Scalar(1e-10) * std::max(values.maxCoeff(), Scalar(1e-300));
  ws.damped.setZero();
  ws.unobserved.setConstant(false);
  out.rank = 0;
  for (int i = 0; i < n; ++i) {
    if (values[i] > cutoff) {
      ++out.rank;
      for (int c = 0; c < n; ++c) ws.damped.col(c) += vectors.col(i) * (vectors(c, i) / values[i]);
    } else {
      for (int j = 0; j < n; ++j) ws.unobserved[j] = ws.unobserved[j] || std::abs(vectors(j, i)) > Scalar(1e-6);
    }
  }

  // The sections' configurations and their spread, in the chain's joints.
  for (int k = 0; k < chain.num_sections(); ++k) {
    const auto& map = chain.configuration_map(k);
    const auto qk = ws.q.template segment<kDof>(kDof * k).eval();
    const Configuration<Scalar> c = Kind::configuration(map, qk);
    const auto D = Kind::configuration_jacobian(map, qk);
    const auto block = ws.damped.template block<kDof, kDof>(kDof * k, kDof * k).eval();
    const auto spread = [&](const Eigen::Matrix<Scalar, 1, kDof>& row) {
      for (int m = 0; m < kDof; ++m) {
        if (ws.unobserved[kDof * k + m] && row[m] != Scalar(0)) return infinity;
      }
      return Scalar(std::sqrt(std::max(Scalar(0), Scalar((row * block * row.transpose()).value()))));
    };
    SectionReading<Scalar>& r = out.sections[static_cast<std::size_t>(k)];
    r.b << c.bx, c.by;
    r.s = c.arc_length();
    r.b_sigma << spread(D.row(0)), spread(D.row(1));
    r.s_sigma = spread(D.row(2) + D.row(3));
  }

  // q and its covariance in the arm's own joints (a routed arm's motors, mu = M q).
  if constexpr (kMapsJoints<A>) {
    out.q.noalias() = arm.motor_map() * ws.q;
    ws.trial_normal.noalias() = ws.damped * arm.motor_map().transpose();
    out.covariance.noalias() = arm.motor_map() * ws.trial_normal;
    for (int j = 0; j < n; ++j) {  // a motor moving an unobserved section joint is unobserved
      bool unseen = false;
      for (int m = 0; m < n; ++m) unseen = unseen || (ws.unobserved[m] && arm.chain_joint_map()(m, j) != Scalar(0));
      ws.trial[j] = unseen ? Scalar(1) : Scalar(0);
    }
  } else {
    out.q = ws.q;
    out.covariance = ws.damped;
    for (int j = 0; j < n; ++j) ws.trial[j] = ws.unobserved[j] ? Scalar(1) : Scalar(0);
  }
  for (int j = 0; j < n; ++j) {
    if (ws.trial[j] != Scalar(0)) {
      out.covariance.row(j).setConstant(infinity);
      out.covariance.col(j).setConstant(infinity);
    }
  }
  for (int j = 0; j < n; ++j) out.joint_sigma[j] = std::sqrt(out.covariance(j, j));

  const int redundancy = obs.residual_count() - out.rank;
  out.residual_rms = std::sqrt(summary.cost / Scalar(std::max(1, redundancy)));
  out.max_position_error = summary.max_position_error;
  out.max_rotation_error = summary.max_rotation_error;
  out.iterations = iterations;
  if (out.rank < n) return out.status = SensingStatus::unobservable;
  if (!converged) return out.status = SensingStatus::not_converged;
  if (ambiguous) return out.status = SensingStatus::ambiguous;
  if (out.residual_rms > options.max_residual) return out.status = SensingStatus::poor_fit;
  return out.status = SensingStatus::ok;
}

}  // namespace modalkin::detail
