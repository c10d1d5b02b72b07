// Forward kinematics and Jacobians: the section transform of every model and order (Figure 12),
// the 3-section tip pose, Jacobian and backbone, and the forward motions of section 5.2 (Table 4).
#include <cmath>

#include <benchmark/benchmark.h>

#include "bench_inputs.hpp"

namespace mk = modalkin;
using mk::bench::kInputs;

namespace {

template <class Model>
void section_htm(benchmark::State& state) {
  const auto section = mk::paper::prototype_section<double>();
  const auto& inputs = mk::bench::section_inputs();
  mk::ElementVector<double> e;
  int i = 0;
  for (auto _ : state) {
    mk::evaluate_extensor_section<Model>(section, inputs[i++ & (kInputs - 1)], 1.0, e);
    benchmark::DoNotOptimize(e);
  }
}

template <class Model>
void arm_fk(benchmark::State& state) {
  const auto arm = mk::paper::prototype_arm<double, Model>();
  const auto& inputs = mk::bench::arm_inputs();
  Eigen::Isometry3d T;
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(mk::try_pose(arm, inputs[i++ & (kInputs - 1)], 3.0, T));
    benchmark::DoNotOptimize(T);
  }
}

template <class Model>
void arm_jacobian(benchmark::State& state) {
  const auto arm = mk::paper::prototype_arm<double, Model>();
  const auto& inputs = mk::bench::arm_inputs();
  Eigen::Matrix<double, 6, 9> J;
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(mk::try_jacobian(arm, inputs[i++ & (kInputs - 1)], 3.0, J));
    benchmark::DoNotOptimize(J);
  }
}

template <class Model>
void backbone(benchmark::State& state) {
  const auto arm = mk::paper::prototype_arm<double, Model>();
  const auto& inputs = mk::bench::arm_inputs();
  Eigen::Isometry3d frames[100];
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(mk::try_backbone(arm, inputs[i++ & (kInputs - 1)], frames, 100));
    benchmark::DoNotOptimize(frames);
    benchmark::ClobberMemory();
  }
}

// Section 5.2, FK1: every actuator from 0 to l_max and back, straight all the way. FK2: actuator 3 of
// each section in the ratio 3:4:5 until l_33 = l_max (from the first step, the unbent arm excluded).
// One benchmark iteration is one step of the motion (the tip pose, as the paper times it);
// "nan_steps" counts the steps whose pose has a NaN.
constexpr int kSteps = 100;

Eigen::Matrix<double, 9, 1> fk1_joints(int step) {  // 0 -> l_max at step 50 -> 0
  const int half = kSteps / 2;
  return Eigen::Matrix<double, 9, 1>::Constant(0.06 * (step <= half ? step : kSteps - step) / half);
}

Eigen::Matrix<double, 9, 1> fk2_joints(int step) {
  const double s = double(step + 1) / kSteps;
  Eigen::Matrix<double, 9, 1> q = Eigen::Matrix<double, 9, 1>::Zero();
  q[2] = 0.06 * s * 3.0 / 5.0;
  q[5] = 0.06 * s * 4.0 / 5.0;
  q[8] = 0.06 * s;
  return q;
}

template <class Model, bool Straight>
void forward_motion(benchmark::State& state) {
  const auto arm = mk::paper::prototype_arm<double, Model>();
  std::vector<Eigen::Matrix<double, 9, 1>> path(kSteps);
  for (int k = 0; k < kSteps; ++k) path[static_cast<std::size_t>(k)] = Straight ? fk1_joints(k) : fk2_joints(k);
  Eigen::Isometry3d T;
  int nan_steps = 0;
  for (const auto& q : path) {
    mk::try_pose(arm, q, 3.0, T);
    nan_steps += T.matrix().allFinite() ? 0 : 1;
  }
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(mk::try_pose(arm, path[static_cast<std::size_t>(i)], 3.0, T));
    benchmark::DoNotOptimize(T);
    i = i + 1 == kSteps ? 0 : i + 1;
  }
  state.counters["nan_steps"] = nan_steps;
}

template <int... Orders>
void register_orders(std::integer_sequence<int, Orders...>) {
  (benchmark::RegisterBenchmark(("section_htm/msf/" + std::to_string(Orders + 1)).c_str(),
                                section_htm<mk::Modal<Orders + 1>>),
   ...);
}

template <class Model>
void register_arm(const std::string& name) {
  benchmark::RegisterBenchmark(("arm_fk/" + name).c_str(), arm_fk<Model>);
  benchmark::RegisterBenchmark(("arm_jacobian/" + name).c_str(), arm_jacobian<Model>);
  benchmark::RegisterBenchmark(("backbone/" + name).c_str(), backbone<Model>);
  benchmark::RegisterBenchmark(("fk1_straight/" + name).c_str(), forward_motion<Model, true>);
  benchmark::RegisterBenchmark(("fk2_bending/" + name).c_str(), forward_motion<Model, false>);
}

const bool registered = [] {
  benchmark::RegisterBenchmark("section_htm/cp", section_htm<mk::CurveParametric>);
  benchmark::RegisterBenchmark("section_htm/exact", section_htm<mk::Exact>);
  register_orders(std::make_integer_sequence<int, 15>{});
  benchmark::RegisterBenchmark(("section_htm/msf/" + std::to_string(mk::generated::msf_full_precision_order)).c_str(),
                               section_htm<mk::ModalFull>);
  register_arm<mk::CurveParametric>("cp");
  register_arm<mk::Exact>("exact");
  register_arm<mk::Modal<11>>("msf11");
  register_arm<mk::ModalFull>("msf" + std::to_string(mk::generated::msf_full_precision_order));
  return true;
}();

}  // namespace
