// Shape sensing at a tracker's rate: the paper's prototype (msf11, 3 sections) read from its three tip
// frames with 0.2 mm / 0.2 degree noise, warm (the previous frame's estimate given, as in a time
// series) and cold (closed-form start alone), beside one tip Jacobian of the same arm in the same
// run (a fit costs a few dozen). Names sensing/prototype/msf11/{warm,cold,jacobian}.
#include <cmath>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench_inputs.hpp"
#include "modalkin/paper/prototype.hpp"
#include "modalkin/sensing/shape_sensing.hpp"

namespace mk = modalkin;

namespace {

using Arm = mk::Arm<double, 3, mk::Modal<11>>;

struct Recording {
  std::vector<mk::Observationsd> frames;
  std::vector<Arm::Joints> truth;
};

const Recording& recording() {
  static const Recording r = [] {
    const Arm arm = mk::paper::prototype_arm<double, mk::Modal<11>>();
    std::mt19937_64 rng(17);
    std::normal_distribution<double> noise(0.0, 1.0);
    Recording out;
    for (int i = 0; i < 64; ++i) {
      const Arm::Joints q = mk::bench::arm_inputs()[static_cast<std::size_t>(i)];
      mk::Observationsd o;
      for (int k = 1; k <= 3; ++k) {
        Eigen::Isometry3d T = mk::pose(arm, q, double(k), mk::JointFrame::before_offset);
        T.translation() += 2e-4 * Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
        const Eigen::Vector3d w =
            (0.2 * 3.14159265358979323846 / 180) * Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
        T.linear() = T.linear() * Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
        o.frames.push_back({double(k), T, Eigen::Isometry3d::Identity()});
      }
      out.frames.push_back(o);
      out.truth.push_back(q);
    }
    return out;
  }();
  return r;
}

void sensing(benchmark::State& state, bool warm) {
  const Arm arm = mk::paper::prototype_arm<double, mk::Modal<11>>();
  const Recording& r = recording();
  mk::SensingWorkspace<Arm> ws(arm);
  mk::ShapeEstimateOf<Arm> estimate;
  std::size_t i = 0, failed = 0;
  for (auto _ : state) {
    const std::size_t k = i++ & 63;
    const Arm::Joints previous = r.truth[k] + Arm::Joints::Constant(1e-4);  // the last frame's reading, about
    const mk::SensingStatus s = mk::try_estimate_shape(arm, ws, r.frames[k], warm ? &previous : nullptr, estimate);
    failed += s != mk::SensingStatus::ok;
    benchmark::DoNotOptimize(estimate.q.data());
  }
  state.counters["not_ok"] = benchmark::Counter(double(failed), benchmark::Counter::kAvgIterations);
}

void tip_jacobian(benchmark::State& state) {
  const Arm arm = mk::paper::prototype_arm<double, mk::Modal<11>>();
  mk::Workspace<Arm> ws(arm);
  Arm::Jacobian J;
  std::size_t i = 0;
  for (auto _ : state) {
    mk::try_jacobian(arm, ws, recording().truth[i++ & 63], 3.0, J);
    benchmark::DoNotOptimize(J.data());
  }
}

}  // namespace

BENCHMARK(tip_jacobian)->Name("sensing/prototype/msf11/jacobian");
BENCHMARK_CAPTURE(sensing, prototype / msf11 / warm, true)->Name("sensing/prototype/msf11/warm");
BENCHMARK_CAPTURE(sensing, prototype / msf11 / cold, false)->Name("sensing/prototype/msf11/cold");
