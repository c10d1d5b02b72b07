// Zero heap allocations on the hot path: for a compile-time section count, forward kinematics,
// backbone sampling into caller storage, Jacobians, Newton-Raphson IK and the batch functions. The
// other kinds and a runtime count given a workspace are test_no_allocation_kinds.cpp, the dynamics
// test_no_allocation_dynamics.cpp (three units, so that they compile in parallel). The pose solvers
// are not covered: NLopt allocates its own workspace in every run. The global operator new is
// replaced by one that counts; the count is read around each call.
#include <gtest/gtest.h>

#include "allocation_counter.hpp"  // first: it configures Eigen
#include "modalkin/batch/batch.hpp"
#include "modalkin/paper/prototype.hpp"
#include "test_support.hpp"

namespace mk = modalkin;

namespace {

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
  EXPECT_EQ(mk::test::count_allocations([&] { mk::try_pose(arm, q, Sections - 0.5, T); }), 0) << "pose";
  EXPECT_EQ(mk::test::count_allocations([&] { mk::try_backbone(arm, q, frames, 50); }), 0) << "backbone";
  EXPECT_EQ(mk::test::count_allocations([&] { mk::try_jacobian(arm, q, double(Sections), J, &T); }), 0) << "jacobian";
  typename Arm::PoseDerivatives D;
  EXPECT_EQ(
      mk::test::count_allocations([&] { mk::try_pose_derivatives(arm, q, 1.0, D, &T, mk::JointFrame::before_offset); }),
      0)
      << "pose derivatives";
  long ik = 0;
  int converged = 0;
  for (int n = 0; n < 20; ++n) {  // cold starts, restarts included, and both methods
    mk::PositionOptions options;
    options.method = n % 2 == 0 ? mk::PositionMethod::damped_least_squares : mk::PositionMethod::pseudo_inverse;
    const auto start = mk::test::random_joints(arm, rng);
    ik +=
        mk::test::count_allocations([&] { converged += mk::solve_position(arm, target, start, options).ok() ? 1 : 0; });
  }
  EXPECT_EQ(ik, 0) << "position IK";
  EXPECT_GT(converged, 0);
  // The batch functions (batch/batch.hpp), single-threaded and on Workers built beforehand.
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
  EXPECT_EQ(mk::test::count_allocations(
                [&] { mk::batch_pose(arm, Q.data(), M, Sections - 0.5, poses.data(), status.data()); }),
            0)
      << "batch pose";
  EXPECT_EQ(mk::test::count_allocations([&] {
              mk::batch_jacobian(arm, Q.data(), M, double(Sections), jacobians.data(), status.data(), poses.data());
            }),
            0)
      << "batch Jacobian";
  EXPECT_EQ(mk::test::count_allocations(
                [&] { mk::batch_pose(workers, arm, Q.data(), M, double(Sections), poses.data(), status.data()); }),
            0)
      << "batch pose on 2 threads";
  EXPECT_EQ(mk::test::count_allocations([&] { mk::batch_jacobian(workers, arm, Q.data(), M, 1.0, jacobians.data()); }),
            0)
      << "batch Jacobian on 2 threads";
  EXPECT_EQ(mk::test::count_allocations([&] {
              mk::batch_solve_position(workers, arm, targets.data(), M, Q.data(), n, solved.data(), solutions.data());
            }),
            0)
      << "batch position IK on 2 threads";
  // The counter works: a vector allocates.
  EXPECT_GT(mk::test::count_allocations([] {
              std::vector<double> v(10);
              asm volatile("" : : "r"(v.data()));
            }),
            0);
}

// The counter itself: it must see both kinds of heap allocation, or every zero below means nothing.
TEST(NoAllocation, TheCounterSeesOperatorNewAndEigensOwnStorage) {
  EXPECT_EQ(mk::test::count_allocations([] {
              int* volatile p = new int(3);  // volatile: the compiler may elide a new and delete it sees through
              delete p;
            }),
            1);
  EXPECT_EQ(mk::test::count_allocations([] {
              Eigen::VectorXd x = Eigen::VectorXd::Ones(100);
              EXPECT_EQ(x.sum(), 100.0);
            }),
            1);
  EXPECT_EQ(mk::test::count_allocations([] {
              Eigen::Matrix4d m = Eigen::Matrix4d::Identity() * 2.0;
              (void)m;
            }),
            0);
}

TEST(NoAllocation, ModalThreeSections) { expect_allocation_free<mk::Modal<11>, 3>(); }
TEST(NoAllocation, ExactFourSections) { expect_allocation_free<mk::Exact, 4>(); }
TEST(NoAllocation, FullPrecisionOneSection) { expect_allocation_free<mk::ModalFull, 1>(); }
}  // namespace
