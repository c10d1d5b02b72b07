// Section kinds beside the paper's: the section transform through each kind's map, the 3-section tip
// pose and Jacobian, and cold-start pose IK, on seeded inputs inside each kind's feasible set. Names
// section_htm/<kind>/msf/<order>, arm_fk/<kind>/msf11, arm_jacobian/<kind>/msf11, ik_pose_cold/<kind>.
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench_inputs.hpp"
#include "modalkin/ik/pose.hpp"
#include "modalkin/paper/prototype.hpp"

namespace mk = modalkin;
using mk::bench::kInputs;

namespace {

constexpr double kPi = 3.14159265358979323846;

// One kind's section and a 3-section arm of it with the prototype's offsets.
template <class Kind>
struct Setup;
template <>
struct Setup<mk::Extensors> {
  static mk::SectionParametersd section() { return mk::paper::prototype_section<double>(); }
};
template <>
struct Setup<mk::ExtensibleBending> {
  static mk::ExtensibleBendingParametersd section() {
    return mk::ExtensibleBendingParametersd{}.with_max_bend(kPi / 2).with_length_range(0.10, 0.14);
  }
};
template <>
struct Setup<mk::InextensibleBending> {
  static mk::InextensibleBendingParametersd section() {
    return mk::InextensibleBendingParametersd{}.with_length(0.12).with_max_bend(kPi / 2);
  }
};
template <>
struct Setup<mk::TendonPairs> {
  static mk::TendonPairsParametersd section() {
    return mk::TendonPairsParametersd{}.with_length(0.12).with_radius(0.008).with_max_pull(0.012);
  }
};
template <>
struct Setup<mk::SegmentedExtensors> {
  static mk::SegmentedSectionParametersd section() {
    return mk::SegmentedSectionParametersd{}
        .with_rest_length(0.15)
        .with_radius(0.0125)
        .with_limits(0.0, 0.06)
        .with_segments(4);
  }
};

template <class Kind, class Model, int Sections = 3>
mk::Arm<double, Sections, Model, Kind> kind_arm() {
  typename mk::Arm<double, Sections, Model, Kind>::SectionList s;
  typename mk::Arm<double, Sections, Model, Kind>::OffsetList o;
  for (int k = 0; k < Sections; ++k) {
    s[k] = Setup<Kind>::section();
    o[k] = mk::paper::prototype_joint_offset<double>();
  }
  return mk::Arm<double, Sections, Model, Kind>(s, o);
}

template <class Arm>
std::vector<typename Arm::Joints> feasible_inputs(const Arm& arm, int count, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const typename Arm::Joints lo = mk::lower_limits(arm), hi = mk::upper_limits(arm);
  std::vector<typename Arm::Joints> inputs;
  while (static_cast<int>(inputs.size()) < count) {
    typename Arm::Joints q;
    for (int j = 0; j < arm.num_joints(); ++j) q[j] = lo[j] + u(rng) * (hi[j] - lo[j]);
    if (mk::within_limits(arm, q)) inputs.push_back(q);
  }
  return inputs;
}

template <class Kind, class Model>
void section_htm(benchmark::State& state) {
  const auto arm = kind_arm<Kind, Model, 1>();
  const auto inputs = feasible_inputs(arm, kInputs, 1);
  const auto section = Setup<Kind>::section();
  mk::ElementVector<double> e;
  int i = 0;
  for (auto _ : state) {
    Model::evaluate(Kind::configuration(section, inputs[i++ & (kInputs - 1)]), 1.0, e);
    benchmark::DoNotOptimize(e);
  }
}

template <class Kind, class Model>
void arm_fk(benchmark::State& state) {
  const auto arm = kind_arm<Kind, Model>();
  const auto inputs = feasible_inputs(arm, kInputs, 2);
  Eigen::Isometry3d T;
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(mk::try_pose(arm, inputs[i++ & (kInputs - 1)], 3.0, T));
    benchmark::DoNotOptimize(T);
  }
}

template <class Kind, class Model>
void arm_jacobian(benchmark::State& state) {
  const auto arm = kind_arm<Kind, Model>();
  using Arm = std::decay_t<decltype(arm)>;
  const auto inputs = feasible_inputs(arm, kInputs, 2);
  typename Arm::Jacobian J;
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(mk::try_jacobian(arm, inputs[i++ & (kInputs - 1)], 3.0, J));
    benchmark::DoNotOptimize(J);
  }
}

// 128 reachable poses (the arm's own, seeded), solved cold from the zero joints (projected).
template <class Arm>
void pose_cold(benchmark::State& state, const Arm& arm) {
  const auto qs = feasible_inputs(arm, 128, 3);
  std::vector<typename Arm::Transform, Eigen::aligned_allocator<typename Arm::Transform>> poses;
  for (const auto& q : qs) poses.push_back(mk::tip_pose(arm, q));
  int solved = 0;
  for (const auto& T : poses) solved += mk::solve_pose(arm, T, arm.zero_joints()).ok() ? 1 : 0;
  std::size_t i = 0;
  for (auto _ : state) {
    const auto r = mk::solve_pose(arm, poses[i], arm.zero_joints());
    benchmark::DoNotOptimize(r.q);
    i = (i + 1) % poses.size();
  }
  state.counters["success"] = solved / 128.0;
}

template <class Kind>
void register_kind() {
  const std::string name = Kind::name();
  benchmark::RegisterBenchmark(("section_htm/" + name + "/msf/11").c_str(), section_htm<Kind, mk::Modal<11>>);
  benchmark::RegisterBenchmark(
      ("section_htm/" + name + "/msf/" + std::to_string(mk::generated::msf_full_precision_order)).c_str(),
      section_htm<Kind, mk::ModalFull>);
  benchmark::RegisterBenchmark(("section_htm/" + name + "/exact").c_str(), section_htm<Kind, mk::Exact>);
  benchmark::RegisterBenchmark(("arm_fk/" + name + "/msf11").c_str(), arm_fk<Kind, mk::Modal<11>>);
  benchmark::RegisterBenchmark(("arm_jacobian/" + name + "/msf11").c_str(), arm_jacobian<Kind, mk::Modal<11>>);
}

const bool registered = [] {
  register_kind<mk::Extensors>();
  register_kind<mk::ExtensibleBending>();
  register_kind<mk::InextensibleBending>();
  register_kind<mk::TendonPairs>();
  register_kind<mk::SegmentedExtensors>();
  static const auto extensible = kind_arm<mk::ExtensibleBending, mk::Modal<11>>();
  static const auto inextensible = kind_arm<mk::InextensibleBending, mk::Modal<11>>();
  static const auto routed =
      mk::RoutedArm<mk::Arm<double, 3, mk::Modal<11>, mk::TendonPairs>>(kind_arm<mk::TendonPairs, mk::Modal<11>>());
  benchmark::RegisterBenchmark("ik_pose_cold/extensible_bending", pose_cold<std::decay_t<decltype(extensible)>>,
                               extensible);
  benchmark::RegisterBenchmark("ik_pose_cold/inextensible_bending", pose_cold<std::decay_t<decltype(inextensible)>>,
                               inextensible);
  benchmark::RegisterBenchmark("ik_pose_cold/tendon_pairs_routed", pose_cold<std::decay_t<decltype(routed)>>, routed);
  return true;
}();

}  // namespace
