// The integrators judged from outside the code: a single mode of hand-derived frequency loses (or
// keeps) exactly the energy each integrator's amplification factor says (docs/dynamics.md,
// "Integration"); the undamped prototype keeps its energy at 1 ms with the implicit midpoint rule; the
// prototype's step response at 1 ms against an RK4 reference at 1e-5 s.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <type_traits>
#include <utility>
#include <vector>

#include "modalkin/dynamics/adaptive.hpp"
#include "modalkin/dynamics/dynamics.hpp"
#include "modalkin/kinds/extensible_bending.hpp"
#include "modalkin/kinds/inextensible_bending.hpp"
#include "modalkin/kinematics/pose.hpp"
#include "modalkin/models/exact.hpp"
#include "modalkin/models/modal.hpp"
#include "modalkin/paper/prototype.hpp"
#include "modalkin/paper/prototype_dynamics.hpp"

namespace mk = modalkin;

namespace {

#ifdef MODALKIN_SANITIZED
constexpr double kPeriods = 20;  // the sanitizers' run: the same cases, shorter
#else
constexpr double kPeriods = 1000;
#endif
// The released prototype's run, the sanitizers' too: a trend is a trend only over many periods of its
// motion (over 1 s, about one, the least-squares slope is the oscillation's).
constexpr double kPrototypeTime = 10;

// One inextensible section, gravity off, no damping, a point mass at its tip: for small b the two
// bending directions are one mode each, M = m L^2 / 20 + I_t / 3 + m_b L^2 / 4 and K = EI / L
// (test_dynamics_physics derives them), so omega = sqrt(K / M) and the energy is
// E = (M |b_dot|^2 + K |b|^2) / 2.
struct OneMode {
  using A = mk::Arm<double, 1, mk::Exact, mk::InextensibleBending>;
  static constexpr double L = 0.2, m = 0.1, r = 0.01, EI = 0.01, mb = 0.05;
  static constexpr double M = m * L * L / 20 + m * r * r / 4 / 3 + mb * L * L / 4, K = EI / L;
  const double omega = std::sqrt(K / M);
  const A arm{{mk::InextensibleBendingParametersd{}.with_length(L).with_max_bend(3.0)}};
  mk::ArmDynamics<A> dyn = make();

  mk::ArmDynamics<A> make() const {
    mk::ArmDynamics<A>::PhysicsList physics;
    physics[0] = mk::SectionPhysics<double, 2>{}.with_mass(m).with_disc_inertia(r).with_bending_stiffness(EI);
    mk::ArmDynamics<A>::BodyList tips;
    tips[0] = mk::TipBody<double>::point_mass(mb);
    return mk::ArmDynamics<A>(arm, physics, tips, Eigen::Vector3d::Zero());
  }
  static double energy(const A::Joints& q, const A::Joints& v) {
    return 0.5 * (M * v.squaredNorm() + K * q.squaredNorm());
  }
};

// |R(i z)|^2, z = omega dt, of each integrator on q'' = -omega^2 q: the factor a step multiplies the
// energy by (docs/dynamics.md derives them; each map is normal in (omega q, v), so it is exact per step).
double energy_factor(mk::Integrator integrator, double z) {
  switch (integrator) {
    case mk::Integrator::semi_implicit_euler: return 1 / (1 + z * z);
    case mk::Integrator::rk4: {
      const double re = 1 - z * z / 2 + z * z * z * z / 24, im = z - z * z * z / 6;
      return re * re + im * im;
    }
    case mk::Integrator::implicit_midpoint: return 1;
  }
  return NAN;
}

}  // namespace

// The energy after kPeriods periods (or, where the prediction would underflow, after as many steps as
// bring it to 1e-200 of the start) against E0 |R|^(2 N), in logarithms, at omega dt = 0.01, 0.1, 1.
TEST(Integrators, ASingleModeKeepsTheEnergyItsAmplificationFactorSays) {
  const OneMode mode;
  mk::DynamicsWorkspace<OneMode::A> ws(mode.dyn);
  const OneMode::A::Joints zero = OneMode::A::Joints::Zero();
  for (const auto integrator :
       {mk::Integrator::semi_implicit_euler, mk::Integrator::rk4, mk::Integrator::implicit_midpoint}) {
    for (const double z : {0.01, 0.1, 1.0}) {
      const double dt = z / mode.omega, per_step = std::log(energy_factor(integrator, z));
      long steps = std::lround(kPeriods * 2 * M_PI / z);
      if (steps * per_step < std::log(1e-200)) steps = static_cast<long>(std::log(1e-200) / per_step);
      OneMode::A::Joints q(1e-4, -0.5e-4), v(0.0, 2e-4 * mode.omega);  // both directions, out of phase
      const double e0 = OneMode::energy(q, v);
      for (long i = 0; i < steps; ++i) {
        ASSERT_EQ(mk::try_step(mode.dyn, ws, q, v, zero, dt, integrator), mk::StepStatus::ok)
            << mk::to_string(integrator) << " at omega dt = " << z << ", step " << i;
      }
      const double measured = std::log(OneMode::energy(q, v) / e0), predicted = steps * per_step;
      EXPECT_NEAR(measured, predicted, 1e-9 + 1e-6 * std::abs(predicted))
          << mk::to_string(integrator) << " at omega dt = " << z << " over " << steps << " steps";
      std::cout << mk::to_string(integrator) << ", omega dt = " << z << ", " << steps * z / (2 * M_PI)
                << " periods: ln(E/E0) " << measured << ", predicted " << predicted << "\n";
    }
  }
}

namespace {

using Prototype = mk::Arm<double, 3, mk::Modal<11>, mk::Extensors>;

// The prototype with its default parameters but for the damping, the limit penalty off (motion from
// the pose below stays inside the limits).
mk::ArmDynamics<Prototype> prototype(double damping) {
  auto physics = mk::paper::prototype_section_physics<double>();
  physics.with_joint_damping(damping).with_limit_stiffness(0.0);
  mk::ArmDynamics<Prototype>::PhysicsList list;
  list.fill(physics);
  return mk::ArmDynamics<Prototype>(mk::paper::prototype_arm<double, mk::Modal<11>>(), list);
}

const Prototype::Joints kHoldingForce = Prototype::Joints::Constant(0.03 * mk::paper::kPrototypeActuatorStiffness);

Prototype::Joints bent_pose() {
  Prototype::Joints q;
  q << 0.024, 0.034, 0.034, 0.03, 0.026, 0.034, 0.034, 0.027, 0.03;
  return q;
}

struct EnergyRecord {
  std::vector<double> t, total, kinetic;
};

EnergyRecord released(const mk::ArmDynamics<Prototype>& dyn, mk::Integrator integrator, double duration, double dt) {
  mk::DynamicsWorkspace<Prototype> ws(dyn);
  Prototype::Joints q = bent_pose(), v = Prototype::Joints::Zero();
  EnergyRecord r;
  const int steps = static_cast<int>(std::lround(duration / dt));
  for (int i = 0; i <= steps; ++i) {
    mk::Energies<double> e;
    EXPECT_EQ(mk::try_energies(dyn, ws, q, v, e), mk::Status::ok);
    r.t.push_back(i * dt);
    r.total.push_back(e.total() - kHoldingForce.dot(q));  // the constant force's potential is -tau . q
    r.kinetic.push_back(e.kinetic);
    if (i < steps) {
      const mk::StepStatus s = mk::try_step(dyn, ws, q, v, kHoldingForce, dt, integrator);
      if (s != mk::StepStatus::ok) {
        ADD_FAILURE() << mk::to_string(integrator) << ": " << mk::to_string(s) << " at t = " << i * dt;
        break;
      }
    }
  }
  return r;
}

// The least-squares slope of y over t.
double slope(const std::vector<double>& t, const std::vector<double>& y) {
  double mt = 0, my = 0;
  for (std::size_t i = 0; i < t.size(); ++i) mt += t[i] / t.size(), my += y[i] / t.size();
  double num = 0, den = 0;
  for (std::size_t i = 0; i < t.size(); ++i) num += (t[i] - mt) * (y[i] - my), den += (t[i] - mt) * (t[i] - mt);
  return num / den;
}

}  // namespace

// Undamped, released from a bent pose, 10 s at 1 ms: the total energy's drift against the largest
// kinetic energy (the energy in motion, not the spring and holding potential that dominate |E0|), and
// its secular trend over the run.
TEST(Integrators, TheUndampedPrototypeKeepsItsEnergyAtOneMillisecondWithTheMidpointRule) {
  const auto dyn = prototype(0.0);
  const EnergyRecord r = released(dyn, mk::Integrator::implicit_midpoint, kPrototypeTime, 1e-3);
  double largest_kinetic = 0, drift = 0;
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    largest_kinetic = std::max(largest_kinetic, r.kinetic[i]);
    drift = std::max(drift, std::abs(r.total[i] - r.total[0]));
  }
  const double trend = slope(r.t, r.total) * kPrototypeTime;
  ASSERT_GT(largest_kinetic, 1e-3);  // J: it moved
  EXPECT_LT(drift, 1e-3 * largest_kinetic);
  EXPECT_LT(std::abs(trend), 1e-4 * largest_kinetic);
  const EnergyRecord euler = released(dyn, mk::Integrator::semi_implicit_euler, kPrototypeTime, 1e-3);
  std::cout << "midpoint at 1 ms over " << kPrototypeTime << " s: drift " << drift / largest_kinetic
            << " of the largest kinetic energy " << largest_kinetic << " J, trend " << trend / largest_kinetic
            << "; semi-implicit Euler ends " << (euler.total.back() - euler.total[0]) / largest_kinetic << "\n";
}

namespace {

struct StepResponse {
  double overshoot = 0, peak_time = 0, settling_time = 0;  // overshoot as a share of the step
};

// The prototype with all its own parameters, hung from a ceiling (gravity along its straight axis), at
// rest under a holding force; at t = 0 the first actuator's force steps up by 2.1 N (3 mm of its
// spring) and the arm swings over to its new rest. The response is
// the tip's displacement along the line from the old rest to the new (both from statics, not from
// any integrator): its overshoot (a share of the step), peak time and 2 % settling time.
// run(dyn, q, v, tau, on_state) moves the arm and calls on_state(t, q) after every step.
template <class Run>
StepResponse step_response(Run&& run) {
  mk::ArmDynamics<Prototype>::PhysicsList physics;
  physics.fill(mk::paper::prototype_section_physics<double>());
  const mk::ArmDynamics<Prototype> dyn(mk::paper::prototype_arm<double, mk::Modal<11>>(), physics, {},
                                       Eigen::Vector3d(0, 0, 9.81));
  mk::DynamicsWorkspace<Prototype> ws(dyn);
  Prototype::Joints tau = kHoldingForce, q = Prototype::Joints::Constant(0.03), v = Prototype::Joints::Zero();
  EXPECT_EQ(mk::try_equilibrium(dyn, ws, tau, q), mk::StaticsStatus::converged);
  tau[0] += 0.003 * mk::paper::kPrototypeActuatorStiffness;
  Prototype::Joints q_final = q;
  EXPECT_EQ(mk::try_equilibrium(dyn, ws, tau, q_final), mk::StaticsStatus::converged);
  const Eigen::Vector3d start = mk::pose(dyn.arm(), q, 1.0).translation(),
                        final = mk::pose(dyn.arm(), q_final, 1.0).translation();
  const double step = (final - start).norm();
  const Eigen::Vector3d along = (final - start) / step;
  StepResponse r;
  double peak = 0, last_outside = 0;
  run(dyn, q, v, tau, [&](double t, const Prototype::Joints& qt) {
    const Eigen::Vector3d tip = mk::pose(dyn.arm(), qt, 1.0).translation();
    const double x = (tip - start).dot(along) / step;  // 0 at the old rest, 1 at the new
    if (x > peak) peak = x, r.peak_time = t;
    if (std::abs(x - 1) > 0.02 || (tip - final).norm() > 0.02 * step) last_outside = t;
  });
  r.overshoot = peak - 1;
  r.settling_time = last_outside;
  return r;
}

StepResponse step_response(mk::Integrator integrator, double dt, double duration) {
  return step_response([&](const mk::ArmDynamics<Prototype>& dyn, Prototype::Joints& q, Prototype::Joints& v,
                           const Prototype::Joints& tau, auto&& on_state) {
    mk::DynamicsWorkspace<Prototype> ws(dyn);
    const long steps = std::lround(duration / dt);
    for (long i = 1; i <= steps; ++i) {
      const mk::StepStatus s = mk::try_step(dyn, ws, q, v, tau, dt, integrator);
      if (s != mk::StepStatus::ok) {
        ADD_FAILURE() << mk::to_string(integrator) << ": " << mk::to_string(s) << " at step " << i;
        break;
      }
      on_state(i * dt, q);
    }
  });
}

}  // namespace

// Each integrator at 1 ms against RK4. The response rings for about 18 s (the prototype's damping
// is light), so the reference over the whole run is RK4 at 1e-4 s, checked first against RK4 at
// 1e-5 s over the first peak. The midpoint rule is within 1 % of the reference's peak time and
// settling time and 1 % of the step in overshoot; semi-implicit Euler's own damping is printed beside it.
TEST(Integrators, ThePrototypesStepResponseAtOneMillisecondMatchesTheReference) {
  const StepResponse fine = step_response(mk::Integrator::rk4, 1e-5, 1.0),
                     coarse = step_response(mk::Integrator::rk4, 1e-4, 1.0);
  EXPECT_NEAR(coarse.overshoot, fine.overshoot, 1e-6);
  EXPECT_NEAR(coarse.peak_time, fine.peak_time, 1e-4);
#ifdef MODALKIN_SANITIZED
  const double duration = 1;  // the first peak; its settling is the unsanitized run's
#else
  const double duration = 25;
#endif
  const StepResponse reference = step_response(mk::Integrator::rk4, 1e-4, duration);
  ASSERT_GT(reference.overshoot, 0.01) << "an underdamped response, so that overshoot is a figure to compare";
#ifndef MODALKIN_SANITIZED
  ASSERT_LT(reference.settling_time, 0.9 * duration) << "it settles within the run";
#endif
  for (const auto integrator : {mk::Integrator::implicit_midpoint, mk::Integrator::semi_implicit_euler}) {
    const StepResponse r = step_response(integrator, 1e-3, duration);
    std::cout << mk::to_string(integrator) << " at 1 ms: overshoot " << r.overshoot << " (reference "
              << reference.overshoot << "), peak time " << r.peak_time << " s (" << reference.peak_time
              << "), settling time " << r.settling_time << " s (" << reference.settling_time << ")\n";
    if (integrator != mk::Integrator::implicit_midpoint) continue;
    EXPECT_NEAR(r.overshoot, reference.overshoot, 0.01);
    EXPECT_NEAR(r.peak_time, reference.peak_time, 0.01 * reference.peak_time + 1e-3);
#ifndef MODALKIN_SANITIZED
    EXPECT_NEAR(r.settling_time, reference.settling_time, 0.01 * reference.settling_time + 1e-3);
#endif
  }
}

namespace {

// One bending section of either kind, gravity off, thrown diagonally (45 degrees) at the edge of its
// disk of bending |b| <= 1 rad, where the disk's bounding box would not stop it before |b| = 1.41 rad.
template <class Kind>
struct DiagonalThrow {
  using A = mk::Arm<double, 1, mk::Exact, Kind>;
  static A make_arm() {
    if constexpr (std::is_same_v<Kind, mk::InextensibleBending>) {
      return A({mk::InextensibleBendingParametersd{}.with_length(0.2).with_max_bend(1.0)});
    } else {
      return A({mk::ExtensibleBendingParametersd{}.with_max_bend(1.0).with_length_range(0.15, 0.25)});
    }
  }
  struct Run {
    double beyond = -1;    // the largest |b| - 1 over 0.5 s at 1 ms
    bool flagged = false;  // some step said beyond_limits
    double kept = 0;       // the energy at the end over the energy at the start
  };
  static Run run(double limit_stiffness, mk::Integrator integrator) {
    const A arm = make_arm();
    typename mk::ArmDynamics<A>::PhysicsList physics;
    physics[0] = mk::SectionPhysics<double, Kind::kDof>{}
                     .with_mass(0.1)
                     .with_disc_inertia(0.01)
                     .with_bending_stiffness(0.01)
                     .with_axial_stiffness(100.0)
                     .with_limit_stiffness(limit_stiffness);
    const mk::ArmDynamics<A> dyn(arm, physics, {}, Eigen::Vector3d::Zero());
    mk::DynamicsWorkspace<A> ws(dyn);
    typename A::Joints q = A::Joints::Zero(), v = A::Joints::Zero(), tau = A::Joints::Zero();
    if constexpr (Kind::kDof == 3) q[2] = 0.2;  // the extensible section at mid-length
    v[0] = v[1] = 20.0;  // rad/s along the diagonal: unstopped, the swing would reach |b| = 1.8 rad
    mk::Energies<double> e;
    EXPECT_EQ(mk::try_energies(dyn, ws, q, v, e), mk::Status::ok);
    const double e0 = e.total();
    Run r;
    for (int i = 0; i < 500; ++i) {
      const mk::StepStatus s = mk::try_step(dyn, ws, q, v, tau, 1e-3, integrator);
      EXPECT_TRUE(s == mk::StepStatus::ok || s == mk::StepStatus::beyond_limits) << mk::to_string(s);
      r.flagged = r.flagged || s == mk::StepStatus::beyond_limits;
      r.beyond = std::max(r.beyond, std::hypot(q[0], q[1]) - 1.0);
    }
    EXPECT_EQ(mk::try_energies(dyn, ws, q, v, e), mk::Status::ok);
    r.kept = e.total() / e0;
    return r;
  }
};

}  // namespace

// With the penalty (1e4 N m/rad here) the bend stays within the tolerance of the disk (5 % of its
// range, 0.1 rad) and no step is flagged; without it the section sails past the disk and the steps
// say beyond_limits. Undamped, the midpoint rule's bounces off the penalty are elastic: the energy
// is kept to 1 %, where semi-implicit Euler's take it.
TEST(Integrators, TheBendingKindsDiskLimitHoldsAndIsFlaggedWhenItDoesNot) {
  auto check = [](auto kind_tag, const char* name) {
    using Throw = DiagonalThrow<decltype(kind_tag)>;
    for (const auto integrator : {mk::Integrator::semi_implicit_euler, mk::Integrator::implicit_midpoint}) {
      const auto held = Throw::run(1e4, integrator), free = Throw::run(0.0, integrator);
      EXPECT_LT(held.beyond, 0.1) << name << ", " << mk::to_string(integrator);
      EXPECT_GT(held.beyond, -0.01) << name << ": it reached the disk's edge";
      EXPECT_FALSE(held.flagged) << name;
      EXPECT_GT(free.beyond, 0.1) << name << ": without the penalty it passes the disk";
      EXPECT_TRUE(free.flagged) << name << ": and the step says so";
      if (integrator == mk::Integrator::implicit_midpoint) {
        EXPECT_GT(held.kept, 0.99) << name;
      }
      std::cout << name << ", " << mk::to_string(integrator) << ": beyond the disk by at most " << held.beyond
                << " rad with the penalty (energy kept " << held.kept << "), " << free.beyond << " rad without\n";
    }
  };
  check(mk::InextensibleBending{}, "inextensible bending");
  check(mk::ExtensibleBending{}, "extensible bending");
}

namespace {

// OneMode with joint damping d: per axis M b'' + d b' + K b = 0, so from (b0, 0) at rest
//   b(t) = b0 e^(-s t) (cos(w t) + s / w sin(w t)),  s = d / (2 M),  w = sqrt(K / M - s^2).
// The largest error of the adaptive run against it over 20 periods, as a share of b0, and its steps.
struct AdaptiveRun {
  double error = 0;
  int steps = 0, rejected = 0;
};

AdaptiveRun damped_mode(double tolerance, bool absolute = true) {
  using A = OneMode::A;
  const double d = 0.1 * 2 * std::sqrt(OneMode::K * OneMode::M);  // 10 % of critical damping
  mk::ArmDynamics<A>::PhysicsList physics;
  physics[0] = mk::SectionPhysics<double, 2>{}
                   .with_mass(OneMode::m)
                   .with_disc_inertia(OneMode::r)
                   .with_bending_stiffness(OneMode::EI)
                   .with_joint_damping(d);
  mk::ArmDynamics<A>::BodyList tips;
  tips[0] = mk::TipBody<double>::point_mass(OneMode::mb);
  const mk::ArmDynamics<A> dyn(OneMode{}.arm, physics, tips, Eigen::Vector3d::Zero());
  const double b0 = 1e-5;  // small: the hand-derived linear mode is the model's to (b0)^2
  const double s = d / (2 * OneMode::M), w = std::sqrt(OneMode::K / OneMode::M - s * s);
  mk::AdaptiveOptions options;
  options.relative_tolerance = tolerance;
  options.absolute_tolerance = absolute ? tolerance * b0 : 0.0;
  mk::AdaptiveWorkspace<A> ws(dyn);
  A::Joints q(b0, 0.0), v = A::Joints::Zero();
  AdaptiveRun run;
  auto none = [](double, const A::Joints&, const A::Joints&, A::Joints& tau) { tau.setZero(); };
  auto record = [&](double t, const A::Joints& qt, const A::Joints&, double) {
    const double exact = b0 * std::exp(-s * t) * (std::cos(w * t) + s / w * std::sin(w * t));
    run.error = std::max({run.error, std::abs(qt[0] - exact) / b0, std::abs(qt[1]) / b0});
  };
  const mk::AdaptiveReport report = mk::try_adaptive_rollout(dyn, ws, q, v, 20 * 2 * M_PI / w, none, record, options);
  EXPECT_EQ(report.status, mk::StepStatus::ok);
  run.steps = report.steps_taken;
  run.rejected = report.rejected_steps;
  return run;
}

}  // namespace

// Adaptive stepping meets its tolerance on a damped mode of known motion: the error over 20 periods
// within a few times the tolerance and falling with it, the step count growing as the fifth root of
// 1 / tolerance (the pair's order).
TEST(Integrators, AdaptiveSteppingMeetsItsToleranceOnADampedModeOfKnownMotion) {
  const AdaptiveRun loose = damped_mode(1e-5), middle = damped_mode(1e-7), tight = damped_mode(1e-9);
  for (const auto& [run, tolerance] : {std::pair(loose, 1e-5), std::pair(middle, 1e-7), std::pair(tight, 1e-9)}) {
    EXPECT_LT(run.error, 20 * tolerance) << "at tolerance " << tolerance;
    std::cout << "adaptive, tolerance " << tolerance << ": largest error " << run.error << " of b0, " << run.steps
              << " steps (" << run.rejected << " rejected)\n";
  }
  EXPECT_LT(tight.error, loose.error / 1000);
  // A relative tolerance alone: the other bend, exactly zero throughout, meets it (no 0 / 0).
  const AdaptiveRun relative = damped_mode(1e-7, false);
  EXPECT_LT(relative.error, 20 * 1e-7);
  const double growth = double(tight.steps) / loose.steps;  // 1e4^(1/5) = 6.3
  EXPECT_GT(growth, 4.0);
  EXPECT_LT(growth, 10.0);
}

// The prototype's step response by adaptive steps (at most 1 ms, so that the response is sampled as
// the fixed-step runs sample it) against RK4 at 1e-4 s over the first peak (which the test above holds
// to RK4 at 1e-5 s).
TEST(Integrators, AdaptiveSteppingMatchesTheReferenceStepResponse) {
  const StepResponse reference = step_response(mk::Integrator::rk4, 1e-4, 1.0);
  mk::AdaptiveReport report;
  const StepResponse r = step_response([&](const mk::ArmDynamics<Prototype>& dyn, Prototype::Joints& q,
                                           Prototype::Joints& v, const Prototype::Joints& tau, auto&& on_state) {
    mk::AdaptiveWorkspace<Prototype> ws(dyn);
    mk::AdaptiveOptions options;
    options.relative_tolerance = 1e-8;
    options.absolute_tolerance = 1e-11;
    options.max_step = 1e-3;
    auto hold = [&](double, const Prototype::Joints&, const Prototype::Joints&, Prototype::Joints& f) { f = tau; };
    auto record = [&](double t, const Prototype::Joints& qt, const Prototype::Joints&, double) { on_state(t, qt); };
    report = mk::try_adaptive_rollout(dyn, ws, q, v, 1.0, hold, record, options);
  });
  EXPECT_EQ(report.status, mk::StepStatus::ok);
  EXPECT_NEAR(r.overshoot, reference.overshoot, 1e-4);
  EXPECT_NEAR(r.peak_time, reference.peak_time, 1e-3);
  std::cout << "adaptive step response: overshoot " << r.overshoot << " (reference " << reference.overshoot
            << "), peak time " << r.peak_time << " s (" << reference.peak_time << "), " << report.steps_taken
            << " steps of " << report.shortest_step << " to " << report.longest_step << " s, " << report.rejected_steps
            << " rejected\n";
}

// Thrown at its limits (every actuator at 1 m/s, 5 mm below the upper limit, the default 1e6 N/m
// penalty, no damping, gravity off): the steps shorten to resolve each bounce off the penalty (its
// contact lasts about pi sqrt(m / k_lim), under a millisecond) and lengthen again between them, and
// the energy, which the penalty keeps, is kept (against the largest kinetic energy, the energy in
// motion: the springs' potential is most of the total).
TEST(Integrators, AdaptiveSteppingResolvesImpactsOnTheLimitPenalty) {
  auto physics = mk::paper::prototype_section_physics<double>();
  physics.with_joint_damping(0.0);
  mk::ArmDynamics<Prototype>::PhysicsList list;
  list.fill(physics);
  const mk::ArmDynamics<Prototype> dyn(mk::paper::prototype_arm<double, mk::Modal<11>>(), list, {},
                                       Eigen::Vector3d::Zero());
  const Prototype::Joints q0 = Prototype::Joints::Constant(0.055), v0 = Prototype::Joints::Constant(1.0);
  mk::AdaptiveOptions options;
  options.relative_tolerance = 1e-9;
  options.absolute_tolerance = 1e-12;
  auto none = [](double, const Prototype::Joints&, const Prototype::Joints&, Prototype::Joints& tau) { tau.setZero(); };
  const mk::AdaptiveTrajectory<Prototype> run = mk::simulate_adaptive(dyn, q0, v0, 0.2, none, options);
  ASSERT_TRUE(run.report.status == mk::StepStatus::ok || run.report.status == mk::StepStatus::beyond_limits)
      << mk::to_string(run.report.status);
  ASSERT_EQ(run.t.size(), run.dt.size());
  EXPECT_DOUBLE_EQ(run.t.back(), 0.2);
  mk::DynamicsWorkspace<Prototype> ws(dyn);
  mk::Energies<double> e;
  double e0 = 0, drift = 0, most_kinetic = 0, deepest = 0, shortest_inside = INFINITY, shortest_beyond = INFINITY;
  for (std::size_t i = 0; i < run.t.size(); ++i) {
    ASSERT_EQ(mk::try_energies(dyn, ws, run.q[i], run.v[i], e), mk::Status::ok);
    if (i == 0) e0 = e.total();
    most_kinetic = std::max(most_kinetic, e.kinetic);
    drift = std::max(drift, std::abs(e.total() - e0));
    const double beyond = (run.q[i] - dyn.upper_limits()).maxCoeff();
    deepest = std::max(deepest, beyond);
    double& shortest = beyond > 0 ? shortest_beyond : shortest_inside;
    if (i > 0) shortest = std::min(shortest, run.dt[i]);
  }
  double longest = 0;
  for (std::size_t i = 1; i + 1 < run.dt.size(); ++i) longest = std::max(longest, run.dt[i]);
  EXPECT_GT(deepest, 0.0) << "it reached the penalty";
  EXPECT_LT(shortest_beyond, longest / 20);
  EXPECT_LT(drift, 1e-4 * most_kinetic);
  EXPECT_THROW(mk::simulate_adaptive(dyn, q0, v0, -1.0, none, options), std::invalid_argument);
  mk::AdaptiveOptions bad = options;
  bad.min_step = 0;
  EXPECT_THROW(mk::simulate_adaptive(dyn, q0, v0, 0.1, none, bad), std::invalid_argument);
  std::cout << "adaptive impacts: " << run.report.steps_taken << " steps (" << run.report.rejected_steps
            << " rejected), in the penalty as short as " << shortest_beyond << " s, outside " << shortest_inside
            << " to " << longest << " s; deepest " << deepest << " m; energy drift " << drift / most_kinetic
            << " of the largest kinetic energy " << most_kinetic << " J\n";
}
