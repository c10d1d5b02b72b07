#pragma once
// The whitened residuals of a chain's joints q against a set of observations, accumulated straight
// into the normal equations (J^T J, J^T r) one observation at a time: no matrix grows with their
// count. A frame gives 6 rows (position / position_sigma, rotation error / rotation_sigma), a point 3.
//
// The rotation error of a frame is e = Log(R_measured^T R_model), in the measured body's axes. The
// model rotation moves as dR = [omega]x R with omega = J_angular dq, so that
// de = Jl^-1(e) R_measured^T J_angular dq, Jl the left Jacobian of SO(3): exact at any e, not only
// near the solution.

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "modalkin/core/detail/so3.hpp"
#include "modalkin/kinematics/jacobian.hpp"
#include "modalkin/sensing/observations.hpp"
#include "modalkin/sensing/shape_estimate.hpp"
#include "modalkin/sensing/sensing_workspace.hpp"

namespace modalkin::detail {

template <class Scalar>
struct ResidualSummary {
  Scalar cost = Scalar(0);                // sum of squared whitened residuals
  Scalar max_position_error = Scalar(0);  // m
  Scalar max_rotation_error = Scalar(0);  // rad
  Status status = Status::ok;
};

// Cost, normal matrix and gradient at the chain's joints q, for observations already checked on the
// arm. With `normal` null, the cost alone.
template <class C, class Work>
ResidualSummary<typename C::Scalar> accumulate_residuals(const C& chain, Work& ws, const typename C::Joints& q,
                                                         const Observations<typename C::Scalar>& obs,
                                                         const SensingOptions<typename C::Scalar>& options,
                                                         typename Work::Normal* normal,
                                                         typename Work::Joints* gradient) noexcept {
  using Scalar = typename C::Scalar;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  ResidualSummary<Scalar> out;
  if (normal != nullptr) {
    normal->setZero();
    gradient->setZero();
  }
  const Scalar wp = Scalar(1) / options.position_sigma, wr = Scalar(1) / options.rotation_sigma;
  typename C::Transform T;
  // A model point at `lever` from the frame's origin (world axes), `error` from its measurement (m).
  const auto add_position = [&](const Vector3& lever, const Vector3& error) {
    out.cost += (wp * error).squaredNorm();
    out.max_position_error = std::max(out.max_position_error, Scalar(error.norm()));
    if (normal == nullptr) return;
    const Matrix3 lever_cross = -wp * skew(lever);
    ws.rows.noalias() = lever_cross * ws.J.template bottomRows<3>();
    ws.rows += wp * ws.J.template topRows<3>();
    normal->noalias() += ws.rows.transpose() * ws.rows;
    gradient->noalias() += ws.rows.transpose() * (wp * error);
  };
  for (const auto& o : obs.frames) {
    const Status s = try_jacobian(chain, ws.kinematics, q, o.xi, ws.J, &T, JointFrame::before_offset);
    if (s != Status::ok) return {Scalar(0), Scalar(0), Scalar(0), s};
    const auto measured = obs.world_from_tracker * o.measured;
    const Vector3 lever = T.linear() * o.offset.translation();
    add_position(lever, T.translation() + lever - measured.translation());
    const Matrix3 Rm = measured.linear();
    const Vector3 e = rotation_log<Scalar>(Rm.transpose() * T.linear() * o.offset.linear());
    out.cost += (wr * e).squaredNorm();
    out.max_rotation_error = std::max(out.max_rotation_error, Scalar(e.norm()));
    if (normal == nullptr) continue;
    const Matrix3 rotation_rows = wr * inverse_left_jacobian(e) * Rm.transpose();
    ws.rows.noalias() = rotation_rows * ws.J.template bottomRows<3>();
    normal->noalias() += ws.rows.transpose() * ws.rows;
    gradient->noalias() += ws.rows.transpose() * (wr * e);
  }
  for (const auto& o : obs.points) {
    const Status s = try_jacobian(chain, ws.kinematics, q, o.xi, ws.J, &T, JointFrame::before_offset);
    if (s != Status::ok) return {Scalar(0), Scalar(0), Scalar(0), s};
    const Vector3 lever = T.linear() * o.offset;
    add_position(lever, T.translation() + lever - obs.world_from_tracker * o.measured);
  }
  if (!std::isfinite(out.cost)) out.status = Status::invalid_input;
  return out;
}

}  // namespace modalkin::detail
