// Many configurations at once: a runtime-sized arm (its section count read at start-up), 10^5 random
// configurations through the batch pose and Jacobian on SIMD lanes and two threads, and 256 IK targets
// solved in one call. Each row is the scalar function's result; the threads change no bit.
#include <chrono>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "example_support.hpp"
#include "modalkin/batch/batch.hpp"
#include "modalkin/modalkin.hpp"
#include "modalkin/paper/prototype.hpp"

namespace mk = modalkin;
using Arm = mk::Arm<double, Eigen::Dynamic, mk::Modal<11>>;

int main(int argc, char** argv) {
  const auto args = example::parse(argc, argv);
  const Arm arm = mk::paper::prototype_arm_dynamic<double, mk::Modal<11>>(4);  // 4 sections, chosen at run time
  const std::size_t n = static_cast<std::size_t>(arm.num_joints());
  const std::size_t M = args.short_run ? 4000 : 100000;

  // The configurations, one per row (numpy's C order), uniform in the limits.
  std::mt19937_64 rng(3);
  const Arm::Joints lower = mk::lower_limits(arm), upper = mk::upper_limits(arm);
  std::vector<double> Q(n * M);
  for (std::size_t r = 0; r < M; ++r)
    for (std::size_t j = 0; j < n; ++j) {
      const double u = double(rng() >> 11) * 0x1.0p-53;
      Q[n * r + j] = lower[Eigen::Index(j)] + u * (upper[Eigen::Index(j)] - lower[Eigen::Index(j)]);
    }

  std::vector<double> poses(16 * M), jacobians(6 * n * M), threaded(16 * M);
  std::vector<mk::Status> status(M);
  mk::Workers workers(2);  // started once, reused by every call
  const auto started = std::chrono::steady_clock::now();
  const std::size_t ok = mk::batch_pose(arm, Q.data(), M, 4.0, poses.data(), status.data());
  const double pose_ns =
      std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - started).count() / M;
  mk::batch_pose(workers, arm, Q.data(), M, 4.0, threaded.data());
  mk::batch_jacobian(workers, arm, Q.data(), M, 4.0, jacobians.data(), status.data());

  // Every row against the scalar call, with a workspace so that the loop allocates nothing.
  mk::Workspace<Arm> workspace(arm);
  Arm::Transform T;
  Arm::Joints q(arm.num_joints());
  double worst = 0;
  for (std::size_t r = 0; r < M; ++r) {
    for (std::size_t j = 0; j < n; ++j) q[Eigen::Index(j)] = Q[n * r + j];
    mk::try_pose(arm, workspace, q, 4.0, T);
    for (int i = 0; i < 3; ++i) worst = std::max(worst, std::abs(T.translation()[i] - poses[16 * r + 4 * i + 3]));
  }

  // Position IK for 256 targets in one call: reachable ones (tips of random configurations), one start.
  const std::size_t targets_count = 256;
  std::vector<double> targets(3 * targets_count), solved(n * targets_count);
  for (std::size_t r = 0; r < targets_count; ++r)
    for (int i = 0; i < 3; ++i) targets[3 * r + std::size_t(i)] = poses[16 * r + 4 * std::size_t(i) + 3];
  const Arm::Joints start = arm.zero_joints();
  std::vector<mk::BatchSolution> solutions(targets_count);
  const std::size_t converged = mk::batch_solve_position(workers, arm, targets.data(), targets_count, start.data(), 0,
                                                         solved.data(), solutions.data());

  example::Csv csv(args.out / "batch.csv", "row,x,y,z");
  for (std::size_t r = 0; r < M; r += M / 1000) {
    std::fprintf(csv.get(), "%zu,%.9f,%.9f,%.9f\n", r, poses[16 * r + 3], poses[16 * r + 7], poses[16 * r + 11]);
  }
  const bool ok_all = ok == M && threaded == poses && worst <= 2e-15 && converged == targets_count;
  return example::verdict("batch", ok_all,
                          std::to_string(M) + " poses (" + std::to_string(pose_ns) +
                              " ns each), threads bit-identical, " + "worst row against the scalar call " +
                              example::sci(worst) + " m; " + std::to_string(converged) + "/" +
                              std::to_string(targets_count) + " IK targets converged");
}
