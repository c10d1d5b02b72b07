// Inverse kinematics: the paper's tracking problems (sections 5.3-5.4, Table 4 and Figure 18) and
// cold-started position and pose IK. One benchmark iteration is one solved point; "success" is the
// fraction of points solved to tolerance, measured once before timing.
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench_inputs.hpp"
#include "modalkin/ik/pose.hpp"
#include "modalkin/paper/prototype.hpp"
#include "modalkin/paper/scenarios.hpp"

namespace mk = modalkin;

namespace {

using Joints9 = Eigen::Matrix<double, 9, 1>;

Joints9 seeded_start() {  // the paper starts its tracking from a random point
  std::mt19937_64 rng(18);
  std::uniform_real_distribution<double> u(0.0, 0.06);
  Joints9 q;
  for (int j = 0; j < 9; ++j) q[j] = u(rng);
  return q;
}

// Position tracking: warm-started from the previous point, from the seeded start at each pass.
template <class Model>
void ik1_tracking(benchmark::State& state, Eigen::Vector3d (*trajectory)(double)) {
  const auto arm = mk::paper::prototype_arm<double, Model>();
  std::vector<Eigen::Vector3d> targets;
  for (double t : mk::paper::samples(100)) targets.push_back(trajectory(t));
  const mk::PositionOptions options;
  int solved = 0;
  Joints9 q = seeded_start();
  for (const auto& p : targets) {
    const auto r = mk::solve_position(arm, p, q, options);
    solved += r.ok() ? 1 : 0;
    q = r.q;
  }
  std::size_t i = 0;
  q = seeded_start();
  for (auto _ : state) {
    if (i == 0) q = seeded_start();
    const auto r = mk::solve_position(arm, targets[i], q, options);
    benchmark::DoNotOptimize(r.q);
    q = r.q;
    i = (i + 1) % targets.size();
  }
  state.counters["success"] = solved / 100.0;
}

// Section 5.4: the line at the three fixed orientations of Figure 19 (a)-(c) and the orientation sweep
// at a fixed point (d), 25 points each, warm-started, no restarts (a tracking controller's setting).
struct PoseTarget {
  Eigen::Vector3d p;
  Eigen::Matrix3d R;
};

std::vector<PoseTarget> section54_targets() {
  std::vector<PoseTarget> targets;
  for (const auto& zxz : mk::paper::line_orientations())
    for (double t : mk::paper::samples(25)) targets.push_back({mk::paper::line_point(t), mk::rotation_from_zxz(zxz)});
  for (double t : mk::paper::samples(25))
    targets.push_back({mk::paper::sweep_position(), mk::rotation_from_zxz(mk::paper::sweep_orientation(t))});
  return targets;
}

mk::PoseOptions tracking_pose_options() {
  mk::PoseOptions o;
  o.restarts = 0;
  o.max_time = 0.01;
  return o;
}

template <class Model>
void ik2_orientation(benchmark::State& state) {
  const auto arm = mk::paper::prototype_arm<double, Model>();
  const auto targets = section54_targets();
  const auto options = tracking_pose_options();
  int solved = 0;
  Joints9 q = seeded_start();
  for (std::size_t k = 0; k < targets.size(); ++k) {
    if (k % 25 == 0) q = seeded_start();
    const auto r = mk::solve_pose(arm, targets[k].p, targets[k].R, q, options);
    solved += r.ok() ? 1 : 0;
    q = r.q;
  }
  std::size_t i = 0;
  for (auto _ : state) {
    if (i % 25 == 0) q = seeded_start();
    const auto r = mk::solve_pose(arm, targets[i].p, targets[i].R, q, options);
    benchmark::DoNotOptimize(r.q);
    q = r.q;
    i = (i + 1) % targets.size();
  }
  state.counters["success"] = double(solved) / double(targets.size());
}

// IK2 as Table 4 defines it (section 5.1): the tracking of Figure 19 (a), the line at
// zxz = (-pi/3, -pi/6, pi/3), 25 points warm-started from the seeded random start, on the prototype
// with a given joint offset (eq. 22's pi/3, or none: the reading under which line (a) is reachable,
// README). The solver's default options, restarts included: without them the first point, from the
// random start, can end in a local minimum that every warm start after it inherits.
template <class Model>
void ik2_line_a(benchmark::State& state, double joint_offset_angle) {
  const auto arm = mk::paper::prototype_arm<double, Model>(joint_offset_angle);
  const Eigen::Matrix3d R = mk::rotation_from_zxz(mk::paper::line_orientations()[0]);
  std::vector<Eigen::Vector3d> targets;
  for (double t : mk::paper::samples(25)) targets.push_back(mk::paper::line_point(t));
  const mk::PoseOptions options;
  int solved = 0;
  Joints9 q = seeded_start();
  for (const auto& p : targets) {
    const auto r = mk::solve_pose(arm, p, R, q, options);
    solved += r.ok() ? 1 : 0;
    q = r.q;
  }
  std::size_t i = 0;
  for (auto _ : state) {
    if (i == 0) q = seeded_start();
    const auto r = mk::solve_pose(arm, targets[i], R, q, options);
    benchmark::DoNotOptimize(r.q);
    q = r.q;
    i = (i + 1) % targets.size();
  }
  state.counters["success"] = double(solved) / double(targets.size());
}

// Reachable targets: forward kinematics of seeded random q, solved from q = 0.
template <class Model>
std::vector<Eigen::Isometry3d> reachable_poses(int n) {
  const auto arm = mk::paper::prototype_arm<double, Model>();
  const auto exact = mk::paper::prototype_arm<double, mk::Exact>();
  std::vector<Eigen::Isometry3d> poses;
  for (int k = 0; k < n; ++k) {
    const auto& q = mk::bench::arm_inputs()[static_cast<std::size_t>(k)];
    Eigen::Isometry3d T;
    if (mk::try_pose(arm, q, 3.0, T) != mk::Status::ok || !T.matrix().allFinite()) T = mk::tip_pose(exact, q);
    poses.push_back(T);
  }
  return poses;
}

template <class Model>
void ik_position_cold(benchmark::State& state) {
  const auto arm = mk::paper::prototype_arm<double, Model>();
  const auto poses = reachable_poses<Model>(256);
  int solved = 0;
  for (const auto& T : poses) solved += mk::solve_position(arm, Eigen::Vector3d(T.translation()), Joints9::Zero()).ok();
  std::size_t i = 0;
  for (auto _ : state) {
    const auto r = mk::solve_position(arm, Eigen::Vector3d(poses[i].translation()), Joints9::Zero());
    benchmark::DoNotOptimize(r.q);
    i = (i + 1) % poses.size();
  }
  state.counters["success"] = solved / 256.0;
}

void ik_pose_cold(benchmark::State& state, mk::PoseAlgorithm algorithm) {
  const auto arm = mk::paper::prototype_arm<double, mk::Modal<11>>();
  const auto poses = reachable_poses<mk::Modal<11>>(128);
  mk::PoseOptions options;
  options.algorithm = algorithm;
  int solved = 0, restarts = 0;
  for (const auto& T : poses) {
    const auto r = mk::solve_pose(arm, T, Joints9::Zero(), options);
    solved += r.ok() ? 1 : 0;
    restarts += r.restarts;
  }
  std::size_t i = 0;
  for (auto _ : state) {
    const auto r = mk::solve_pose(arm, poses[i], Joints9::Zero(), options);
    benchmark::DoNotOptimize(r.q);
    i = (i + 1) % poses.size();
  }
  state.counters["success"] = solved / 128.0;
  state.counters["restarts_per_solve"] = restarts / 128.0;
}

template <class Model>
void register_model(const std::string& name) {
  benchmark::RegisterBenchmark(("ik1_spiral/" + name).c_str(), ik1_tracking<Model>, &mk::paper::spiral_point);
  benchmark::RegisterBenchmark(("ik1_arc/" + name).c_str(), ik1_tracking<Model>, &mk::paper::arc_point);
  benchmark::RegisterBenchmark(("ik2_orientation/" + name).c_str(), ik2_orientation<Model>);
  benchmark::RegisterBenchmark(("ik2_line_a/" + name).c_str(), ik2_line_a<Model>,
                               mk::paper::kPrototypeJointOffsetAngle);
  benchmark::RegisterBenchmark(("ik2_line_a_no_offset/" + name).c_str(), ik2_line_a<Model>, 0.0);
  benchmark::RegisterBenchmark(("ik_position_cold/" + name).c_str(), ik_position_cold<Model>);
}

const bool registered = [] {
  register_model<mk::CurveParametric>("cp");
  register_model<mk::Exact>("exact");
  register_model<mk::Modal<11>>("msf11");
  register_model<mk::ModalFull>("msf" + std::to_string(mk::generated::msf_full_precision_order));
  benchmark::RegisterBenchmark("ik_pose_cold/lbfgs", ik_pose_cold, mk::PoseAlgorithm::lbfgs);
  benchmark::RegisterBenchmark("ik_pose_cold/slsqp", ik_pose_cold, mk::PoseAlgorithm::slsqp);
  benchmark::RegisterBenchmark("ik_pose_cold/mma", ik_pose_cold, mk::PoseAlgorithm::mma);
  return true;
}();

}  // namespace
