#pragma once
// Batch pose IK (NLopt: link modalkin::nlopt): M targets solved as solve_pose, solve_orientation or
// solve_aim would each, into caller storage, the rows shared among Workers' threads. Like the position
// solves (batch/batch.hpp) they branch per target and share the threads, not the lanes.
//   positions  M x 3   target positions (unused for PoseTask::orientation)
//   rotations  M x 9   target rotations row-major (R(i, c) at 3 i + c); for PoseTask::aim only the
//                      third column, the direction, is read
//   q0         M x n   starts (a row stride of 0: one start for every row)
//   Q          M x n   each row's best q (within the limits); solutions: status and errors (may be null)
// Returns how many converged. Each row is the scalar call's result; with a wall-time budget
// (options.max_time) a row's outcome can depend on the load, so for rows bit-identical across thread
// counts give max_time = infinity and bound the solves by evaluations and restarts.

#include <cstddef>

#include <Eigen/Core>

#include "modalkin/batch/array.hpp"
#include "modalkin/batch/detail/rows.hpp"
#include "modalkin/batch/workers.hpp"
#include "modalkin/ik/pose.hpp"

namespace modalkin {

namespace detail {

template <class Arm>
std::size_t pose_solve_rows(const Arm& arm, PoseTask task, const BatchArray<const double>& positions,
                            const BatchArray<const double>& rotations, std::size_t begin, std::size_t end,
                            const BatchArray<const double>& q0, const PoseOptions& options, const BatchArray<double>& Q,
                            BatchSolution* solutions) noexcept {
  typename Arm::Joints start = arm.zero_joints();  // a runtime joint count: allocated once per call
  std::size_t converged = 0;
  for (std::size_t r = begin; r < end; ++r) {
    row_joints(arm, q0, r, start);
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    if (task != PoseTask::orientation) p = {positions(r, 0), positions(r, 1), positions(r, 2)};
    Eigen::Matrix3d R;
    for (std::size_t i = 0; i < 3; ++i)
      for (std::size_t c = 0; c < 3; ++c) R(i, c) = rotations(r, 3 * i + c);
    const auto result = task == PoseTask::pose ? solve_pose(arm, p, R, start, options)
        : task == PoseTask::orientation        ? solve_orientation(arm, R, start, options)
                                               : solve_aim(arm, p, Eigen::Vector3d(R.col(2)), start, options);
    for (int j = 0; j < arm.num_joints(); ++j) Q(r, static_cast<std::size_t>(j)) = result.q[j];
    if (solutions != nullptr) solutions[r] = BatchSolution::of(result);
    converged += result.ok() ? 1 : 0;
  }
  return converged;
}

}  // namespace detail

template <class Arm>
std::size_t batch_solve_pose(const Arm& arm, PoseTask task, BatchArray<const double> positions,
                             BatchArray<const double> rotations, std::size_t M, BatchArray<const double> q0,
                             BatchArray<double> Q, BatchSolution* solutions = nullptr,
                             const PoseOptions& options = {}) noexcept {
  return detail::pose_solve_rows(arm, task, positions, rotations, 0, M, q0, options, Q, solutions);
}

template <class Arm>
std::size_t batch_solve_pose(Workers& workers, const Arm& arm, PoseTask task, BatchArray<const double> positions,
                             BatchArray<const double> rotations, std::size_t M, BatchArray<const double> q0,
                             BatchArray<double> Q, BatchSolution* solutions = nullptr,
                             const PoseOptions& options = {}) noexcept {
  return detail::shared_rows(workers, M, 1, [&](std::size_t begin, std::size_t end) {
    return detail::pose_solve_rows(arm, task, positions, rotations, begin, end, q0, options, Q, solutions);
  });
}

}  // namespace modalkin
