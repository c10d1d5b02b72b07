// Zero heap allocations on the hot path for a compile-time section count: forward kinematics,
// backbone sampling into caller storage, Jacobians and Newton-Raphson IK. The global operator new is
// replaced by one that counts; the count is read around each call.
#include <atomic>
#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace {
std::atomic<long> allocations{0};
}  // namespace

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
  const auto arm = mk::prototype_arm<double, Model, Sections>();
  using Arm = std::decay_t<decltype(arm)>;
  std::mt19937_64 rng(5);
  const auto q = mk::test::random_joints(arm, rng);
  const Eigen::Vector3d target = arm.tip_pose(mk::test::random_joints(arm, rng)).translation();
  typename Arm::Transform T;
  typename Arm::Jacobian J;
  typename Arm::Transform frames[50];
  EXPECT_EQ(count_allocations([&] { arm.try_pose(q, Sections - 0.5, T); }), 0) << "pose";
  EXPECT_EQ(count_allocations([&] { arm.try_backbone(q, frames, 50); }), 0) << "backbone";
  EXPECT_EQ(count_allocations([&] { arm.try_jacobian(q, double(Sections), J, &T); }), 0) << "jacobian";
  typename Arm::PoseDerivatives D;
  EXPECT_EQ(count_allocations([&] { arm.try_pose_derivatives(q, 1.0, D, &T, mk::JointFrame::before_offset); }), 0)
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
  // The counter works: a vector allocates.
  EXPECT_GT(count_allocations([] { std::vector<double> v(10); asm volatile("" : : "r"(v.data())); }), 0);
}

TEST(NoAllocation, ModalThreeSections) { expect_allocation_free<mk::Modal<11>, 3>(); }
TEST(NoAllocation, ExactFourSections) { expect_allocation_free<mk::Exact, 4>(); }
TEST(NoAllocation, FullPrecisionOneSection) { expect_allocation_free<mk::ModalFull, 1>(); }

}  // namespace
