// Zero heap allocations in the dynamics' hot path given a DynamicsWorkspace (test_no_allocation.cpp
// says how they are counted): equations of motion, energies, time steps (fixed and adaptive), statics and the tendon drive.
#include <gtest/gtest.h>

#include "allocation_counter.hpp"  // first: it configures Eigen
#include "modalkin/dynamics/dynamics.hpp"
#include "modalkin/dynamics/statics.hpp"
#include "modalkin/paper/prototype_dynamics.hpp"
#include "test_support.hpp"

namespace mk = modalkin;

// The dynamics' hot path, for a compile-time and a runtime section count given a DynamicsWorkspace.
template <class Arm>
void expect_dynamics_allocation_free(const Arm& arm) {
  const auto dyn = mk::paper::prototype_dynamics(arm);
  mk::DynamicsWorkspace<Arm> ws(dyn);
  const typename Arm::Joints q = Arm::Joints::Constant(arm.num_joints(), 0.02),
                             v = Arm::Joints::Constant(arm.num_joints(), 0.1);
  typename Arm::Joints tau = Arm::Joints::Constant(arm.num_joints(), 5.0), a = q, h = q, x = q, xd = v;
  typename mk::DynamicsWorkspace<Arm>::MassMatrix M(arm.num_joints(), arm.num_joints()),
      C(arm.num_joints(), arm.num_joints());
  mk::Energies<double> e;
  EXPECT_EQ(mk::test::count_allocations([&] { mk::try_mass_matrix(dyn, ws, q, M); }), 0) << "mass matrix";
  EXPECT_EQ(mk::test::count_allocations([&] { mk::try_bias_forces(dyn, ws, q, v, h); }), 0) << "bias forces";
  EXPECT_EQ(mk::test::count_allocations([&] { mk::try_inverse_dynamics(dyn, ws, q, v, a, h); }), 0) << "inverse";
  EXPECT_EQ(mk::test::count_allocations([&] { mk::try_forward_dynamics(dyn, ws, q, v, tau, a); }), 0) << "forward";
  EXPECT_EQ(mk::test::count_allocations([&] { mk::try_coriolis_matrix(dyn, ws, q, v, C); }), 0) << "coriolis";
  EXPECT_EQ(mk::test::count_allocations([&] { mk::try_energies(dyn, ws, q, v, e); }), 0) << "energies";
  for (const auto integrator :
       {mk::Integrator::semi_implicit_euler, mk::Integrator::rk4, mk::Integrator::implicit_midpoint}) {
    EXPECT_EQ(mk::test::count_allocations([&] { mk::try_step(dyn, ws, x, xd, tau, 1e-3, integrator); }), 0)
        << to_string(integrator);
  }
  typename Arm::Joints settled = q;
  EXPECT_EQ(mk::test::count_allocations([&] { mk::try_equilibrium(dyn, ws, tau, settled); }), 0) << "statics";
  mk::StaticStability stability;
  EXPECT_EQ(mk::test::count_allocations([&] { mk::try_static_stability(dyn, ws, settled, stability); }), 0)
      << "stability";
  // A rollout with each controller (built at set-up, which allocates).
  const typename Arm::Joints gains = Arm::Joints::Constant(arm.num_joints(), 100.0);
  const mk::JointPD<Arm> pd(dyn, q, gains, gains / 100);
  const std::vector<double> path(static_cast<std::size_t>(10 * arm.num_joints()), 0.02);
  mk::ComputedTorque<Arm> computed(dyn, path.data(), path.data(), path.data(), 10, gains, gains / 10);
  auto none = [](int, const typename Arm::Joints&, const typename Arm::Joints&) {};
  EXPECT_EQ(mk::test::count_allocations([&] { mk::try_rollout(dyn, ws, x, xd, tau, 10, 1e-3, pd, none); }), 0)
      << "rollout with JointPD";
  EXPECT_EQ(mk::test::count_allocations([&] { mk::try_rollout(dyn, ws, x, xd, tau, 10, 1e-3, computed, none); }), 0)
      << "rollout with ComputedTorque";
  // Adaptive steps given an AdaptiveWorkspace, the force a function of the state (the PD).
  mk::AdaptiveWorkspace<Arm> aws(dyn);
  auto record = [](double, const typename Arm::Joints&, const typename Arm::Joints&, double) {};
  EXPECT_EQ(mk::test::count_allocations([&] {
              double t = 0, dt = 1e-4, taken = 0;
              int rejected = 0;
              mk::try_adaptive_step(dyn, aws, t, x, xd, dt, 1.0, pd, mk::AdaptiveOptions{}, rejected, taken);
              mk::try_adaptive_rollout(dyn, aws, x, xd, 0.01, pd, record);
            }),
            0)
      << "adaptive steps";
  // Rigid limits: steps with an impact in them, fixed and adaptive.
  typename mk::ArmDynamics<Arm>::PhysicsList rigid{};
  if constexpr (Arm::kSections == Eigen::Dynamic) rigid.resize(static_cast<std::size_t>(arm.num_sections()));
  for (int k = 0; k < arm.num_sections(); ++k) {
    rigid[k] = dyn.physics(k);
    rigid[k].with_rigid_limits(0.5);
  }
  const mk::ArmDynamics<Arm> bouncing(arm, rigid);
  for (const auto integrator :
       {mk::Integrator::semi_implicit_euler, mk::Integrator::rk4, mk::Integrator::implicit_midpoint}) {
    typename Arm::Joints y = bouncing.upper_limits() - Arm::Joints::Constant(arm.num_joints(), 1e-3),
                         yd = Arm::Joints::Constant(arm.num_joints(), 5.0);
    EXPECT_EQ(mk::test::count_allocations([&] { mk::try_step(bouncing, ws, y, yd, tau, 1e-3, integrator); }), 0)
        << "an impact, " << to_string(integrator);
    EXPECT_LE((y - bouncing.upper_limits()).maxCoeff(), 1e-12) << "held at the limits, " << to_string(integrator);
  }
  typename Arm::Joints y = bouncing.upper_limits() - Arm::Joints::Constant(arm.num_joints(), 1e-3),
                       yd = Arm::Joints::Constant(arm.num_joints(), 5.0);
  mk::AdaptiveWorkspace<Arm> bouncing_ws(bouncing);
  EXPECT_EQ(mk::test::count_allocations([&] {
              double t = 0, dt = 1e-3, taken = 0;
              int rejected = 0;
              mk::try_adaptive_step(bouncing, bouncing_ws, t, y, yd, dt, 1.0, pd, mk::AdaptiveOptions{}, rejected,
                                    taken);
            }),
            0)
      << "an adaptive step with an impact";
  mk::DerivativeWorkspace<Arm> dws(dyn);
  typename mk::DynamicsWorkspace<Arm>::MassMatrix dq = M, dv = M, dtau = M;
  EXPECT_EQ(mk::test::count_allocations([&] {
              EXPECT_EQ(mk::try_forward_dynamics_derivatives(dyn, dws, q, v, tau, a, dq, dv, dtau), mk::Status::ok);
              EXPECT_EQ(mk::try_inverse_dynamics_derivatives(dyn, dws, q, v, a, dq, dv), mk::Status::ok);
            }),
            0)
      << "derivatives";
}

TEST(NoAllocation, TendonDrive) {
  using Chain = mk::Arm<double, Eigen::Dynamic, mk::Modal<11>, mk::TendonPairs>;
  const auto t = mk::TendonPairsParametersd{}.with_length(0.12).with_radius(0.008).with_max_pull(0.012);
  const Chain arm(Chain::SectionList{t, t, t});
  mk::TendonDrive<Chain> drive(arm, 1000.0);
  const mk::RoutedArm<Chain> routed(arm);
  mk::ArmDynamics<Chain>::PhysicsList physics(3,
                                              mk::SectionPhysics<double, 2>{}.with_mass(0.03).with_disc_inertia(0.01));
  const mk::ArmDynamics<Chain> dyn(arm, physics);
  mk::DynamicsWorkspace<Chain> ws(dyn);
  const Chain::Joints q = Chain::Joints::Constant(6, 0.002), f = Chain::Joints::Constant(6, 0.5);
  Chain::Joints tau(6), mu_ddot(6);
  mk::TendonDrive<Chain>::Tensions tensions = mk::TendonDrive<Chain>::Tensions::Ones(12), motors = tensions;
  EXPECT_EQ(mk::test::count_allocations([&] {
              drive.pulls(q, motors);
              EXPECT_EQ(drive.try_tensions(motors, q, tensions), mk::Status::ok);
              EXPECT_EQ(drive.try_joint_forces(tensions, tau), mk::Status::ok);
              EXPECT_EQ(drive.try_least_tensions(f, tensions), mk::TensionStatus::ok);
              EXPECT_EQ(mk::try_forward_dynamics_in_motor_space(dyn, routed, ws, q, q, f, mu_ddot), mk::Status::ok);
            }),
            0);
}

TEST(NoAllocation, DynamicsGivenAWorkspace) {
  expect_dynamics_allocation_free(mk::paper::prototype_arm<double, mk::Modal<11>>());
  expect_dynamics_allocation_free(mk::paper::prototype_arm_dynamic<double, mk::Modal<11>>(4));
  expect_dynamics_allocation_free(mk::paper::prototype_arm_dynamic<double, mk::Exact>(2));
}
