// Batch evaluation (batch/batch.hpp): one benchmark iteration is a whole batch; the "configurations"
// counter is its size, and report.py divides by it for the time per configuration. The threaded
// variants share the rows among 2 threads (Workers) and are timed in wall time.
#include <cstddef>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "modalkin/batch/batch.hpp"
#include "modalkin/modalkin.hpp"
#include "modalkin/paper/prototype.hpp"

namespace mk = modalkin;

namespace {

// Not a power of two: element-major arrays of 2^k rows put all their streams in the same L1 sets.
constexpr std::size_t kBatch = 4000;

std::vector<double> uniform_rows(std::size_t rows, int width, double hi, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, hi);
  std::vector<double> v(rows * static_cast<std::size_t>(width));
  for (double& x : v) x = u(rng);
  return v;
}

void set_counters(benchmark::State& state, std::size_t rows) {
  state.counters["configurations"] = static_cast<double>(rows);
}

// The threaded runs: 10^5 rows (waking a thread costs tens of microseconds on these machines), on 1
// and 2 threads of a Workers, the same code path: their ratio is the scaling.
constexpr std::size_t kLarge = 100000;
template <unsigned Threads>
mk::Workers& workers() {
  static mk::Workers w(Threads);
  return w;
}

template <class Model>
void batch_section_htm(benchmark::State& state) {
  const auto arm = mk::Arm<double, 1, Model>({mk::paper::prototype_section<double>()});
  const std::vector<double> Q = uniform_rows(kBatch, 3, 0.06, 1);
  std::vector<double> poses(16 * kBatch);
  std::vector<mk::Status> status(kBatch);
  for (auto _ : state) {
    benchmark::DoNotOptimize(mk::batch_pose(arm, Q.data(), kBatch, 1.0, poses.data(), status.data()));
    benchmark::ClobberMemory();
  }
  set_counters(state, kBatch);
}

enum class Run { rows, elements, one_thread, two_threads };

template <Run How>
constexpr std::size_t rows_of() {
  return How == Run::one_thread || How == Run::two_threads ? kLarge : kBatch;
}
template <Run How>
mk::Workers& workers_of() {
  return How == Run::two_threads ? workers<2>() : workers<1>();
}

template <class Model, Run How>
void batch_arm_fk(benchmark::State& state) {
  const auto arm = mk::paper::prototype_arm<double, Model>();
  constexpr std::size_t M = rows_of<How>();
  const std::vector<double> Q = uniform_rows(M, 9, 0.06, 2);
  std::vector<double> poses(16 * M);
  std::vector<mk::Status> status(M);
  using In = mk::BatchArray<const double>;
  using Out = mk::BatchArray<double>;
  for (auto _ : state) {
    if constexpr (How == Run::one_thread || How == Run::two_threads) {
      benchmark::DoNotOptimize(mk::batch_pose(workers_of<How>(), arm, Q.data(), M, 3.0, poses.data(), status.data()));
    } else if constexpr (How == Run::elements) {
      benchmark::DoNotOptimize(mk::batch_pose(arm, In::elements(Q.data(), kBatch), kBatch, 3.0,
                                              Out::elements(poses.data(), kBatch), status.data()));
    } else {
      benchmark::DoNotOptimize(mk::batch_pose(arm, Q.data(), kBatch, 3.0, poses.data(), status.data()));
    }
    benchmark::ClobberMemory();
  }
  set_counters(state, M);
}

template <class Model, Run How>
void batch_arm_jacobian(benchmark::State& state) {
  const auto arm = mk::paper::prototype_arm<double, Model>();
  constexpr std::size_t M = rows_of<How>();
  const std::vector<double> Q = uniform_rows(M, 9, 0.06, 3);
  std::vector<double> J(54 * M);
  std::vector<mk::Status> status(M);
  using In = mk::BatchArray<const double>;
  using Out = mk::BatchArray<double>;
  for (auto _ : state) {
    if constexpr (How == Run::one_thread || How == Run::two_threads) {
      benchmark::DoNotOptimize(mk::batch_jacobian(workers_of<How>(), arm, Q.data(), M, 3.0, J.data(), status.data()));
    } else if constexpr (How == Run::elements) {
      benchmark::DoNotOptimize(mk::batch_jacobian(arm, In::elements(Q.data(), kBatch), kBatch, 3.0,
                                                  Out::elements(J.data(), kBatch), status.data()));
    } else {
      benchmark::DoNotOptimize(mk::batch_jacobian(arm, Q.data(), kBatch, 3.0, J.data(), status.data()));
    }
    benchmark::ClobberMemory();
  }
  set_counters(state, M);
}

// Cold position solves of reachable targets (tips of random configurations), from the zero start.
template <class Model, Run How>
void batch_ik_position(benchmark::State& state) {
  constexpr std::size_t kTargets = 256;
  const auto arm = mk::paper::prototype_arm<double, Model>();
  const std::vector<double> Qt = uniform_rows(kTargets, 9, 0.06, 4);
  std::vector<double> poses(16 * kTargets), targets(3 * kTargets);
  mk::batch_pose(arm, Qt.data(), kTargets, 3.0, poses.data());
  for (std::size_t r = 0; r < kTargets; ++r)
    for (int i = 0; i < 3; ++i) targets[3 * r + i] = poses[16 * r + 4 * i + 3];
  const std::vector<double> q0(9, 0.0);
  std::vector<double> Q(9 * kTargets);
  std::vector<mk::BatchSolution> solutions(kTargets);
  std::size_t converged = 0;
  for (auto _ : state) {
    if constexpr (How == Run::one_thread || How == Run::two_threads) {
      converged = mk::batch_solve_position(workers_of<How>(), arm, targets.data(), kTargets, q0.data(), 0, Q.data(),
                                           solutions.data());
    } else {
      converged = mk::batch_solve_position(arm, targets.data(), kTargets, q0.data(), 0, Q.data(), solutions.data());
    }
    benchmark::ClobberMemory();
  }
  set_counters(state, kTargets);
  state.counters["success"] = static_cast<double>(converged) / kTargets;
}

const bool registered = [] {
  benchmark::RegisterBenchmark("batch_section_htm/msf11", batch_section_htm<mk::Modal<11>>);
  benchmark::RegisterBenchmark("batch_section_htm/exact", batch_section_htm<mk::Exact>);
  benchmark::RegisterBenchmark("batch_arm_fk/msf11", batch_arm_fk<mk::Modal<11>, Run::rows>);
  benchmark::RegisterBenchmark("batch_arm_fk/msf11/elements", batch_arm_fk<mk::Modal<11>, Run::elements>);
  benchmark::RegisterBenchmark("batch_arm_fk/msf38", batch_arm_fk<mk::ModalFull, Run::rows>);
  benchmark::RegisterBenchmark("batch_arm_fk/exact", batch_arm_fk<mk::Exact, Run::rows>);
  benchmark::RegisterBenchmark("batch_arm_jacobian/msf11", batch_arm_jacobian<mk::Modal<11>, Run::rows>);
  benchmark::RegisterBenchmark("batch_arm_jacobian/msf11/elements", batch_arm_jacobian<mk::Modal<11>, Run::elements>);
  benchmark::RegisterBenchmark("batch_ik_position/msf11", batch_ik_position<mk::Modal<11>, Run::rows>);
  benchmark::RegisterBenchmark("batch_arm_fk/msf11/threads:1", batch_arm_fk<mk::Modal<11>, Run::one_thread>)
      ->UseRealTime();
  benchmark::RegisterBenchmark("batch_arm_fk/msf11/threads:2", batch_arm_fk<mk::Modal<11>, Run::two_threads>)
      ->UseRealTime();
  benchmark::RegisterBenchmark("batch_arm_jacobian/msf11/threads:1", batch_arm_jacobian<mk::Modal<11>, Run::one_thread>)
      ->UseRealTime();
  benchmark::RegisterBenchmark("batch_arm_jacobian/msf11/threads:2",
                               batch_arm_jacobian<mk::Modal<11>, Run::two_threads>)
      ->UseRealTime();
  benchmark::RegisterBenchmark("batch_ik_position/msf11/threads:1", batch_ik_position<mk::Modal<11>, Run::one_thread>)
      ->UseRealTime();
  benchmark::RegisterBenchmark("batch_ik_position/msf11/threads:2", batch_ik_position<mk::Modal<11>, Run::two_threads>)
      ->UseRealTime();
  return true;
}();

}  // namespace
