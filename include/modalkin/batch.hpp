#pragma once
// Batch evaluation: the pose, the Jacobian and position IK over M configurations (or targets) at
// once, into caller-provided contiguous storage, for any arm of doubles.
//
// Storage: each array is M rows of K elements at any strides (batch_array.hpp), any alignment;
// the shorthands at the end take raw pointers to row-major storage (numpy's C order):
//   Q        M x n     one configuration per row, n = arm.num_joints()
//   xi       one value for every row, or M values (one per row)
//   poses    M x 16    homogeneous transforms, row-major 4 x 4 (element 4 i + c is T(i, c))
//   J        M x 6n    linear velocity on top, angular below, as Arm::try_jacobian, row-major 6 x n
//   status   M         per row, as the scalar function would return it (may be null)
// Element-major storage (BatchArray::elements: row strides 1) is the fastest: whole-register loads
// and stores.
// A row's result is the scalar function's to 2e-15 of its scale (SIMD contracts a*b+c differently);
// rows that are not ok hold NaN and spoil no other row. Each returns how many rows are ok.
//
// The MSF models run vectorised, lanes = configurations (detail/batch_kernels.hpp, simd/lanes.hpp);
// the others (exact, CP) row by row. noexcept, no allocation for a compile-time section count. Given
// Workers (workers.hpp), the rows are shared among its threads, with results bit-identical to the
// single-threaded call. The lane count is the first template argument (batch_pose<4>(...)), by default
// the widest the build targets (simd::kDefaultLanes); any power of two works on any build.

#include <atomic>
#include <cmath>
#include <cstddef>
#include <limits>
#include <type_traits>

#include <Eigen/Core>

#include "modalkin/arm.hpp"
#include "modalkin/batch_array.hpp"
#include "modalkin/detail/batch_kernels.hpp"
#include "modalkin/ik/position.hpp"
#include "modalkin/workers.hpp"

namespace modalkin {

// One row of a batch position solve: SolveResult without q (written to the caller's storage).
struct BatchSolution {
  SolveStatus status = SolveStatus::invalid_input;
  double position_error = INFINITY;
  int iterations = 0;
  int restarts = 0;
};

namespace detail {

// The lane kernels read an Arm's prepared sections; other arm types (a RoutedArm) go row by row.
template <class T>
struct IsPlainArm : std::false_type {};
template <class Scalar, int Sections, class Model, class Kind>
struct IsPlainArm<Arm<Scalar, Sections, Model, Kind>> : std::true_type {};

template <class Arm>
constexpr bool kBatchOnLanes = IsPlainArm<Arm>::value && EvaluatesOnLanes<typename Arm::Model>::value;

inline void fill_nan(const BatchArray<double>& out, std::size_t r, std::size_t count) noexcept {
  for (std::size_t k = 0; k < count; ++k) out(r, k) = std::numeric_limits<double>::quiet_NaN();
}

// Per lane of a block: the status and the count of good rows; a bad row's `width` elements of out
// become NaN.
template <int W, class Block>
std::size_t settle(const bool (&good)[W], const Block& b, const BatchArray<double>& out, std::size_t width,
                   Status* status) noexcept {
  std::size_t ok = 0;
  for (int l = 0; l < b.lanes; ++l) {
    const std::size_t r = b.first + static_cast<std::size_t>(l);
    if (!good[l]) fill_nan(out, r, width);
    if (status != nullptr) status[r] = good[l] ? Status::ok : Status::invalid_input;
    ok += good[l] ? 1 : 0;
  }
  return ok;
}

template <class Kernel>
void write_pose(const typename Kernel::Block& b, const typename Kernel::Frame& T, const BatchArray<double>& poses) noexcept {
  using L = typename Kernel::L;
  for (int i = 0; i < 3; ++i)
    for (int c = 0; c < 4; ++c) Kernel::scatter(b, T.c[c][i], poses, static_cast<std::size_t>(4 * i + c));
  for (int c = 0; c < 4; ++c) Kernel::scatter(b, L(c == 3 ? 1.0 : 0.0), poses, static_cast<std::size_t>(12 + c));
}

// Rows [begin, end) in blocks of W: every row takes the same path wherever the blocks start, so a
// split among threads changes no bit.
template <class Arm, int W>
std::size_t pose_rows(const Arm& arm, const BatchArray<const double>& Q, std::size_t begin, std::size_t end,
                      const BatchXi& xi, JointFrame frame, const BatchArray<double>& poses, Status* status) noexcept {
  using Kernel = BatchKernel<Arm, W>;
  Kernel kernel(arm, Q, xi, frame);
  typename Kernel::Frame T;
  std::size_t ok = 0;
  for (std::size_t first = begin; first < end; first += W) {
    const typename Kernel::Block b{first, static_cast<int>(std::min<std::size_t>(W, end - first))};
    kernel.load(b);
    kernel.pose(T);
    bool good[W];
    Kernel::frame_finite(T, good);
    for (int l = 0; l < W; ++l) good[l] = kernel.valid(l) && (good[l] || !Arm::Model::singularity_free);
    write_pose<Kernel>(b, T, poses);
    ok += settle<W>(good, b, poses, 16, status);
  }
  return ok;
}

template <class Arm, int W>
std::size_t jacobian_rows(const Arm& arm, const BatchArray<const double>& Q, std::size_t begin, std::size_t end,
                          const BatchXi& xi, JointFrame frame, const BatchArray<double>& jacobians, Status* status,
                          const BatchArray<double>* poses) noexcept {
  using Kernel = BatchKernel<Arm, W>;
  using L = typename Kernel::L;
  const std::size_t n = static_cast<std::size_t>(arm.num_joints());
  using Partials = std::conditional_t<Arm::kJoints == Eigen::Dynamic, std::vector<typename Kernel::Frame>,
                                      std::array<typename Kernel::Frame, (Arm::kJoints > 0 ? Arm::kJoints : 1)>>;
  Partials dT{};
  if constexpr (Arm::kJoints == Eigen::Dynamic) dT.resize(n);  // a runtime joint count: once per call
  Kernel kernel(arm, Q, xi, frame);
  typename Kernel::Frame T;
  std::size_t ok = 0;
  for (std::size_t first = begin; first < end; first += W) {
    const typename Kernel::Block b{first, static_cast<int>(std::min<std::size_t>(W, end - first))};
    kernel.load(b);
    kernel.derivatives(T, dT.data());
    bool good[W], column_good[W];
    Kernel::frame_finite(T, good);
    for (std::size_t j = 0; j < n; ++j) {
      const typename Kernel::Frame& D = dT[j];
      Kernel::frame_finite(D, column_good);
      for (int l = 0; l < W; ++l) good[l] = good[l] && column_good[l];
      // (dTheta Theta^T)(a, c), as Arm::try_jacobian
      const auto product = [&](int a, int c) { return D.c[0][a] * T.c[0][c] + D.c[1][a] * T.c[1][c] + D.c[2][a] * T.c[2][c]; };
      const L half(0.5);
      const L column[6] = {D.c[3][0], D.c[3][1], D.c[3][2], (product(2, 1) - product(1, 2)) * half,
                           (product(0, 2) - product(2, 0)) * half, (product(1, 0) - product(0, 1)) * half};
      for (int r = 0; r < 6; ++r) Kernel::scatter(b, column[r], jacobians, n * static_cast<std::size_t>(r) + j);
    }
    for (int l = 0; l < W; ++l) good[l] = kernel.valid(l) && (good[l] || !Arm::Model::singularity_free);
    if (poses != nullptr) {
      write_pose<Kernel>(b, T, *poses);
      settle<W>(good, b, *poses, 16, nullptr);
    }
    ok += settle<W>(good, b, jacobians, 6 * n, status);
  }
  return ok;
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
  typename Arm::Transform T;
  std::size_t ok = 0;
  for (std::size_t r = begin; r < end; ++r) {
    row_joints(arm, Q, r, q);
    const Status s = arm.try_pose(q, xi(r), T, frame);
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
std::size_t jacobian_rows_scalar(const Arm& arm, const BatchArray<const double>& Q, std::size_t begin,
                                 std::size_t end, const BatchXi& xi, JointFrame frame,
                                 const BatchArray<double>& jacobians, Status* status,
                                 const BatchArray<double>* poses) noexcept {
  const std::size_t n = static_cast<std::size_t>(arm.num_joints());
  typename Arm::Joints q = arm.zero_joints();
  typename Arm::Jacobian J(6, arm.num_joints());
  typename Arm::Transform T;
  std::size_t ok = 0;
  for (std::size_t r = begin; r < end; ++r) {
    row_joints(arm, Q, r, q);
    const Status s = arm.try_jacobian(q, xi(r), J, &T, frame);
    if (s == Status::ok) {
      for (int i = 0; i < 6; ++i)
        for (std::size_t j = 0; j < n; ++j) jacobians(r, n * static_cast<std::size_t>(i) + j) = J(i, static_cast<Eigen::Index>(j));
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
  std::size_t converged = 0;
  for (std::size_t r = begin; r < end; ++r) {
    row_joints(arm, q0, r, start);
    const Eigen::Vector3d target(targets(r, 0), targets(r, 1), targets(r, 2));
    const auto result = solve_position(arm, target, start, options);
    for (int j = 0; j < arm.num_joints(); ++j) Q(r, static_cast<std::size_t>(j)) = result.q[j];
    if (solutions != nullptr) solutions[r] = {result.status, result.position_error, result.iterations, result.restarts};
    converged += result.ok() ? 1 : 0;
  }
  return converged;
}

// Runs rows(begin, end) -> count over [0, M) on the workers, in parts of whole lane blocks.
template <class Rows>
std::size_t shared_rows(Workers& workers, std::size_t M, std::size_t grain, Rows&& rows) noexcept {
  std::atomic<std::size_t> total{0};
  auto task = [&](std::size_t begin, std::size_t end) { total.fetch_add(rows(begin, end), std::memory_order_relaxed); };
  workers.run(M, grain, task);
  return total.load();
}

}  // namespace detail

// ---- poses: element 4 i + c of a row is T(i, c) ---------------------------------------------------
template <int Lanes = simd::kDefaultLanes, class Arm>
std::size_t batch_pose(const Arm& arm, BatchArray<const double> Q, std::size_t M, BatchXi xi,
                       BatchArray<double> poses, Status* status = nullptr,
                       JointFrame frame = JointFrame::after_offset) noexcept {
  static_assert(std::is_same_v<typename Arm::Scalar, double>, "batch_pose: an arm of doubles");
  if (M == 0) return 0;
  if constexpr (detail::kBatchOnLanes<Arm>) {
    return detail::pose_rows<Arm, Lanes>(arm, Q, 0, M, xi, frame, poses, status);
  } else {
    return detail::pose_rows_scalar(arm, Q, 0, M, xi, frame, poses, status);
  }
}

template <int Lanes = simd::kDefaultLanes, class Arm>
std::size_t batch_pose(Workers& workers, const Arm& arm, BatchArray<const double> Q, std::size_t M, BatchXi xi,
                       BatchArray<double> poses, Status* status = nullptr,
                       JointFrame frame = JointFrame::after_offset) noexcept {
  static_assert(std::is_same_v<typename Arm::Scalar, double>, "batch_pose: an arm of doubles");
  return detail::shared_rows(workers, M, Lanes, [&](std::size_t begin, std::size_t end) {
    if constexpr (detail::kBatchOnLanes<Arm>) {
      return detail::pose_rows<Arm, Lanes>(arm, Q, begin, end, xi, frame, poses, status);
    } else {
      return detail::pose_rows_scalar(arm, Q, begin, end, xi, frame, poses, status);
    }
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
  if constexpr (detail::kBatchOnLanes<Arm>) {
    return detail::jacobian_rows<Arm, Lanes>(arm, Q, 0, M, xi, frame, jacobians, status, poses);
  } else {
    return detail::jacobian_rows_scalar(arm, Q, 0, M, xi, frame, jacobians, status, poses);
  }
}

template <int Lanes = simd::kDefaultLanes, class Arm>
std::size_t batch_jacobian(Workers& workers, const Arm& arm, BatchArray<const double> Q, std::size_t M, BatchXi xi,
                           BatchArray<double> jacobians, Status* status = nullptr,
                           const BatchArray<double>* poses = nullptr,
                           JointFrame frame = JointFrame::after_offset) noexcept {
  static_assert(std::is_same_v<typename Arm::Scalar, double>, "batch_jacobian: an arm of doubles");
  return detail::shared_rows(workers, M, Lanes, [&](std::size_t begin, std::size_t end) {
    if constexpr (detail::kBatchOnLanes<Arm>) {
      return detail::jacobian_rows<Arm, Lanes>(arm, Q, begin, end, xi, frame, jacobians, status, poses);
    } else {
      return detail::jacobian_rows_scalar(arm, Q, begin, end, xi, frame, jacobians, status, poses);
    }
  });
}

// ---- position IK: targets M x 3, starts q0 M x n (a row stride of 0: one start for every row) ----
// Q (M x n) receives each row's best q (within the limits), solutions its status and errors (may be
// null): each row is solve_position(arm, target, q0, options). Returns how many converged. The
// solves branch per target (steps, restarts, active sets), so they share the threads, not the lanes.
template <class Arm>
std::size_t batch_solve_position(const Arm& arm, BatchArray<const double> targets, std::size_t M,
                                 BatchArray<const double> q0, BatchArray<double> Q,
                                 BatchSolution* solutions = nullptr, const PositionOptions& options = {}) noexcept {
  return detail::solve_rows(arm, targets, 0, M, q0, options, Q, solutions);
}

template <class Arm>
std::size_t batch_solve_position(Workers& workers, const Arm& arm, BatchArray<const double> targets, std::size_t M,
                                 BatchArray<const double> q0, BatchArray<double> Q,
                                 BatchSolution* solutions = nullptr, const PositionOptions& options = {}) noexcept {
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
  return batch_pose<Lanes>(workers, arm, BatchArray<const double>::rows(Q, static_cast<std::size_t>(arm.num_joints())), M,
                    xi, BatchArray<double>::rows(poses, 16), status, frame);
}
template <int Lanes = simd::kDefaultLanes, class Arm>
std::size_t batch_jacobian(const Arm& arm, const double* Q, std::size_t M, BatchXi xi, double* jacobians,
                           Status* status = nullptr, double* poses = nullptr,
                           JointFrame frame = JointFrame::after_offset) noexcept {
  const std::size_t n = static_cast<std::size_t>(arm.num_joints());
  const BatchArray<double> P = BatchArray<double>::rows(poses, 16);
  return batch_jacobian<Lanes>(arm, BatchArray<const double>::rows(Q, n), M, xi, BatchArray<double>::rows(jacobians, 6 * n),
                        status, poses != nullptr ? &P : nullptr, frame);
}
template <int Lanes = simd::kDefaultLanes, class Arm>
std::size_t batch_jacobian(Workers& workers, const Arm& arm, const double* Q, std::size_t M, BatchXi xi,
                           double* jacobians, Status* status = nullptr, double* poses = nullptr,
                           JointFrame frame = JointFrame::after_offset) noexcept {
  const std::size_t n = static_cast<std::size_t>(arm.num_joints());
  const BatchArray<double> P = BatchArray<double>::rows(poses, 16);
  return batch_jacobian<Lanes>(workers, arm, BatchArray<const double>::rows(Q, n), M, xi,
                        BatchArray<double>::rows(jacobians, 6 * n), status, poses != nullptr ? &P : nullptr, frame);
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
                                 const double* q0, std::size_t q0_stride, double* Q,
                                 BatchSolution* solutions = nullptr, const PositionOptions& options = {}) noexcept {
  const std::size_t n = static_cast<std::size_t>(arm.num_joints());
  return batch_solve_position(workers, arm, BatchArray<const double>::rows(targets, 3), M,
                              BatchArray<const double>{q0, static_cast<std::ptrdiff_t>(q0_stride), 1},
                              BatchArray<double>::rows(Q, n), solutions, options);
}

}  // namespace modalkin
