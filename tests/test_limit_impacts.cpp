// Rigid limits judged from outside the code (docs/dynamics.md, "Rigid limits"): a 13 m/s approach to
// an extensor limit at 1 ms stops at the limit and bounces off elastically; one bending section, whose
// mode is derived by hand, bouncing between the walls of its disk keeps after n impacts exactly the
// energy Newton's law of restitution leaves it, at fixed and at adaptive steps; a force pushing a joint
// into its limit leaves it resting there.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <stdexcept>
#include <string>

#include "modalkin/dynamics/adaptive.hpp"
#include "modalkin/dynamics/dynamics.hpp"
#include "modalkin/kinds/extensible_bending.hpp"
#include "modalkin/kinds/inextensible_bending.hpp"
#include "modalkin/models/exact.hpp"
#include "modalkin/models/modal.hpp"
#include "modalkin/paper/prototype.hpp"
#include "modalkin/paper/prototype_dynamics.hpp"

namespace mk = modalkin;

namespace {

using Prototype = mk::Arm<double, 3, mk::Modal<11>, mk::Extensors>;

// The prototype's own parameters, undamped, its limits rigid with the restitution e.
mk::ArmDynamics<Prototype> rigid_prototype(double e, double damping = 0.0) {
  auto physics = mk::paper::prototype_section_physics<double>();
  physics.with_joint_damping(damping).with_rigid_limits(e);
  mk::ArmDynamics<Prototype>::PhysicsList list;
  list.fill(physics);
  return mk::ArmDynamics<Prototype>(mk::paper::prototype_arm<double, mk::Modal<11>>(), list);
}

// The deepest any joint is past its limits, as a share of its range.
double penetration(const mk::ArmDynamics<Prototype>& dyn, const Prototype::Joints& q) {
  const Prototype::Joints range = dyn.upper_limits() - dyn.lower_limits();
  return std::max(((q - dyn.upper_limits()).array() / range.array()).maxCoeff(),
                  ((dyn.lower_limits() - q).array() / range.array()).maxCoeff());
}

}  // namespace

// The prototype's first section alone (its own parameters, undamped, gravity on), its actuators sent
// together at 13 m/s from mid-range towards their lower limits, 12 ms at 1 ms: at no step's end is an
// actuator past a limit by more than 0.5 % of its range (the penalty let one 10.6 % past). The section
// extends as one body, so its whole kinetic energy at a contact, the energy less V_c = V(at the
// limits), is in the limits' normal directions: each impact of restitution e keeps e^2 of it, and
// after n impacts (the springs, at rest at the lower limits, bring it back) the energy is
// V_c + e^(2n) (E0 - V_c), kept to 1 % of E0 - V_c by the integrators that keep the energy between
// impacts (the midpoint rule, RK4).
TEST(RigidLimits, AThirteenMetrePerSecondApproachStopsAtTheExtensorLimit) {
  using Section = mk::Arm<double, 1, mk::Modal<11>, mk::Extensors>;
  const Section arm({mk::paper::prototype_section<double>()});
  for (const double e : {1.0, 0.5}) {
    auto physics = mk::paper::prototype_section_physics<double>();
    physics.with_joint_damping(0.0).with_rigid_limits(e);
    mk::ArmDynamics<Section>::PhysicsList list;
    list.fill(physics);
    const mk::ArmDynamics<Section> dyn(arm, list);
    const Section::Joints middle = 0.5 * (dyn.lower_limits() + dyn.upper_limits()),
                          range = dyn.upper_limits() - dyn.lower_limits();
    for (const auto integrator :
         {mk::Integrator::implicit_midpoint, mk::Integrator::rk4, mk::Integrator::semi_implicit_euler}) {
      const std::string name = std::string(mk::to_string(integrator)) + ", e = " + std::to_string(e);
      mk::DynamicsWorkspace<Section> ws(dyn);
      Section::Joints q = middle, v = Section::Joints::Constant(-13.0);
      mk::Energies<double> energy;
      ASSERT_EQ(mk::try_energies(dyn, ws, dyn.lower_limits(), Section::Joints::Zero(), energy), mk::Status::ok);
      const double at_limits = energy.total();
      ASSERT_EQ(mk::try_energies(dyn, ws, q, v, energy), mk::Status::ok);
      const double e0 = energy.total(), contact_kinetic = e0 - at_limits;
      double deepest = 0;
      int impacts = 0;
      for (int i = 0; i < 12; ++i) {
        const double before = v.mean();
        ASSERT_EQ(mk::try_step(dyn, ws, q, v, Section::Joints::Zero(), 1e-3, integrator), mk::StepStatus::ok)
            << name << ", step " << i;
        if (before < 0 && v.mean() > 0) ++impacts;  // up off the lower limits (it turns in the air at the top)
        deepest = std::max({deepest, ((dyn.lower_limits() - q).array() / range.array()).maxCoeff(),
                            ((q - dyn.upper_limits()).array() / range.array()).maxCoeff()});
      }
      ASSERT_EQ(mk::try_energies(dyn, ws, q, v, energy), mk::Status::ok);
      const double expected = at_limits + std::pow(e, 2 * impacts) * contact_kinetic;
      EXPECT_LE(deepest, 0.005) << name;
      EXPECT_GE(impacts, 1) << name;
      if (integrator != mk::Integrator::semi_implicit_euler) {
        EXPECT_LT(std::abs(energy.total() - expected), 0.01 * contact_kinetic) << name;
      }
      std::cout << name << ": 13 m/s onto rigid limits at 1 ms, deepest " << deepest << " of the range, " << impacts
                << " impacts, energy " << energy.total() << " J against the impact law's " << expected
                << " J (kinetic at the contact " << contact_kinetic << " J)\n";
    }
  }
}

// The whole prototype, its first section sent at 13 m/s: the other sections are whipped into their
// own limits, several at once, and still no step ends past one.
TEST(RigidLimits, AWhippedPrototypeStaysInsideItsLimits) {
  const auto dyn = rigid_prototype(1.0);
  for (const auto integrator : {mk::Integrator::implicit_midpoint, mk::Integrator::semi_implicit_euler}) {
    mk::DynamicsWorkspace<Prototype> ws(dyn);
    Prototype::Joints q = 0.5 * (dyn.lower_limits() + dyn.upper_limits()), v = Prototype::Joints::Zero();
    v.head<3>().setConstant(13.0);
    double deepest = 0;
    for (int i = 0; i < 50; ++i) {
      ASSERT_EQ(mk::try_step(dyn, ws, q, v, Prototype::Joints::Zero(), 1e-3, integrator), mk::StepStatus::ok)
          << mk::to_string(integrator) << ", step " << i;
      deepest = std::max(deepest, penetration(dyn, q));
    }
    EXPECT_LE(deepest, 1e-9) << mk::to_string(integrator);
  }
}

namespace {

// One inextensible section, gravity off, no damping, a point mass at its tip, its bend held in the
// disk |b| <= b_max = 0.05 rad by rigid limits. At small b each bending direction is one mode,
// M = m L^2 / 20 + I_t / 3 + m_b L^2 / 4, K = EI / L (test_dynamics_physics derives them). Sent from
// straight at the speed that would swing it to 2 b_max, it hits the walls at b = +-b_max in turn; with
// restitution e the kinetic energy at the wall is e^2 times the last, so after n impacts the energy is
// K b_max^2 / 2 + e^(2n) (E0 - K b_max^2 / 2).
struct BouncingMode {
  using A = mk::Arm<double, 1, mk::Exact, mk::InextensibleBending>;
  static constexpr double L = 0.2, m = 0.1, r = 0.01, EI = 0.01, mb = 0.05, b_max = 0.05;
  static constexpr double M = m * L * L / 20 + m * r * r / 4 / 3 + mb * L * L / 4, K = EI / L;
  const double omega = std::sqrt(K / M);
  const A arm{{mk::InextensibleBendingParametersd{}.with_length(L).with_max_bend(b_max)}};

  mk::ArmDynamics<A> make(double e) const {
    mk::ArmDynamics<A>::PhysicsList physics;
    physics[0] =
        mk::SectionPhysics<double, 2>{}.with_mass(m).with_disc_inertia(r).with_bending_stiffness(EI).with_rigid_limits(
            e);
    mk::ArmDynamics<A>::BodyList tips;
    tips[0] = mk::TipBody<double>::point_mass(mb);
    return mk::ArmDynamics<A>(arm, physics, tips, Eigen::Vector3d::Zero());
  }
  static double energy(const A::Joints& q, const A::Joints& v) {
    return 0.5 * (M * v.squaredNorm() + K * q.squaredNorm());
  }
  double start_speed() const { return 2 * b_max * omega; }
  double after(int impacts, double e) const {
    const double wall = 0.5 * K * b_max * b_max, e0 = 0.5 * M * start_speed() * start_speed();
    return wall + std::pow(e, 2 * impacts) * (e0 - wall);
  }
};

// Follows one state through a run: impacts counted as reversals of b_x's velocity (the free swing
// would turn at 2 b_max, outside the disk, so every reversal is an impact), the energy against the
// prediction for the impacts so far, checked only after the step that made them has ended. Returns the
// worst error as a share of E0.
struct ImpactLedger {
  const BouncingMode& mode;
  double e;
  int impacts = 0;
  double last_velocity, worst = 0, widest = 0;
  ImpactLedger(const BouncingMode& m, double restitution) : mode(m), e(restitution), last_velocity(m.start_speed()) {}
  void record(const BouncingMode::A::Joints& q, const BouncingMode::A::Joints& v) {
    if (v[0] * last_velocity < 0) ++impacts;
    last_velocity = v[0];
    widest = std::max(widest, q.norm() / BouncingMode::b_max - 1);
    worst = std::max(worst, std::abs(BouncingMode::energy(q, v) - mode.after(impacts, e)) / mode.after(0, e));
  }
};

}  // namespace

TEST(RigidLimits, EachImpactKeepsTheEnergyTheRestitutionSays) {
  const BouncingMode mode;
  for (const double e : {1.0, 0.5, 0.0}) {
    const auto dyn = mode.make(e);
    mk::DynamicsWorkspace<BouncingMode::A> ws(dyn);
    BouncingMode::A::Joints q = BouncingMode::A::Joints::Zero(), v(mode.start_speed(), 0.0);
    ImpactLedger ledger(mode, e);
    const double dt = 1e-3, duration = 3.0;  // omega dt = 0.0085, about 8 impacts
    for (int i = 0; i < static_cast<int>(duration / dt); ++i) {
      ASSERT_EQ(mk::try_step(dyn, ws, q, v, BouncingMode::A::Joints::Zero(), dt, mk::Integrator::implicit_midpoint),
                mk::StepStatus::ok)
          << "e = " << e << ", step " << i;
      ledger.record(q, v);
    }
    EXPECT_GE(ledger.impacts, 7) << "e = " << e;
    EXPECT_LT(ledger.widest, 1e-9) << "e = " << e << ": |b| past the disk";
    // The hand-derived mode is the small-bend limit: its energy is the arm's to O(b_max^2).
    EXPECT_LT(ledger.worst, 0.01) << "e = " << e;
    std::cout << "bouncing mode, e = " << e << ": " << ledger.impacts << " impacts in " << duration
              << " s, energy within " << ledger.worst << " of E0 of the restitution's, |b| past the disk by "
              << ledger.widest << " of it\n";
  }
}

TEST(RigidLimits, AdaptiveSteppingLocatesEachImpact) {
  const BouncingMode mode;
  for (const double e : {1.0, 0.5}) {
    const auto dyn = mode.make(e);
    mk::AdaptiveOptions options;
    options.relative_tolerance = 1e-9;
    options.absolute_tolerance = 1e-12;
    auto none = [](double, const BouncingMode::A::Joints&, const BouncingMode::A::Joints&,
                   BouncingMode::A::Joints& tau) { tau.setZero(); };
    const auto run = mk::simulate_adaptive(dyn, BouncingMode::A::Joints::Zero(),
                                           BouncingMode::A::Joints(mode.start_speed(), 0.0), 3.0, none, options);
    ASSERT_EQ(run.report.status, mk::StepStatus::ok) << mk::to_string(run.report.status);
    ImpactLedger ledger(mode, e);
    for (std::size_t i = 1; i < run.t.size(); ++i) ledger.record(run.q[i], run.v[i]);
    EXPECT_GE(ledger.impacts, 7) << "e = " << e;
    EXPECT_LT(ledger.widest, 1e-9) << "e = " << e;
    EXPECT_LT(ledger.worst, 0.01) << "e = " << e;
    std::cout << "adaptive, e = " << e << ": " << ledger.impacts << " impacts in " << run.report.steps_taken
              << " steps, energy within " << ledger.worst << " of E0 of the restitution's\n";
  }
}

// An extensible bending section sent sideways at 20 rad/s: its bend stays on the disk, never its
// bounding box, and no step is flagged.
TEST(RigidLimits, TheExtensibleBendingDiskHolds) {
  using A = mk::Arm<double, 1, mk::Exact, mk::ExtensibleBending>;
  const A arm{{mk::ExtensibleBendingParametersd{}.with_max_bend(1.0).with_length_range(0.1, 0.14)}};
  mk::ArmDynamics<A>::PhysicsList physics;
  physics[0] = mk::SectionPhysics<double, 3>{}
                   .with_mass(0.05)
                   .with_disc_inertia(0.0125)
                   .with_bending_stiffness(0.01)
                   .with_axial_stiffness(100)
                   .with_rigid_limits(0.8);
  const mk::ArmDynamics<A> dyn(arm, physics);
  mk::DynamicsWorkspace<A> ws(dyn);
  A::Joints q(0.0, 0.0, 0.12), v(14.0, 14.0, 0.0);
  double widest = 0;
  for (int i = 0; i < 200; ++i) {
    ASSERT_EQ(mk::try_step(dyn, ws, q, v, A::Joints::Zero(), 1e-3, mk::Integrator::implicit_midpoint),
              mk::StepStatus::ok)
        << "step " << i;
    widest = std::max(widest, q.head<2>().norm() - 1.0);
  }
  EXPECT_LT(widest, 1e-9);
}

// A force of 60 N on the first actuator, beyond what its spring holds inside the range, with the
// prototype's damping: with restitution 0.5 the actuator comes to rest on its limit and stays there,
// every step ok.
TEST(RigidLimits, AJointPushedIntoItsLimitRestsOnIt) {
  const auto dyn = rigid_prototype(0.5, mk::paper::kPrototypeActuatorDamping);
  mk::DynamicsWorkspace<Prototype> ws(dyn);
  Prototype::Joints q = 0.5 * (dyn.lower_limits() + dyn.upper_limits()), v = Prototype::Joints::Zero();
  Prototype::Joints tau = Prototype::Joints::Constant(21.0);  // about the springs' force at mid-range
  tau[0] = 60.0;
  for (int i = 0; i < 1000; ++i) {
    ASSERT_EQ(mk::try_step(dyn, ws, q, v, tau, 1e-3, mk::Integrator::implicit_midpoint), mk::StepStatus::ok)
        << "step " << i;
  }
  const double range = dyn.upper_limits()[0] - dyn.lower_limits()[0];
  EXPECT_NEAR(q[0], dyn.upper_limits()[0], 1e-9 * range);
  EXPECT_LT(std::abs(v[0]), 1e-3);
  EXPECT_LE(penetration(dyn, q), 1e-9);
}

TEST(RigidLimits, ARestitutionOutsideZeroToOneIsRefused) {
  for (const double e : {-0.1, 1.5, double(INFINITY)}) {
    try {
      rigid_prototype(e);
      ADD_FAILURE() << "restitution " << e << " accepted";
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find("limit_restitution"), std::string::npos) << error.what();
    }
  }
  EXPECT_NO_THROW(rigid_prototype(0.0));
  EXPECT_NO_THROW(rigid_prototype(1.0));
}
