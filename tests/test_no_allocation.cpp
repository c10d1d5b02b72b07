// Zero heap allocations on the hot path for a compile-time section count: forward kinematics,
// backbone sampling into caller storage, Jacobians and Newton-Raphson IK. The global operator new is
// replaced by one that counts; the count is read around each call.
#include <atomic>
#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "modalkin/batch/batch.hpp"
#include "test_support.hpp"

namespace {
std::atomic<long> allocations{0};
}  // namespace

// These replacements allocate with malloc, so free is the matching release; GCC 12 at -O1 sees the
// replaced operator new inlined next to a std::free and warns (-Wmismatched-new-delete) regardless.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void* operator new(std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void* operator new(std::size_t size, std::align_val_t align) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  const std::size_t a = static_cast<std::size_t>(align);
  if (void* p = std::aligned_alloc(a, (size + a - 1) / a * a)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size, std::align_val_t align) { return operator new(size, align); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace mk = modalkin;

namespace {

template <class F>
long count_allocations(F&& f) {
  const long before = allocations.load();
  f();
  return allocations.load() - before;
}

template <class Model, int Sections>
void expect_allocation_free() {
  const auto arm = mk::paper::prototype_arm<double, Model, Sections>();
  using Arm = std::decay_t<decltype(arm)>;
  std::mt19937_64 rng(5);
  const auto q = mk::test::random_joints(arm, rng);
  const Eigen::Vector3d target = mk::tip_pose(arm, mk::test::random_joints(arm, rng)).translation();
  typename Arm::Transform T;
  typename Arm::Jacobian J;
  typename Arm::Transform frames[50];
  EXPECT_EQ(count_allocations([&] { mk::try_pose(arm, q, Sections - 0.5, T); }), 0) << "pose";
  EXPECT_EQ(count_allocations([&] { mk::try_backbone(arm, q, frames, 50); }), 0) << "backbone";
  EXPECT_EQ(count_allocations([&] { mk::try_jacobian(arm, q, double(Sections), J, &T); }), 0) << "jacobian";
  typename Arm::PoseDerivatives D;
  EXPECT_EQ(count_allocations([&] { mk::try_pose_derivatives(arm, q, 1.0, D, &T, mk::JointFrame::before_offset); }), 0)
      << "pose derivatives";
  long ik = 0;
  int converged = 0;
  for (int n = 0; n < 20; ++n) {  // cold starts, restarts included, and both methods
    mk::PositionOptions options;
    options.method = n % 2 == 0 ? mk::PositionMethod::damped_least_squares : mk::PositionMethod::pseudo_inverse;
    const auto start = mk::test::random_joints(arm, rng);
    ik += count_allocations([&] { converged += mk::solve_position(arm, target, start, options).ok() ? 1 : 0; });
  }
  EXPECT_EQ(ik, 0) << "position IK";
  EXPECT_GT(converged, 0);
  // The batch functions (batch.hpp), single-threaded and on Workers built beforehand.
  constexpr std::size_t M = 37;
  constexpr std::size_t n = static_cast<std::size_t>(Arm::kJoints);
  std::vector<double> Q(n * M), poses(16 * M), jacobians(6 * n * M), targets(3 * M), solved(n * M);
  std::vector<mk::Status> status(M);
  std::vector<mk::BatchSolution> solutions(M);
  for (std::size_t r = 0; r < M; ++r) {
    const auto qr = mk::test::random_joints(arm, rng);
    for (std::size_t j = 0; j < n; ++j) Q[n * r + j] = qr[static_cast<Eigen::Index>(j)];
    for (std::size_t i = 0; i < 3; ++i) targets[3 * r + i] = target[static_cast<Eigen::Index>(i)];
  }
  mk::Workers workers(2);
  EXPECT_EQ(count_allocations([&] { mk::batch_pose(arm, Q.data(), M, Sections - 0.5, poses.data(), status.data()); }), 0)
      << "batch pose";
  EXPECT_EQ(count_allocations([&] { mk::batch_jacobian(arm, Q.data(), M, double(Sections), jacobians.data(), status.data(), poses.data()); }), 0)
      << "batch Jacobian";
  EXPECT_EQ(count_allocations([&] { mk::batch_pose(workers, arm, Q.data(), M, double(Sections), poses.data(), status.data()); }), 0)
      << "batch pose on 2 threads";
  EXPECT_EQ(count_allocations([&] { mk::batch_jacobian(workers, arm, Q.data(), M, 1.0, jacobians.data()); }), 0)
      << "batch Jacobian on 2 threads";
  EXPECT_EQ(count_allocations([&] { mk::batch_solve_position(workers, arm, targets.data(), M, Q.data(), n, solved.data(), solutions.data()); }), 0)
      << "batch position IK on 2 threads";
  // The counter works: a vector allocates.
  EXPECT_GT(count_allocations([] { std::vector<double> v(10); asm volatile("" : : "r"(v.data())); }), 0);
}

// Every section kind, and the tendon-routed arm in motor space.
template <class Arm>
void expect_kind_allocation_free(const Arm& arm) {
  std::mt19937_64 rng(6);
  const auto q = mk::test::random_feasible(arm, rng);
  const Eigen::Vector3d target = mk::tip_pose(arm, mk::test::random_feasible(arm, rng)).translation();
  typename Arm::Transform T;
  typename Arm::Jacobian J;
  typename Arm::Transform frames[20];
  typename Arm::PoseDerivatives D;
  EXPECT_EQ(count_allocations([&] { mk::try_pose(arm, q, 1.5, T); }), 0) << "pose";
  EXPECT_EQ(count_allocations([&] { mk::try_backbone(arm, q, frames, 20); }), 0) << "backbone";
  EXPECT_EQ(count_allocations([&] { mk::try_jacobian(arm, q, 2.0, J, &T); }), 0) << "jacobian";
  EXPECT_EQ(count_allocations([&] { mk::try_pose_derivatives(arm, q, 2.0, D, &T); }), 0) << "pose derivatives";
  int converged = 0;
  const long ik = count_allocations([&] {
    for (int n = 0; n < 10; ++n) converged += mk::solve_position(arm, target, arm.zero_joints()).ok() ? 1 : 0;
  });
  EXPECT_EQ(ik, 0) << "position IK";
  EXPECT_GT(converged, 0);
}

TEST(NoAllocation, EverySectionKindAndTheRoutedArm) {
  constexpr double pi = 3.14159265358979323846;
  using Ext = mk::Arm<double, 2, mk::Modal<11>, mk::ExtensibleBending>;
  using Inext = mk::Arm<double, 2, mk::Modal<11>, mk::InextensibleBending>;
  using Pairs = mk::Arm<double, 2, mk::Modal<11>, mk::TendonPairs>;
  using Seg = mk::Arm<double, 2, mk::Modal<11>, mk::SegmentedExtensors>;
  const auto e = mk::ExtensibleBendingParametersd{}.with_max_bend(pi / 2).with_length_range(0.1, 0.14);
  const auto i = mk::InextensibleBendingParametersd{}.with_length(0.12).with_max_bend(pi / 2);
  const auto t = mk::TendonPairsParametersd{}.with_length(0.12).with_radius(0.008).with_max_pull(0.012);
  const auto g = mk::SegmentedSectionParametersd{}.with_rest_length(0.15).with_radius(0.0125).with_limits(0, 0.06).with_segments(3);
  expect_kind_allocation_free(Ext({e, e}));
  expect_kind_allocation_free(Inext({i, i}));
  expect_kind_allocation_free(Pairs({t, t}));
  expect_kind_allocation_free(Seg({g, g}));
  expect_kind_allocation_free(mk::RoutedArm<Pairs>(Pairs({t, t})));
}

TEST(NoAllocation, ModalThreeSections) { expect_allocation_free<mk::Modal<11>, 3>(); }
TEST(NoAllocation, ExactFourSections) { expect_allocation_free<mk::Exact, 4>(); }
TEST(NoAllocation, FullPrecisionOneSection) { expect_allocation_free<mk::ModalFull, 1>(); }

}  // namespace
