// Zero heap allocations on the hot path: for a compile-time section count, forward kinematics,
// backbone sampling into caller storage, Jacobians and Newton-Raphson IK; for a runtime count, the same
// given a workspace (Workspace, PositionWorkspace) made beforehand. The pose solvers are not covered:
// NLopt allocates its own workspace in every run. The global operator new is replaced by one that
// counts; the count is read around each call.
#include <gtest/gtest.h>

#include "allocation_counter.hpp"  // first: it configures Eigen
#include "modalkin/batch/batch.hpp"
#include "modalkin/dynamics/dynamics.hpp"
#include "modalkin/dynamics/statics.hpp"
#include "modalkin/paper/prototype_dynamics.hpp"
#include "modalkin/sensing/shape_sensing.hpp"
#include "test_support.hpp"

namespace mk = modalkin;

namespace {

template <class Model, int Sections>
void expect_allocation_free() {
  const auto arm = mk::paper::prototype_arm<double, Model, Sections>();
  using Arm = std::decay_t<decltype(arm)>;
  std::mt19937_64 rng(5);
  const auto q = mk::test::random_joints(arm, rng);
  const Eigen::Vector3d target = mk::tip_pose(arm, mk::test::random_joints(arm, rng)).translation();
  typename Arm::Transform T;
  typename Arm::Jacobian J;
  typename Arm::Transform frames[50];
  EXPECT_EQ(mk::test::count_allocations([&] { mk::try_pose(arm, q, Sections - 0.5, T); }), 0) << "pose";
  EXPECT_EQ(mk::test::count_allocations([&] { mk::try_backbone(arm, q, frames, 50); }), 0) << "backbone";
  EXPECT_EQ(mk::test::count_allocations([&] { mk::try_jacobian(arm, q, double(Sections), J, &T); }), 0) << "jacobian";
  typename Arm::PoseDerivatives D;
  EXPECT_EQ(
      mk::test::count_allocations([&] { mk::try_pose_derivatives(arm, q, 1.0, D, &T, mk::JointFrame::before_offset); }),
      0)
      << "pose derivatives";
  long ik = 0;
  int converged = 0;
  for (int n = 0; n < 20; ++n) {  // cold starts, restarts included, and both methods
    mk::PositionOptions options;
    options.method = n % 2 == 0 ? mk::PositionMethod::damped_least_squares : mk::PositionMethod::pseudo_inverse;
    const auto start = mk::test::random_joints(arm, rng);
    ik +=
        mk::test::count_allocations([&] { converged += mk::solve_position(arm, target, start, options).ok() ? 1 : 0; });
  }
  EXPECT_EQ(ik, 0) << "position IK";
  EXPECT_GT(converged, 0);
  // The batch functions (batch/batch.hpp), single-threaded and on Workers built beforehand.
  constexpr std::size_t M = 37;
  constexpr std::size_t n = static_cast<std::size_t>(Arm::kJoints);
  std::vector<double> Q(n * M), poses(16 * M), jacobians(6 * n * M), targets(3 * M), solved(n * M);
  std::vector<mk::Status> status(M);
  std::vector<mk::BatchSolution> solutions(M);
  for (std::size_t r = 0; r < M; ++r) {
    const auto qr = mk::test::random_joints(arm, rng);
    for (std::size_t j = 0; j < n; ++j) Q[n * r + j] = qr[static_cast<Eigen::Index>(j)];
    for (std::size_t i = 0; i < 3; ++i) targets[3 * r + i] = target[static_cast<Eigen::Index>(i)];
  }
  mk::Workers workers(2);
  EXPECT_EQ(mk::test::count_allocations(
                [&] { mk::batch_pose(arm, Q.data(), M, Sections - 0.5, poses.data(), status.data()); }),
            0)
      << "batch pose";
  EXPECT_EQ(mk::test::count_allocations([&] {
              mk::batch_jacobian(arm, Q.data(), M, double(Sections), jacobians.data(), status.data(), poses.data());
            }),
            0)
      << "batch Jacobian";
  EXPECT_EQ(mk::test::count_allocations(
                [&] { mk::batch_pose(workers, arm, Q.data(), M, double(Sections), poses.data(), status.data()); }),
            0)
      << "batch pose on 2 threads";
  EXPECT_EQ(mk::test::count_allocations([&] { mk::batch_jacobian(workers, arm, Q.data(), M, 1.0, jacobians.data()); }),
            0)
      << "batch Jacobian on 2 threads";
  EXPECT_EQ(mk::test::count_allocations([&] {
              mk::batch_solve_position(workers, arm, targets.data(), M, Q.data(), n, solved.data(), solutions.data());
            }),
            0)
      << "batch position IK on 2 threads";
  // The counter works: a vector allocates.
  EXPECT_GT(mk::test::count_allocations([] {
              std::vector<double> v(10);
              asm volatile("" : : "r"(v.data()));
            }),
            0);
}

// Out of reach: the solver's last word (the reach bound, arm/reach.hpp) allocates nothing either, and
// says unreachable where the bound is known (a linear map).
template <class Arm, class Solve>
void expect_out_of_reach_allocation_free(const Solve& solve) {
  const Eigen::Vector3d far(10.0, 0.0, 0.0);
  mk::SolveStatus status = mk::SolveStatus::converged;
  EXPECT_EQ(mk::test::count_allocations([&] { status = solve(far); }), 0) << "position IK, a target out of reach";
  if constexpr (mk::kHasLinearMap<typename Arm::Kind>) {
    EXPECT_EQ(status, mk::SolveStatus::unreachable);
  }
}

// Every section kind, and the tendon-routed arm in motor space.
template <class Arm>
void expect_kind_allocation_free(const Arm& arm) {
  std::mt19937_64 rng(6);
  const auto q = mk::test::random_feasible(arm, rng);
  const Eigen::Vector3d target = mk::tip_pose(arm, mk::test::random_feasible(arm, rng)).translation();
  typename Arm::Transform T;
  typename Arm::Jacobian J;
  typename Arm::Transform frames[20];
  typename Arm::PoseDerivatives D;
  EXPECT_EQ(mk::test::count_allocations([&] { mk::try_pose(arm, q, 1.5, T); }), 0) << "pose";
  EXPECT_EQ(mk::test::count_allocations([&] { mk::try_backbone(arm, q, frames, 20); }), 0) << "backbone";
  EXPECT_EQ(mk::test::count_allocations([&] { mk::try_jacobian(arm, q, 2.0, J, &T); }), 0) << "jacobian";
  EXPECT_EQ(mk::test::count_allocations([&] { mk::try_pose_derivatives(arm, q, 2.0, D, &T); }), 0)
      << "pose derivatives";
  int converged = 0;
  const long ik = mk::test::count_allocations([&] {
    for (int n = 0; n < 10; ++n) converged += mk::solve_position(arm, target, arm.zero_joints()).ok() ? 1 : 0;
  });
  EXPECT_EQ(ik, 0) << "position IK";
  EXPECT_GT(converged, 0);
  expect_out_of_reach_allocation_free<Arm>(
      [&](const Eigen::Vector3d& far) { return mk::solve_position(arm, far, arm.zero_joints()).status; });
}

// The counter itself: it must see both kinds of heap allocation, or every zero below means nothing.
TEST(NoAllocation, TheCounterSeesOperatorNewAndEigensOwnStorage) {
  EXPECT_EQ(mk::test::count_allocations([] {
              int* volatile p = new int(3);  // volatile: the compiler may elide a new and delete it sees through
              delete p;
            }),
            1);
  EXPECT_EQ(mk::test::count_allocations([] {
              Eigen::VectorXd x = Eigen::VectorXd::Ones(100);
              EXPECT_EQ(x.sum(), 100.0);
            }),
            1);
  EXPECT_EQ(mk::test::count_allocations([] {
              Eigen::Matrix4d m = Eigen::Matrix4d::Identity() * 2.0;
              (void)m;
            }),
            0);
}

TEST(NoAllocation, EverySectionKindAndTheRoutedArm) {
  constexpr double pi = 3.14159265358979323846;
  using Ext = mk::Arm<double, 2, mk::Modal<11>, mk::ExtensibleBending>;
  using Inext = mk::Arm<double, 2, mk::Modal<11>, mk::InextensibleBending>;
  using Pairs = mk::Arm<double, 2, mk::Modal<11>, mk::TendonPairs>;
  using Seg = mk::Arm<double, 2, mk::Modal<11>, mk::SegmentedExtensors>;
  const auto e = mk::ExtensibleBendingParametersd{}.with_max_bend(pi / 2).with_length_range(0.1, 0.14);
  const auto i = mk::InextensibleBendingParametersd{}.with_length(0.12).with_max_bend(pi / 2);
  const auto t = mk::TendonPairsParametersd{}.with_length(0.12).with_radius(0.008).with_max_pull(0.012);
  const auto g =
      mk::SegmentedSectionParametersd{}.with_rest_length(0.15).with_radius(0.0125).with_limits(0, 0.06).with_segments(
          3);
  expect_kind_allocation_free(Ext({e, e}));
  expect_kind_allocation_free(Inext({i, i}));
  expect_kind_allocation_free(Pairs({t, t}));
  expect_kind_allocation_free(Seg({g, g}));
  expect_kind_allocation_free(mk::RoutedArm<Pairs>(Pairs({t, t})));
}

// A runtime section count: everything allocated once, beforehand (the workspaces, the outputs), and
// then every call allocation-free, for every kind and the routed arm.
template <class Arm>
void expect_runtime_allocation_free(const Arm& arm) {
  std::mt19937_64 rng(7);
  const typename Arm::Joints q = mk::test::random_feasible(arm, rng);
  const Eigen::Vector3d target = mk::tip_pose(arm, mk::test::random_feasible(arm, rng)).translation();
  const typename Arm::Joints start = arm.zero_joints();
  mk::Workspace<Arm> ws(arm);
  mk::PositionWorkspace<Arm> solver(arm);
  typename Arm::Transform T;
  typename Arm::Jacobian J(6, arm.num_joints());
  typename Arm::PositionJacobian Jp(3, arm.num_joints());
  typename Arm::PoseDerivatives D(12, arm.num_joints());
  typename Arm::Transform frames[20];
  const double xi = arm.num_sections() - 0.5;
  EXPECT_EQ(mk::test::count_allocations([&] { mk::try_pose(arm, ws, q, xi, T); }), 0) << "pose";
  EXPECT_EQ(mk::test::count_allocations([&] { mk::try_backbone(arm, ws, q, frames, 20); }), 0) << "backbone";
  EXPECT_EQ(mk::test::count_allocations([&] { mk::try_jacobian(arm, ws, q, xi, J, &T); }), 0) << "jacobian";
  EXPECT_EQ(mk::test::count_allocations([&] { mk::try_position_jacobian(arm, ws, q, xi, Jp, &T); }), 0)
      << "position jacobian";
  EXPECT_EQ(mk::test::count_allocations([&] { mk::try_pose_derivatives(arm, ws, q, xi, D, &T); }), 0)
      << "pose derivatives";
  int converged = 0;
  const long ik = mk::test::count_allocations([&] {
    for (int n = 0; n < 10; ++n) converged += mk::solve_position(arm, solver, target, start).ok() ? 1 : 0;
  });
  EXPECT_EQ(ik, 0) << "position IK";
  EXPECT_GT(converged, 0);
  expect_out_of_reach_allocation_free<Arm>(
      [&](const Eigen::Vector3d& far) { return mk::solve_position(arm, solver, far, start).status; });

  // Shape sensing at a tracker's rate: the estimate reused, sized by its first call.
  mk::Observationsd tips;
  for (int k = 1; k <= arm.num_sections(); ++k) {
    tips.frames.push_back(
        {double(k), mk::pose(arm, q, double(k), mk::JointFrame::before_offset), Eigen::Isometry3d::Identity()});
  }
  mk::SensingWorkspace<Arm> sensing(arm);
  mk::ShapeEstimateOf<Arm> estimate;
  mk::try_estimate_shape(arm, sensing, tips, &start, estimate);
  mk::SensingStatus read = mk::SensingStatus::invalid_input;
  EXPECT_EQ(mk::test::count_allocations([&] { read = mk::try_estimate_shape(arm, sensing, tips, &q, estimate); }), 0)
      << "shape sensing";
  EXPECT_EQ(read, mk::SensingStatus::ok);
}

TEST(NoAllocation, RuntimeSectionCountGivenAWorkspace) {
  constexpr double pi = 3.14159265358979323846;
  using Ext = mk::Arm<double, Eigen::Dynamic, mk::Modal<11>, mk::ExtensibleBending>;
  using Inext = mk::Arm<double, Eigen::Dynamic, mk::Exact, mk::InextensibleBending>;
  using Pairs = mk::Arm<double, Eigen::Dynamic, mk::Modal<11>, mk::TendonPairs>;
  using Seg = mk::Arm<double, Eigen::Dynamic, mk::Modal<11>, mk::SegmentedExtensors>;
  const auto e = mk::ExtensibleBendingParametersd{}.with_max_bend(pi / 2).with_length_range(0.1, 0.14);
  const auto i = mk::InextensibleBendingParametersd{}.with_length(0.12).with_max_bend(pi / 2);
  const auto t = mk::TendonPairsParametersd{}.with_length(0.12).with_radius(0.008).with_max_pull(0.012);
  const auto g =
      mk::SegmentedSectionParametersd{}.with_rest_length(0.15).with_radius(0.0125).with_limits(0, 0.06).with_segments(
          3);
  expect_runtime_allocation_free(mk::paper::prototype_arm_dynamic<double, mk::Modal<11>>(4));
  expect_runtime_allocation_free(mk::paper::prototype_arm_dynamic<double, mk::ModalFull>(3));
  expect_runtime_allocation_free(Ext(Ext::SectionList{e, e, e}));
  expect_runtime_allocation_free(Inext(Inext::SectionList{i, i}));
  expect_runtime_allocation_free(Seg(Seg::SectionList{g, g}));
  expect_runtime_allocation_free(mk::RoutedArm<Pairs>(Pairs(Pairs::SectionList{t, t, t})));
}

TEST(NoAllocation, ModalThreeSections) { expect_allocation_free<mk::Modal<11>, 3>(); }
TEST(NoAllocation, ExactFourSections) { expect_allocation_free<mk::Exact, 4>(); }
TEST(NoAllocation, FullPrecisionOneSection) { expect_allocation_free<mk::ModalFull, 1>(); }

}  // namespace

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
  for (const auto integrator : {mk::Integrator::semi_implicit_euler, mk::Integrator::rk4}) {
    EXPECT_EQ(mk::test::count_allocations([&] { mk::try_step(dyn, ws, x, xd, tau, 1e-3, integrator); }), 0)
        << to_string(integrator);
  }
  typename Arm::Joints settled = q;
  EXPECT_EQ(mk::test::count_allocations([&] { mk::try_equilibrium(dyn, ws, tau, settled); }), 0) << "statics";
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
