#pragma once
// Batch evaluation: the pose, the Jacobian and position IK over M configurations (or targets) at
// once, into caller-provided contiguous storage, for any arm of doubles.
//
// Storage: each array is M rows of K elements at any strides (batch/array.hpp), any alignment;
// the shorthands at the end take raw pointers to row-major storage (numpy's C order):
//   Q        M x n     one configuration per row, n = arm.num_joints()
//   xi       one value for every row, or M values (one per row)
//   poses    M x 16    homogeneous transforms, row-major 4 x 4 (element 4 i + c is T(i, c))
//   J        M x 6n    linear velocity on top, angular below, as try_jacobian, row-major 6 x n
//   status   M         per row, as the scalar function would return it (may be null)
// Element-major storage (BatchArray::elements: row strides 1) is the fastest: whole-register loads
// and stores.
// A row's result is the scalar function's to 2e-15 of its scale (SIMD contracts a*b+c differently);
// rows that are not ok hold NaN and spoil no other row. Each returns how many rows are ok.
//
// The MSF models run vectorised, lanes = configurations (batch/detail/kernels.hpp, core/lanes.hpp);
// the others (exact, CP) row by row. noexcept, no allocation for a compile-time section count. Given
// Workers (batch/workers.hpp), the rows are shared among its threads, with results bit-identical to the
// single-threaded call. The lane count is the first template argument (batch_pose<4>(...)), by default
// the widest the build targets (simd::kDefaultLanes); any power of two works on any build.

#include <cstddef>

#include "modalkin/batch/detail/rows.hpp"

namespace modalkin {

// ---- poses: element 4 i + c of a row is T(i, c) ---------------------------------------------------
template <int Lanes = simd::kDefaultLanes, class Arm>
std::size_t batch_pose(const Arm& arm, BatchArray<const double> Q, std::size_t M, BatchXi xi, BatchArray<double> poses,
                       Status* status = nullptr, JointFrame frame = JointFrame::after_offset) noexcept {
  static_assert(std::is_same_v<typename Arm::Scalar, double>, "batch_pose: an arm of doubles");
  if (M == 0) return 0;
  return detail::pose_rows_any<Lanes>(arm, Q, 0, M, xi, frame, poses, status);
}

template <int Lanes = simd::kDefaultLanes, class Arm>
std::size_t batch_pose(Workers& workers, const Arm& arm, BatchArray<const double> Q, std::size_t M, BatchXi xi,
                       BatchArray<double> poses, Status* status = nullptr,
                       JointFrame frame = JointFrame::after_offset) noexcept {
  static_assert(std::is_same_v<typename Arm::Scalar, double>, "batch_pose: an arm of doubles");
  return detail::shared_rows(workers, M, Lanes, [&](std::size_t begin, std::size_t end) {
    return detail::pose_rows_any<Lanes>(arm, Q, begin, end, xi, frame, poses, status);
  });
}

// ---- Jacobians: element n i + j of a row is J(i, j); the poses with them when `poses` is given ----
template <int Lanes = simd::kDefaultLanes, class Arm>
std::size_t batch_jacobian(const Arm& arm, BatchArray<const double> Q, std::size_t M, BatchXi xi,
                           BatchArray<double> jacobians, Status* status = nullptr,
                           const BatchArray<double>* poses = nullptr,
                           JointFrame frame = JointFrame::after_offset) noexcept {
  static_assert(std::is_same_v<typename Arm::Scalar, double>, "batch_jacobian: an arm of doubles");
  if (M == 0) return 0;
  return detail::jacobian_rows_any<Lanes>(arm, Q, 0, M, xi, frame, jacobians, status, poses);
}

template <int Lanes = simd::kDefaultLanes, class Arm>
std::size_t batch_jacobian(Workers& workers, const Arm& arm, BatchArray<const double> Q, std::size_t M, BatchXi xi,
                           BatchArray<double> jacobians, Status* status = nullptr,
                           const BatchArray<double>* poses = nullptr,
                           JointFrame frame = JointFrame::after_offset) noexcept {
  static_assert(std::is_same_v<typename Arm::Scalar, double>, "batch_jacobian: an arm of doubles");
  return detail::shared_rows(workers, M, Lanes, [&](std::size_t begin, std::size_t end) {
    return detail::jacobian_rows_any<Lanes>(arm, Q, begin, end, xi, frame, jacobians, status, poses);
  });
}

// ---- position IK: targets M x 3, starts q0 M x n (a row stride of 0: one start for every row) ----
// Q (M x n) receives each row's best q (within the limits), solutions its status and errors (may be
// null): each row is solve_position(arm, target, q0, options). Returns how many converged. The
// solves branch per target (steps, restarts, active sets), so they share the threads, not the lanes.
template <class Arm>
std::size_t batch_solve_position(const Arm& arm, BatchArray<const double> targets, std::size_t M,
                                 BatchArray<const double> q0, BatchArray<double> Q, BatchSolution* solutions = nullptr,
                                 const PositionOptions& options = {}) noexcept {
  return detail::solve_rows(arm, targets, 0, M, q0, options, Q, solutions);
}

template <class Arm>
std::size_t batch_solve_position(Workers& workers, const Arm& arm, BatchArray<const double> targets, std::size_t M,
                                 BatchArray<const double> q0, BatchArray<double> Q, BatchSolution* solutions = nullptr,
                                 const PositionOptions& options = {}) noexcept {
  return detail::shared_rows(workers, M, 1, [&](std::size_t begin, std::size_t end) {
    return detail::solve_rows(arm, targets, begin, end, q0, options, Q, solutions);
  });
}

// ---- C-order shorthands: raw pointers to row-major storage ---------------------------------------
template <int Lanes = simd::kDefaultLanes, class Arm>
std::size_t batch_pose(const Arm& arm, const double* Q, std::size_t M, BatchXi xi, double* poses,
                       Status* status = nullptr, JointFrame frame = JointFrame::after_offset) noexcept {
  return batch_pose<Lanes>(arm, BatchArray<const double>::rows(Q, static_cast<std::size_t>(arm.num_joints())), M, xi,
                           BatchArray<double>::rows(poses, 16), status, frame);
}
template <int Lanes = simd::kDefaultLanes, class Arm>
std::size_t batch_pose(Workers& workers, const Arm& arm, const double* Q, std::size_t M, BatchXi xi, double* poses,
                       Status* status = nullptr, JointFrame frame = JointFrame::after_offset) noexcept {
  return batch_pose<Lanes>(workers, arm, BatchArray<const double>::rows(Q, static_cast<std::size_t>(arm.num_joints())),
                           M, xi, BatchArray<double>::rows(poses, 16), status, frame);
}
template <int Lanes = simd::kDefaultLanes, class Arm>
std::size_t batch_jacobian(const Arm& arm, const double* Q, std::size_t M, BatchXi xi, double* jacobians,
                           Status* status = nullptr, double* poses = nullptr,
                           JointFrame frame = JointFrame::after_offset) noexcept {
  const std::size_t n = static_cast<std::size_t>(arm.num_joints());
  const BatchArray<double> P = BatchArray<double>::rows(poses, 16);
  return batch_jacobian<Lanes>(arm, BatchArray<const double>::rows(Q, n), M, xi,
                               BatchArray<double>::rows(jacobians, 6 * n), status, poses != nullptr ? &P : nullptr,
                               frame);
}
template <int Lanes = simd::kDefaultLanes, class Arm>
std::size_t batch_jacobian(Workers& workers, const Arm& arm, const double* Q, std::size_t M, BatchXi xi,
                           double* jacobians, Status* status = nullptr, double* poses = nullptr,
                           JointFrame frame = JointFrame::after_offset) noexcept {
  const std::size_t n = static_cast<std::size_t>(arm.num_joints());
  const BatchArray<double> P = BatchArray<double>::rows(poses, 16);
  return batch_jacobian<Lanes>(workers, arm, BatchArray<const double>::rows(Q, n), M, xi,
                               BatchArray<double>::rows(jacobians, 6 * n), status, poses != nullptr ? &P : nullptr,
                               frame);
}
// q0_stride: n for a start per row, 0 for one start for all.
template <class Arm>
std::size_t batch_solve_position(const Arm& arm, const double* targets, std::size_t M, const double* q0,
                                 std::size_t q0_stride, double* Q, BatchSolution* solutions = nullptr,
                                 const PositionOptions& options = {}) noexcept {
  const std::size_t n = static_cast<std::size_t>(arm.num_joints());
  return batch_solve_position(arm, BatchArray<const double>::rows(targets, 3), M,
                              BatchArray<const double>{q0, static_cast<std::ptrdiff_t>(q0_stride), 1},
                              BatchArray<double>::rows(Q, n), solutions, options);
}
template <class Arm>
std::size_t batch_solve_position(Workers& workers, const Arm& arm, const double* targets, std::size_t M,
                                 const double* q0, std::size_t q0_stride, double* Q, BatchSolution* solutions = nullptr,
                                 const PositionOptions& options = {}) noexcept {
  const std::size_t n = static_cast<std::size_t>(arm.num_joints());
  return batch_solve_position(workers, arm, BatchArray<const double>::rows(targets, 3), M,
                              BatchArray<const double>{q0, static_cast<std::ptrdiff_t>(q0_stride), 1},
                              BatchArray<double>::rows(Q, n), solutions, options);
}

}  // namespace modalkin
