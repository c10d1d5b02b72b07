// The modal dynamics' cost (docs/dynamics.md), compared as ratios to section_htm/cp in the same run:
//   mass_matrix/<kind>/<model>/<N>, bias_forces/..., forward_dynamics/..., inverse_dynamics/...
//     for the prototype's extensors at N = 3 sections (compile-time count) and at 3, 6 and 12 with a
//     runtime count (".../dynamic/<N>": the slope in N), and for every other kind at 3 sections;
//   forward_dynamics_derivatives/extensors/{msf11,exact}/3: a with da/dq, da/dv, da/dtau;
//   step/<integrator>/extensors/msf11/3 and .../dynamic/<N> at 3, 6 and 12, and
//     simulated_second/<integrator>/... (1000 steps of 1 ms);
//   rollouts/extensors/msf11/3 on 1 and 2 threads: independent rollouts, each thread its own workspace.

#include <benchmark/benchmark.h>

#include <random>
#include <string>
#include <vector>

#include "modalkin/dynamics/dynamics.hpp"
#include "modalkin/modalkin.hpp"
#include "modalkin/paper/prototype.hpp"
#include "modalkin/paper/prototype_dynamics.hpp"

namespace mk = modalkin;

namespace {

constexpr int kInputs = 64;

// Seeded states inside the limits, velocities of a few ranges per second.
template <class A>
std::vector<typename A::Joints> states(const mk::ArmDynamics<A>& dyn, double scale, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<typename A::Joints> out;
  for (int i = 0; i < kInputs; ++i) {
    typename A::Joints x(dyn.num_joints());
    for (int j = 0; j < x.size(); ++j) {
      const double lo = dyn.lower_limits()[j], hi = dyn.upper_limits()[j];
      x[j] = scale == 0 ? lo + u(rng) * (hi - lo) : scale * (u(rng) - 0.5) * (hi - lo);
    }
    out.push_back(x);
  }
  return out;
}

template <class A>
mk::ArmDynamics<A> dynamics_of(const A& arm) {
  typename mk::ArmDynamics<A>::PhysicsList physics{};
  if constexpr (A::kSections == Eigen::Dynamic) physics.resize(static_cast<std::size_t>(arm.num_sections()));
  for (int k = 0; k < arm.num_sections(); ++k) {
    physics[k] = typename mk::ArmDynamics<A>::Physics{}
                     .with_mass(0.05)
                     .with_disc_inertia(0.0125)
                     .with_bending_stiffness(mk::paper::kPrototypeBendingStiffness)
                     .with_joint_stiffness(700)
                     .with_joint_damping(15)
                     .with_limit_stiffness(1e6);
  }
  return mk::ArmDynamics<A>(arm, physics);
}

enum class Call { mass_matrix, bias_forces, forward_dynamics, inverse_dynamics };

template <class A>
void run_call(benchmark::State& state, const A& arm, Call call) {
  const auto dyn = dynamics_of(arm);
  mk::DynamicsWorkspace<A> ws(dyn);
  const auto q = states(dyn, 0, 1), v = states(dyn, 4, 2), f = states(dyn, 200, 3);
  typename mk::DynamicsWorkspace<A>::MassMatrix M(dyn.num_joints(), dyn.num_joints());
  typename A::Joints out(dyn.num_joints());
  int i = 0;
  for (auto _ : state) {
    const int k = i++ & (kInputs - 1);
    switch (call) {
      case Call::mass_matrix: benchmark::DoNotOptimize(mk::try_mass_matrix(dyn, ws, q[k], M)); break;
      case Call::bias_forces: benchmark::DoNotOptimize(mk::try_bias_forces(dyn, ws, q[k], v[k], out)); break;
      case Call::forward_dynamics:
        benchmark::DoNotOptimize(mk::try_forward_dynamics(dyn, ws, q[k], v[k], f[k], out));
        break;
      case Call::inverse_dynamics:
        benchmark::DoNotOptimize(mk::try_inverse_dynamics(dyn, ws, q[k], v[k], f[k], out));
        break;
    }
    benchmark::ClobberMemory();
  }
}

// a = FD(q, v, tau) with da/dq, da/dv and da/dtau (dynamics/derivatives.hpp).
template <class A>
void run_derivatives(benchmark::State& state, const A& arm) {
  const auto dyn = dynamics_of(arm);
  mk::DerivativeWorkspace<A> dws(dyn);
  const auto q = states(dyn, 0, 1), v = states(dyn, 4, 2), f = states(dyn, 200, 3);
  typename mk::DynamicsWorkspace<A>::MassMatrix dq(dyn.num_joints(), dyn.num_joints()), dv = dq, dtau = dq;
  typename A::Joints a(dyn.num_joints());
  int i = 0;
  for (auto _ : state) {
    const int k = i++ & (kInputs - 1);
    benchmark::DoNotOptimize(mk::try_forward_dynamics_derivatives(dyn, dws, q[k], v[k], f[k], a, dq, dv, dtau));
    benchmark::ClobberMemory();
  }
}

// One step, or a simulated second (1000 steps of 1 ms), from a bent pose under gravity.
template <class A>
void run_steps(benchmark::State& state, const A& arm, mk::Integrator integrator, int steps, double dt) {
  const auto dyn = dynamics_of(arm);
  mk::DynamicsWorkspace<A> ws(dyn);
  const auto start = states(dyn, 0, 4);
  typename A::Joints q = start[0], v = A::Joints::Zero(dyn.num_joints());
  const typename A::Joints tau = A::Joints::Constant(dyn.num_joints(), 21.0);
  int i = 0;
  for (auto _ : state) {
    if (steps > 1) {
      q = start[static_cast<std::size_t>(i++ & (kInputs - 1))];
      v.setZero();
    }
    for (int s = 0; s < steps; ++s) benchmark::DoNotOptimize(mk::try_step(dyn, ws, q, v, tau, dt, integrator));
    if (!q.allFinite() || q.cwiseAbs().maxCoeff() > 1) {  // keep a single-step run in range
      q = start[0];
      v.setZero();
    }
  }
}

const char* name_of(Call c) {
  switch (c) {
    case Call::mass_matrix: return "mass_matrix";
    case Call::bias_forces: return "bias_forces";
    case Call::forward_dynamics: return "forward_dynamics";
    case Call::inverse_dynamics: return "inverse_dynamics";
  }
  return "?";
}

template <class Kind, class Params>
mk::Arm<double, 3, mk::Modal<11>, Kind> three_of(const Params& p) {
  return mk::Arm<double, 3, mk::Modal<11>, Kind>({p, p, p});
}

const bool registered = [] {
  for (const Call c : {Call::mass_matrix, Call::bias_forces, Call::forward_dynamics, Call::inverse_dynamics}) {
    const std::string call = name_of(c);
    benchmark::RegisterBenchmark((call + "/extensors/msf11/3").c_str(), [c](benchmark::State& s) {
      run_call(s, mk::paper::prototype_arm<double, mk::Modal<11>>(), c);
    });
    benchmark::RegisterBenchmark((call + "/extensors/exact/3").c_str(), [c](benchmark::State& s) {
      run_call(s, mk::paper::prototype_arm<double, mk::Exact>(), c);
    });
    for (const int n : {3, 6, 12}) {
      benchmark::RegisterBenchmark(
          (call + "/extensors/msf11/dynamic/" + std::to_string(n)).c_str(),
          [c, n](benchmark::State& s) { run_call(s, mk::paper::prototype_arm_dynamic<double, mk::Modal<11>>(n), c); });
    }
  }
  constexpr double pi = 3.14159265358979323846;
  benchmark::RegisterBenchmark("forward_dynamics/tendon_pairs/msf11/3", [](benchmark::State& s) {
    run_call(s,
             three_of<mk::TendonPairs>(
                 mk::TendonPairsParametersd{}.with_length(0.12).with_radius(0.008).with_max_pull(0.012)),
             Call::forward_dynamics);
  });
  benchmark::RegisterBenchmark("forward_dynamics/extensible_bending/msf11/3", [](benchmark::State& s) {
    run_call(s,
             three_of<mk::ExtensibleBending>(
                 mk::ExtensibleBendingParametersd{}.with_max_bend(pi / 2).with_length_range(0.1, 0.14)),
             Call::forward_dynamics);
  });
  benchmark::RegisterBenchmark("forward_dynamics/inextensible_bending/msf11/3", [](benchmark::State& s) {
    run_call(
        s,
        three_of<mk::InextensibleBending>(mk::InextensibleBendingParametersd{}.with_length(0.12).with_max_bend(pi / 2)),
        Call::forward_dynamics);
  });
  benchmark::RegisterBenchmark("forward_dynamics/segmented_extensors/msf11/3", [](benchmark::State& s) {
    run_call(s,
             three_of<mk::SegmentedExtensors>(mk::SegmentedSectionParametersd{}
                                                  .with_rest_length(0.15)
                                                  .with_radius(0.0125)
                                                  .with_limits(0, 0.06)
                                                  .with_segments(3)),
             Call::forward_dynamics);
  });
  benchmark::RegisterBenchmark("forward_dynamics_derivatives/extensors/msf11/3", [](benchmark::State& s) {
    run_derivatives(s, mk::paper::prototype_arm<double, mk::Modal<11>>());
  });
  benchmark::RegisterBenchmark("forward_dynamics_derivatives/extensors/exact/3", [](benchmark::State& s) {
    run_derivatives(s, mk::paper::prototype_arm<double, mk::Exact>());
  });
  for (const auto integrator :
       {mk::Integrator::semi_implicit_euler, mk::Integrator::rk4, mk::Integrator::implicit_midpoint}) {
    const std::string name = mk::to_string(integrator);
    benchmark::RegisterBenchmark(("step/" + name + "/extensors/msf11/3").c_str(), [integrator](benchmark::State& s) {
      run_steps(s, mk::paper::prototype_arm<double, mk::Modal<11>>(), integrator, 1,
                integrator == mk::Integrator::rk4 ? 1e-4 : 1e-3);  // RK4 at a step it resolves
    });
    for (const int n : {3, 6, 12}) {
      benchmark::RegisterBenchmark(("step/" + name + "/extensors/msf11/dynamic/" + std::to_string(n)).c_str(),
                                   [integrator, n](benchmark::State& s) {
                                     run_steps(s, mk::paper::prototype_arm_dynamic<double, mk::Modal<11>>(n),
                                               integrator, 1, integrator == mk::Integrator::rk4 ? 1e-4 : 1e-3);
                                   });
    }
  }
  benchmark::RegisterBenchmark("simulated_second/semi_implicit_euler/extensors/msf11/3", [](benchmark::State& s) {
    run_steps(s, mk::paper::prototype_arm<double, mk::Modal<11>>(), mk::Integrator::semi_implicit_euler, 1000, 1e-3);
  })->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("simulated_second/implicit_midpoint/extensors/msf11/3", [](benchmark::State& s) {
    run_steps(s, mk::paper::prototype_arm<double, mk::Modal<11>>(), mk::Integrator::implicit_midpoint, 1000, 1e-3);
  })->Unit(benchmark::kMillisecond);
  // Independent rollouts: each thread its own model copy and workspace, one simulated second each.
  benchmark::RegisterBenchmark("rollouts/extensors/msf11/3",
                               [](benchmark::State& s) {
                                 run_steps(s, mk::paper::prototype_arm<double, mk::Modal<11>>(),
                                           mk::Integrator::semi_implicit_euler, 1000, 1e-3);
                               })
      ->Unit(benchmark::kMillisecond)
      ->Threads(1)
      ->Threads(2)
      ->UseRealTime();
  return true;
}();

}  // namespace
