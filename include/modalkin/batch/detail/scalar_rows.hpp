#pragma once
// The batch functions' scalar path (batch/detail/rows.hpp): the arm's own functions row by row, for
// the models that do not run on lanes and for the position solves; one workspace per call.

#include <cmath>
#include <cstddef>
#include <limits>

#include <Eigen/Core>

#include "modalkin/batch/array.hpp"
#include "modalkin/core/status.hpp"
#include "modalkin/core/xi.hpp"
#include "modalkin/ik/position.hpp"
#include "modalkin/kinematics/jacobian.hpp"
#include "modalkin/kinematics/pose.hpp"

namespace modalkin {

// One row of a batch solve: SolveResult without q (written to the caller's storage).
struct BatchSolution {
  SolveStatus status = SolveStatus::invalid_input;
  double position_error = INFINITY;
  double orientation_error = INFINITY;  // 0 for a position solve (not asked for), as SolveResult
  int iterations = 0;
  int restarts = 0;
  const char* detail = "";  // as SolveResult::detail

  template <class Joints>
  static BatchSolution of(const SolveResult<Joints, double>& r) noexcept {
    return {r.status, r.position_error, r.orientation_error, r.iterations, r.restarts, r.detail};
  }
};

namespace detail {

inline void fill_nan(const BatchArray<double>& out, std::size_t r, std::size_t count) noexcept {
  for (std::size_t k = 0; k < count; ++k) out(r, k) = std::numeric_limits<double>::quiet_NaN();
}

// The scalar path, row by row (models that do not run on lanes).
template <class Arm>
typename Arm::Joints row_joints(const Arm& arm, const BatchArray<const double>& Q, std::size_t r,
                                typename Arm::Joints& q) noexcept {
  for (int j = 0; j < arm.num_joints(); ++j) q[j] = Q(r, static_cast<std::size_t>(j));
  return q;
}

inline void write_transform(const Eigen::Matrix4d& T, const BatchArray<double>& out, std::size_t r) noexcept {
  for (int i = 0; i < 4; ++i)
    for (int c = 0; c < 4; ++c) out(r, static_cast<std::size_t>(4 * i + c)) = T(i, c);
}

template <class Arm>
std::size_t pose_rows_scalar(const Arm& arm, const BatchArray<const double>& Q, std::size_t begin, std::size_t end,
                             const BatchXi& xi, JointFrame frame, const BatchArray<double>& poses,
                             Status* status) noexcept {
  typename Arm::Joints q = arm.zero_joints();  // a runtime joint count: allocated once per call
  Workspace<Arm> workspace(arm);
  typename Arm::Transform T;
  std::size_t ok = 0;
  for (std::size_t r = begin; r < end; ++r) {
    row_joints(arm, Q, r, q);
    const Status s = try_pose(arm, workspace, q, xi(r), T, frame);
    if (s == Status::ok) {
      write_transform(T.matrix(), poses, r);
    } else {
      fill_nan(poses, r, 16);
    }
    if (status != nullptr) status[r] = s;
    ok += s == Status::ok ? 1 : 0;
  }
  return ok;
}

template <class Arm>
std::size_t jacobian_rows_scalar(const Arm& arm, const BatchArray<const double>& Q, std::size_t begin, std::size_t end,
                                 const BatchXi& xi, JointFrame frame, const BatchArray<double>& jacobians,
                                 Status* status, const BatchArray<double>* poses) noexcept {
  const std::size_t n = static_cast<std::size_t>(arm.num_joints());
  typename Arm::Joints q = arm.zero_joints();
  typename Arm::Jacobian J(6, arm.num_joints());
  Workspace<Arm> workspace(arm);
  typename Arm::Transform T;
  std::size_t ok = 0;
  for (std::size_t r = begin; r < end; ++r) {
    row_joints(arm, Q, r, q);
    const Status s = try_jacobian(arm, workspace, q, xi(r), J, &T, frame);
    if (s == Status::ok) {
      for (int i = 0; i < 6; ++i)
        for (std::size_t j = 0; j < n; ++j)
          jacobians(r, n * static_cast<std::size_t>(i) + j) = J(i, static_cast<Eigen::Index>(j));
      if (poses != nullptr) write_transform(T.matrix(), *poses, r);
    } else {
      fill_nan(jacobians, r, 6 * n);
      if (poses != nullptr) fill_nan(*poses, r, 16);
    }
    if (status != nullptr) status[r] = s;
    ok += s == Status::ok ? 1 : 0;
  }
  return ok;
}

template <class Arm>
std::size_t solve_rows(const Arm& arm, const BatchArray<const double>& targets, std::size_t begin, std::size_t end,
                       const BatchArray<const double>& q0, const PositionOptions& options, const BatchArray<double>& Q,
                       BatchSolution* solutions) noexcept {
  typename Arm::Joints start = arm.zero_joints();
  PositionWorkspace<Arm> workspace(arm);  // a runtime joint count: allocated once per call
  std::size_t converged = 0;
  for (std::size_t r = begin; r < end; ++r) {
    row_joints(arm, q0, r, start);
    const Eigen::Vector3d target(targets(r, 0), targets(r, 1), targets(r, 2));
    const auto& result = solve_position(arm, workspace, target, start, options);
    for (int j = 0; j < arm.num_joints(); ++j) Q(r, static_cast<std::size_t>(j)) = result.q[j];
    if (solutions != nullptr) solutions[r] = BatchSolution::of(result);
    converged += result.ok() ? 1 : 0;
  }
  return converged;
}

}  // namespace detail

}  // namespace modalkin
