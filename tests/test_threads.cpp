// Thread safety: arms and solvers hold no mutable shared state. IK on several threads sharing one arm
// gives, bit for bit, the single-threaded results.
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "modalkin/ik/pose.hpp"
#include "test_support.hpp"

namespace mk = modalkin;

namespace {

TEST(Threads, SharedArmGivesBitIdenticalResults) {
  const auto arm = mk::paper::prototype_arm<double, mk::Modal<11>>();
  using Arm = std::decay_t<decltype(arm)>;
  std::mt19937_64 rng(123);
  const int n = 200;
  std::vector<Arm::Transform> targets(n);
  std::vector<Arm::Joints> starts(n);
  for (int i = 0; i < n; ++i) {
    targets[i] = mk::tip_pose(arm, mk::test::random_joints(arm, rng));
    starts[i] = mk::test::random_joints(arm, rng);
  }
  mk::PoseOptions pose_options;
  pose_options.max_time = 10.0;  // a wall-time stop would differ between runs; evaluations bound it
  const auto solve = [&](int i, Arm::Joints& position_q, Arm::Joints& pose_q) {
    position_q = mk::solve_position(arm, Eigen::Vector3d(targets[i].translation()), starts[i]).q;
    pose_q = i % 4 == 0 ? mk::solve_pose(arm, targets[i], starts[i], pose_options).q : starts[i];
  };
  std::vector<Arm::Joints> ref_position(n), ref_pose(n);
  for (int i = 0; i < n; ++i) solve(i, ref_position[i], ref_pose[i]);

  const int threads = 4;
  std::vector<std::vector<Arm::Joints>> got_position(threads, std::vector<Arm::Joints>(n)),
      got_pose(threads, std::vector<Arm::Joints>(n));
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&, t] {
      for (int k = 0; k < n; ++k) {
        const int i = (k + 37 * t) % n;  // each thread in its own order
        solve(i, got_position[t][i], got_pose[t][i]);
      }
    });
  }
  for (auto& th : pool) th.join();
  for (int t = 0; t < threads; ++t)
    for (int i = 0; i < n; ++i) {
      ASSERT_EQ(got_position[t][i], ref_position[i]) << "thread " << t << " target " << i;
      ASSERT_EQ(got_pose[t][i], ref_pose[i]) << "thread " << t << " target " << i;
    }
}

}  // namespace
