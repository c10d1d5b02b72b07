#pragma once
// The batch functions' row loops (batch/batch.hpp): blocks of lanes for the models that run on them
// (batch/detail/kernels.hpp), the scalar functions row by row for the others, and the split of rows
// among worker threads.

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <limits>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "modalkin/arm/arm.hpp"
#include "modalkin/batch/array.hpp"
#include "modalkin/batch/detail/kernels.hpp"
#include "modalkin/batch/detail/scalar_rows.hpp"
#include "modalkin/batch/workers.hpp"
#include "modalkin/ik/position.hpp"
#include "modalkin/kinematics/jacobian.hpp"
#include "modalkin/kinematics/pose.hpp"

namespace modalkin {

namespace detail {

// The lane kernels read an Arm's prepared sections; other arm types (a RoutedArm) go row by row.
template <class T>
struct IsPlainArm : std::false_type {};
template <class Scalar, int Sections, class Model, class Kind>
struct IsPlainArm<Arm<Scalar, Sections, Model, Kind>> : std::true_type {};

template <class Arm>
constexpr bool kBatchOnLanes = IsPlainArm<Arm>::value&& Arm::Model::evaluates_on_lanes;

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
void write_pose(const typename Kernel::Block& b, const typename Kernel::Frame& T,
                const BatchArray<double>& poses) noexcept {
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
      // The angular rows as try_jacobian's (core/detail/frame_product.hpp): entry (a, c) is c[c][a].
      const auto w = angular_velocity([&](int a, int c) -> const L& { return D.c[c][a]; },
                                      [&](int a, int c) -> const L& { return T.c[c][a]; });
      const L column[6] = {D.c[3][0], D.c[3][1], D.c[3][2], w.x, w.y, w.z};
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

// Rows [begin, end) on lanes where the arm's model runs on them, else row by row.
template <int Lanes, class Arm>
std::size_t pose_rows_any(const Arm& arm, const BatchArray<const double>& Q, std::size_t begin, std::size_t end,
                          const BatchXi& xi, JointFrame frame, const BatchArray<double>& poses,
                          Status* status) noexcept {
  if constexpr (kBatchOnLanes<Arm>) {
    return pose_rows<Arm, Lanes>(arm, Q, begin, end, xi, frame, poses, status);
  } else {
    return pose_rows_scalar(arm, Q, begin, end, xi, frame, poses, status);
  }
}

template <int Lanes, class Arm>
std::size_t jacobian_rows_any(const Arm& arm, const BatchArray<const double>& Q, std::size_t begin, std::size_t end,
                              const BatchXi& xi, JointFrame frame, const BatchArray<double>& jacobians, Status* status,
                              const BatchArray<double>* poses) noexcept {
  if constexpr (kBatchOnLanes<Arm>) {
    return jacobian_rows<Arm, Lanes>(arm, Q, begin, end, xi, frame, jacobians, status, poses);
  } else {
    return jacobian_rows_scalar(arm, Q, begin, end, xi, frame, jacobians, status, poses);
  }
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

}  // namespace modalkin
