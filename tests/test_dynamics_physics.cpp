// The modal dynamics' structure and physics: M positive definite everywhere, M_dot - 2C skew (C
// against the brute force's Christoffel symbols: test_dynamics_outside), the quadrature exact, energy
// conserved without damping and lost at the rate of v^T D v with it, small oscillations at a
// hand-derived frequency, a damped simulation settling at the statics answer, a very stiff section
// moving as the rigid body it becomes, computed torque on a perturbed plant; and bad input.

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>
#include <vector>

#include <Eigen/Eigenvalues>

#include "dynamics_arms.hpp"
#include "dynamics_brute_force.hpp"
#include "modalkin/dynamics/dynamics.hpp"
#include "modalkin/dynamics/statics.hpp"
#include "modalkin/paper/prototype.hpp"
#include "modalkin/paper/prototype_dynamics.hpp"

namespace mk = modalkin;

namespace {

#ifdef MODALKIN_SANITIZED
constexpr int kStates = 1000;
constexpr double kEnergyHorizon = 0.1;
#else
constexpr int kStates = 10000;
constexpr double kEnergyHorizon = 1.0;
#endif

template <class Kind>
void expect_positive_definite_everywhere(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const auto arm = mk::test::sample_arm<mk::Modal<11>, Kind>(3, rng);
  using A = std::decay_t<decltype(arm)>;
  const mk::ArmDynamics<A> dyn = mk::test::sample_dynamics(arm, rng);
  mk::DynamicsWorkspace<A> ws(dyn);
  typename mk::DynamicsWorkspace<A>::MassMatrix M;
  double worst = INFINITY;
  for (int i = 0; i < kStates; ++i) {
    const typename A::Joints q = i == 0 ? mk::test::straight_joints(dyn) : mk::test::random_joints(dyn, rng);
    ASSERT_EQ(mk::try_mass_matrix(dyn, ws, q, M), mk::Status::ok);
    const Eigen::VectorXd eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M, Eigen::EigenvaluesOnly).eigenvalues();
    ASSERT_GT(eig[0], 0.0) << "at q = " << q.transpose();
    worst = std::min(worst, eig[0] / eig[eig.size() - 1]);
  }
  std::cout << Kind::name() << ": smallest 1/cond(M) over " << kStates << " states " << worst << "\n";
}

}  // namespace

TEST(DynamicsStructure, MassMatrixIsSymmetricPositiveDefiniteForEveryKind) {
  expect_positive_definite_everywhere<mk::Extensors>(1);
  expect_positive_definite_everywhere<mk::SegmentedExtensors>(2);
  expect_positive_definite_everywhere<mk::ExtensibleBending>(3);
  expect_positive_definite_everywhere<mk::InextensibleBending>(4);
  expect_positive_definite_everywhere<mk::TendonPairs>(5);
}

// M_dot = C + C^T (the Christoffel C): M_dot by seven-point differences of M along v, extrapolated.
TEST(DynamicsStructure, MassMatrixRateMinusTwiceCoriolisIsSkew) {
  std::mt19937_64 rng(7);
  const auto arm = mk::test::sample_arm<mk::Modal<11>, mk::Extensors>(3, rng);
  using A = std::decay_t<decltype(arm)>;
  const mk::ArmDynamics<A> dyn = mk::test::sample_dynamics(arm, rng);
  for (int trial = 0; trial < 5; ++trial) {
    const typename A::Joints q = mk::test::random_joints(dyn, rng), v = mk::test::random_velocity(dyn, rng);
    const double t = 0.0025 / v.cwiseAbs().cwiseQuotient(dyn.upper_limits() - dyn.lower_limits()).maxCoeff();
    auto M = [&](double s) { return Eigen::MatrixXd(mk::mass_matrix(dyn, typename A::Joints(q + s * v))); };
    auto rate = [&](double h) {  // seven-point central difference, error h^6
      return Eigen::MatrixXd((-M(-3 * h) + 9 * M(-2 * h) - 45 * M(-h) + 45 * M(h) - 9 * M(2 * h) + M(3 * h)) /
                             (60 * h));
    };
    const Eigen::MatrixXd M_dot = (64 * rate(t / 2) - rate(t)) / 63;  // Richardson: error h^8
    const Eigen::MatrixXd C = mk::coriolis_matrix(dyn, q, v);
    const Eigen::MatrixXd S = M_dot - 2 * C;
    const double skew_defect = (S + S.transpose()).cwiseAbs().maxCoeff() / M_dot.cwiseAbs().maxCoeff();
    EXPECT_LT(skew_defect, 1e-12);
    std::cout << "M_dot - 2C skew defect " << skew_defect << "\n";
  }
}

// Modal<11>'s integrands are polynomials of degree <= 24 in xi: 13 nodes are exact, so 26 change
// nothing; the exact model's kEntireModelNodes against three times as many, over the feasible set.
template <class Model, class Kind>
double quadrature_change(int nodes, int more, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const auto arm = mk::test::sample_arm<Model, Kind>(2, rng);
  using A = std::decay_t<decltype(arm)>;
  const mk::ArmDynamics<A> base = mk::test::sample_dynamics(arm, rng);
  typename mk::ArmDynamics<A>::PhysicsList physics;
  typename mk::ArmDynamics<A>::BodyList tips;
  for (int k = 0; k < arm.num_sections(); ++k) {
    physics.push_back(base.physics(k));
    tips.push_back(base.tip_body(k));
  }
  const mk::ArmDynamics<A> a(arm, physics, tips, base.gravity(), nodes), b(arm, physics, tips, base.gravity(), more);
  double worst = 0;
  for (int i = 0; i < 200; ++i) {
    const typename A::Joints q = mk::test::random_joints(a, rng), v = mk::test::random_velocity(a, rng);
    const Eigen::MatrixXd Ma = mk::mass_matrix(a, q), Mb = mk::mass_matrix(b, q);
    const Eigen::VectorXd ha = mk::bias_forces(a, q, v), hb = mk::bias_forces(b, q, v);
    worst = std::max({worst, (Ma - Mb).cwiseAbs().maxCoeff() / Mb.cwiseAbs().maxCoeff(),
                      (ha - hb).cwiseAbs().maxCoeff() / hb.cwiseAbs().maxCoeff()});
  }
  return worst;
}

TEST(DynamicsStructure, QuadratureIsExact) {
  const double msf = quadrature_change<mk::Modal<11>, mk::Extensors>(mk::quadrature_nodes<mk::Modal<11>>(), 26, 11);
  EXPECT_LT(msf, 1e-14);
  double exact = 0;
  exact = std::max(exact, quadrature_change<mk::Exact, mk::Extensors>(mk::kEntireModelNodes, 48, 12));
  exact = std::max(exact, quadrature_change<mk::Exact, mk::ExtensibleBending>(mk::kEntireModelNodes, 48, 13));
  exact = std::max(exact, quadrature_change<mk::Exact, mk::TendonPairs>(mk::kEntireModelNodes, 48, 14));
  EXPECT_LT(exact, 1e-14);
  std::cout << "quadrature: Modal<11> 13 vs 26 nodes " << msf << ", exact " << mk::kEntireModelNodes << " vs 48 "
            << exact << "\n";
}

namespace {

using Prototype = mk::Arm<double, 3, mk::Modal<11>, mk::Extensors>;

// The prototype with its default parameters, the limit penalty off unless asked (its kink costs an
// explicit integrator its order), damping as given.
mk::ArmDynamics<Prototype> prototype(double damping, bool penalty = false) {
  auto physics = mk::paper::prototype_section_physics<double>();
  physics.with_joint_damping(damping);
  if (!penalty) physics.with_limit_stiffness(0.0);
  mk::ArmDynamics<Prototype>::PhysicsList list;
  list.fill(physics);
  return mk::ArmDynamics<Prototype>(mk::paper::prototype_arm<double, mk::Modal<11>>(), list);
}

Prototype::Joints bent_pose() {
  Prototype::Joints q;
  q << 0.024, 0.034, 0.034, 0.03, 0.026, 0.034, 0.034, 0.027, 0.03;  // bent about the holding pose's 0.03 m
  return q;
}

// A constant force holding the actuators near mid-range, so that the motion stays inside the limits.
const Prototype::Joints kHoldingForce = Prototype::Joints::Constant(0.03 * mk::paper::kPrototypeActuatorStiffness);

// The energy with the constant force's potential -tau . q: what undamped motion conserves.
double total_energy(const mk::ArmDynamics<Prototype>& dyn, mk::DynamicsWorkspace<Prototype>& ws,
                    const Prototype::Joints& q, const Prototype::Joints& v) {
  mk::Energies<double> e;
  EXPECT_EQ(mk::try_energies(dyn, ws, q, v, e), mk::Status::ok);
  return e.total() - kHoldingForce.dot(q);
}

}  // namespace

// Undamped and unforced under gravity, released from a bent pose with the limit penalty on (the motion
// stays inside the limits): the total energy is the model's invariant, so what drifts is RK4's error.
// Judged against the largest kinetic energy, the energy in motion (|E0| is mostly the springs' and
// the holding force's potential), and by its order: doubling dt multiplies it by 2^4 to 2^5.
TEST(DynamicsPhysics, EnergyIsConservedWithoutDampingToRK4sOrder) {
  const auto dyn = prototype(0.0, true);
  mk::DynamicsWorkspace<Prototype> ws(dyn);
  struct Run {
    double drift = 0, most_kinetic = 0;
    bool inside = true;
  };
  auto run = [&](double dt) {
    Prototype::Joints q = bent_pose(), v = Prototype::Joints::Zero();
    const double e0 = total_energy(dyn, ws, q, v);
    Run r;
    for (int i = 1; i <= static_cast<int>(kEnergyHorizon / dt + 0.5); ++i) {
      EXPECT_EQ(mk::try_step(dyn, ws, q, v, kHoldingForce, dt, mk::Integrator::rk4), mk::StepStatus::ok);
      mk::Energies<double> e;
      EXPECT_EQ(mk::try_energies(dyn, ws, q, v, e), mk::Status::ok);
      r.most_kinetic = std::max(r.most_kinetic, e.kinetic);
      r.drift = std::max(r.drift, std::abs(total_energy(dyn, ws, q, v) - e0));
      r.inside = r.inside && mk::within_limits(dyn.arm(), q);
    }
    r.drift /= r.most_kinetic;
    return r;
  };
  const Run fine = run(1e-4), coarse = run(2e-4);
  EXPECT_TRUE(fine.inside && coarse.inside);
  EXPECT_GT(fine.most_kinetic, 1e-3);  // J: it moved
  EXPECT_LT(fine.drift, 1e-7);
  EXPECT_GT(coarse.drift / fine.drift, 12.0);
  EXPECT_LT(coarse.drift / fine.drift, 40.0);
  std::cout << "RK4 energy drift over " << kEnergyHorizon << " s, of the largest kinetic energy " << fine.most_kinetic
            << " J: " << fine.drift << " at dt = 1e-4, " << coarse.drift << " at 2e-4 (ratio "
            << coarse.drift / fine.drift << ")\n";
}

// With damping, E(T) - E(0) = -integral of v^T D v dt (Simpson's rule over the steps).
TEST(DynamicsPhysics, DampingRemovesExactlyItsDissipation) {
  const double d = 2.0;
  const auto dyn = prototype(d);
  mk::DynamicsWorkspace<Prototype> ws(dyn);
  Prototype::Joints q = bent_pose(), v = Prototype::Joints::Zero();
  const Prototype::Joints tau = kHoldingForce;
  const double e0 = total_energy(dyn, ws, q, v), dt = 1e-4;
  const int steps = 2 * static_cast<int>(kEnergyHorizon / (2 * dt));  // even, for Simpson's rule
  double dissipated = 0;
  for (int i = 0; i <= steps; ++i) {
    const double power = d * v.squaredNorm();
    dissipated += (i == 0 || i == steps ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0)) * power * dt / 3;
    if (i < steps) {
      ASSERT_EQ(mk::try_step(dyn, ws, q, v, tau, dt, mk::Integrator::rk4), mk::StepStatus::ok);
    }
  }
  const double lost = e0 - total_energy(dyn, ws, q, v);
  EXPECT_GT(lost, 0.0);
  EXPECT_LT(std::abs(lost - dissipated), 1e-4 * lost);
  std::cout << "energy lost " << lost << " J, dissipated " << dissipated << " J, relative difference "
            << std::abs(lost - dissipated) / lost << "\n";
}

// One inextensible section, gravity off, bending stiffness EI, a point mass at its tip: for small b
// the backbone at xi is p = L xi^2 b / 2 + O(b^2) and the slice tilts by xi b, so
//   M = m L^2 / 20 + I_t / 3 + m_b L^2 / 4  (per axis),  K = EI / L,  omega = sqrt(K / M)
// with I_t the slices' inertia about a transverse axis. The simulated period matches 2 pi / omega.
TEST(DynamicsPhysics, SmallOscillationsOfOneSectionAtTheHandDerivedFrequency) {
  using A = mk::Arm<double, 1, mk::Exact, mk::InextensibleBending>;
  const double L = 0.2, m = 0.1, r = 0.01, EI = 0.01, mb = 0.05;
  const A arm({mk::InextensibleBendingParametersd{}.with_length(L).with_max_bend(3.0)});
  mk::ArmDynamics<A>::PhysicsList physics;
  physics[0] = mk::SectionPhysics<double, 2>{}.with_mass(m).with_disc_inertia(r).with_bending_stiffness(EI);
  mk::ArmDynamics<A>::BodyList tips;
  tips[0] = mk::TipBody<double>::point_mass(mb);
  const mk::ArmDynamics<A> dyn(arm, physics, tips, Eigen::Vector3d::Zero());
  const double I_t = m * r * r / 4, M_hand = m * L * L / 20 + I_t / 3 + mb * L * L / 4,
               omega = std::sqrt(EI / L / M_hand);
  const Eigen::Matrix2d M = mk::mass_matrix(dyn, A::Joints::Zero());
  EXPECT_NEAR(M(0, 0), M_hand, 1e-14 * M_hand);
  EXPECT_NEAR(M(1, 1), M_hand, 1e-14 * M_hand);
  EXPECT_NEAR(M(0, 1), 0.0, 1e-14 * M_hand);
  // Release from b = (1e-4, 0): b_x(t) = 1e-4 cos(omega t); time the first four zero crossings.
  mk::DynamicsWorkspace<A> ws(dyn);
  A::Joints q(1e-4, 0.0), v = A::Joints::Zero();
  const double dt = 2e-4;
  std::vector<double> crossings;
  double t = 0;
  while (crossings.size() < 4) {
    const double before = q[0];
    ASSERT_EQ(mk::try_step(dyn, ws, q, v, A::Joints::Zero(), dt, mk::Integrator::rk4), mk::StepStatus::ok);
    t += dt;
    if ((before > 0) != (q[0] > 0)) crossings.push_back(t - dt * q[0] / (q[0] - before));
  }
  const double period = crossings[3] - crossings[1], want = 2 * M_PI / omega;
  EXPECT_NEAR(period, want, 1e-5 * want);
  std::cout << "period " << period << " s, hand-derived " << want << " s\n";
}

// Damped, under gravity and a constant actuator force, the arm settles where statics says.
TEST(DynamicsPhysics, ADampedSimulationSettlesAtTheStaticsAnswer) {
  const auto dyn = prototype(100.0, true);  // heavier than the default 15 N s/m, to settle in seconds
  mk::DynamicsWorkspace<Prototype> ws(dyn);
  Prototype::Joints tau;
  tau << 10, 20, 15, 12, 5, 20, 8, 14, 11;  // N: every actuator extends, inside its limits
  Prototype::Joints q = Prototype::Joints::Constant(0.02), v = Prototype::Joints::Zero();
  for (int i = 0; i < 15000; ++i) ASSERT_EQ(mk::try_step(dyn, ws, q, v, tau, 1e-3), mk::StepStatus::ok);
  Prototype::Joints q_static = Prototype::Joints::Constant(0.02);
  mk::StaticsReport report;
  const mk::StaticsStatus status = mk::try_equilibrium(dyn, ws, tau, q_static, {}, &report);
  ASSERT_EQ(status, mk::StaticsStatus::converged)
      << mk::to_string(status) << " after " << report.iterations << " iterations, residual " << report.residual;
  EXPECT_LT((q - q_static).cwiseAbs().maxCoeff(), 1e-6 * 0.06);
  Prototype::Joints hold;
  ASSERT_EQ(mk::try_holding_forces(dyn, ws, q_static, hold), mk::Status::ok);
  EXPECT_LT((hold - tau).cwiseAbs().maxCoeff(), 1e-9 * tau.cwiseAbs().maxCoeff());
  std::cout << "settled " << (q - q_static).cwiseAbs().maxCoeff() << " m from statics (" << report.iterations
            << " Newton iterations, residual " << report.residual << " N)\n";
}

// A proximal section a million times stiffer than its neighbour moves as a rigid link: the distal
// section swings as it would mounted on the proximal's straight tip.
TEST(DynamicsPhysics, AVeryStiffSectionBehavesAsTheRigidBodyItBecomes) {
  using Two = mk::Arm<double, 2, mk::Exact, mk::InextensibleBending>;
  using One = mk::Arm<double, 1, mk::Exact, mk::InextensibleBending>;
  const auto section = mk::InextensibleBendingParametersd{}.with_length(0.2).with_max_bend(3.0);
  Eigen::Isometry3d offset = Eigen::Isometry3d::Identity();
  offset.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Two two({section, section}, {offset, Eigen::Isometry3d::Identity()});
  const One one({section}, {Eigen::Isometry3d::Identity()}, Eigen::Translation3d(0, 0, 0.2) * offset);
  const auto soft = mk::SectionPhysics<double, 2>{}.with_mass(0.1).with_disc_inertia(0.01).with_bending_stiffness(0.01);
  auto stiff = soft;
  stiff.with_bending_stiffness(1e4);
  const mk::ArmDynamics<Two> dyn_two(two, {stiff, soft});
  const mk::ArmDynamics<One> dyn_one(one, {soft});
  mk::DynamicsWorkspace<Two> ws_two(dyn_two);
  mk::DynamicsWorkspace<One> ws_one(dyn_one);
  Two::Joints q2(0, 0, 0.6, -0.3), v2 = Two::Joints::Zero();
  One::Joints q1(0.6, -0.3), v1 = One::Joints::Zero();
  double proximal = 0, apart = 0, swing = 0;
  for (int i = 0; i < 5000; ++i) {  // 0.5 s, the distal section swinging under gravity
    ASSERT_EQ(mk::try_step(dyn_two, ws_two, q2, v2, Two::Joints::Zero(), 1e-4), mk::StepStatus::ok);
    ASSERT_EQ(mk::try_step(dyn_one, ws_one, q1, v1, One::Joints::Zero(), 1e-4), mk::StepStatus::ok);
    proximal = std::max(proximal, q2.head<2>().cwiseAbs().maxCoeff());
    apart = std::max(apart, (q2.tail<2>() - q1).cwiseAbs().maxCoeff());
    swing = std::max(swing, (q1 - One::Joints(0.6, -0.3)).norm());
  }
  EXPECT_LT(proximal, 1e-5);  // rad: the stiff section hardly bends
  EXPECT_LT(apart, 1e-4);     // rad, over a swing of 0.6 rad
  EXPECT_GT(swing, 0.1);      // it swung
  std::cout << "stiff section: its largest bend " << proximal << " rad, the distal's largest difference " << apart
            << " rad\n";
}

TEST(DynamicsInput, InvalidParametersAreRejectedWhereTheArmIsBuilt) {
  const auto arm = mk::paper::prototype_arm<double, mk::Modal<11>>();
  using A = std::decay_t<decltype(arm)>;
  auto expect_rejected = [&](auto change, const std::string& words) {
    mk::ArmDynamics<A>::PhysicsList list;
    list.fill(mk::paper::prototype_section_physics<double>());
    mk::ArmDynamics<A>::BodyList tips{};
    change(list[1], tips[1]);
    try {
      const mk::ArmDynamics<A> dyn(arm, list, tips);
      ADD_FAILURE() << "accepted: " << words;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("section 2"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  using P = mk::ArmDynamics<A>::Physics;
  using B = mk::TipBody<double>;
  expect_rejected([](P& p, B&) { p.mass = 0; }, "mass");
  expect_rejected([](P& p, B&) { p.mass = NAN; }, "not set?");
  expect_rejected([](P& p, B&) { p.slice_inertia = Eigen::Vector3d(1e-5, 1e-5, 3e-5); }, "not the inertia of a body");
  expect_rejected([](P& p, B&) { p.bending_stiffness = -1; }, "bending_stiffness");
  expect_rejected([](P& p, B&) { p.joint_damping[2] = -1; }, "joint_damping[2]");
  expect_rejected([](P& p, B&) { p.joint_stiffness[0] = INFINITY; }, "joint_stiffness[0]");
  expect_rejected([](P& p, B&) { p.limit_stiffness = -5; }, "limit_stiffness");
  expect_rejected([](P&, B& b) { b.mass = -0.1; }, "tip body mass");
  expect_rejected([](P&, B& b) { b.mass = 0.1, b.inertia << 1, 2, 0, 0, 1, 0, 0, 0, 1; }, "symmetric");
  EXPECT_THROW(mk::ArmDynamics<A>(arm, mk::ArmDynamics<A>::PhysicsList{}, {}, Eigen::Vector3d(0, NAN, 0)),
               std::invalid_argument);
}

TEST(DynamicsInput, TheHotPathReportsBadStatesAndDivergence) {
  const auto dyn = mk::paper::prototype_dynamics(mk::paper::prototype_arm<double, mk::Modal<11>>());
  using A = mk::Arm<double, 3, mk::Modal<11>, mk::Extensors>;
  mk::DynamicsWorkspace<A> ws(dyn);
  A::Joints q = A::Joints::Constant(0.02), v = A::Joints::Zero(), tau = A::Joints::Zero(), a = A::Joints::Constant(7);
  A::Joints bad = q;
  bad[4] = NAN;
  EXPECT_EQ(mk::try_forward_dynamics(dyn, ws, bad, v, tau, a), mk::Status::invalid_input);
  EXPECT_EQ(a, A::Joints::Constant(7)) << "outputs untouched";
  EXPECT_EQ(mk::try_inverse_dynamics(dyn, ws, q, bad, tau, a), mk::Status::invalid_input);
  EXPECT_EQ(mk::try_step(dyn, ws, q, v, bad, 1e-3), mk::StepStatus::invalid_input);
  EXPECT_EQ(mk::try_step(dyn, ws, q, v, tau, 0.0), mk::StepStatus::invalid_input);
  EXPECT_EQ(mk::try_step(dyn, ws, q, v, tau, NAN), mk::StepStatus::invalid_input);
  EXPECT_EQ(q, A::Joints::Constant(0.02));
  EXPECT_THROW(mk::forward_dynamics(dyn, bad, v, tau), std::invalid_argument);
  // A force no arm survives: the step that overflows says so and leaves the last finite state.
  const A::Joints huge = A::Joints::Constant(1e300);
  mk::StepStatus status = mk::StepStatus::ok;
  A::Joints last = q;
  for (int i = 0; i < 20 && (status == mk::StepStatus::ok || status == mk::StepStatus::beyond_limits); ++i) {
    last = q;
    status = mk::try_step(dyn, ws, q, v, huge, 1e-3, mk::Integrator::rk4);
  }
  EXPECT_EQ(status, mk::StepStatus::diverged);
  EXPECT_EQ(q, last);
  EXPECT_TRUE(q.allFinite());
  // Pushed past a limit by more than the penalty holds (1e4 N against 1e6 N/m: 10 mm, 17 % of the
  // range), the state advances and says so; so does statics.
  A::Joints push = A::Joints::Zero();
  push[0] = 1e4;
  A::Joints pushed = A::Joints::Constant(0.02), still = A::Joints::Zero();
  for (int i = 0; i < 300; ++i) status = mk::try_step(dyn, ws, pushed, still, push, 1e-3);
  EXPECT_EQ(status, mk::StepStatus::beyond_limits) << pushed.transpose();
  EXPECT_GT(pushed[0], 0.06 * 1.1);
  A::Joints settled = A::Joints::Constant(0.02);
  EXPECT_EQ(mk::try_equilibrium(dyn, ws, push, settled), mk::StaticsStatus::beyond_limits);
}

// simulate() is the loop of try_step with the callback's force, bit for bit; a diverging rollout
// stops with its status and the step that failed.
TEST(DynamicsPhysics, SimulateIsTheStepLoopWithItsForceCallback) {
  const auto dyn = mk::paper::prototype_dynamics(mk::paper::prototype_arm<double, mk::Modal<11>>());
  const Prototype::Joints q0 = bent_pose(), v0 = Prototype::Joints::Zero(), target = Prototype::Joints::Constant(0.03);
  auto pd = [&](double, const Prototype::Joints& q, const Prototype::Joints& v, Prototype::Joints& tau) {
    tau = 2000 * (target - q) - 20 * v;
  };
  const auto run = mk::simulate(dyn, q0, v0, 0.5, 1e-3, pd, mk::Integrator::semi_implicit_euler, 10);
  ASSERT_EQ(run.t.size(), 51u);
  mk::DynamicsWorkspace<Prototype> ws(dyn);
  Prototype::Joints q = q0, v = v0, tau;
  mk::StepStatus first = mk::StepStatus::ok;
  for (int i = 0; i < 500; ++i) {
    pd(i * 1e-3, q, v, tau);
    const mk::StepStatus s = mk::try_step(dyn, ws, q, v, tau, 1e-3);
    if (first == mk::StepStatus::ok) first = s;
    ASSERT_TRUE(s == mk::StepStatus::ok || s == mk::StepStatus::beyond_limits);
  }
  EXPECT_EQ(run.status, first);
  EXPECT_EQ(run.q.back(), q);
  EXPECT_EQ(run.v.back(), v);
  auto explode = [](double t, const Prototype::Joints&, const Prototype::Joints&, Prototype::Joints& tau) {
    tau.setConstant(t > 0.01 ? 1e300 : 0.0);
  };
  const auto bad = mk::simulate(dyn, q0, v0, 0.5, 1e-3, explode);
  EXPECT_EQ(bad.status, mk::StepStatus::diverged);
  EXPECT_GT(bad.failed_step, 9);
  EXPECT_LT(bad.t.size(), 501u);
  EXPECT_TRUE(bad.q.back().allFinite());
}

// JointPD on a hung plant 30 % heavier than the model it was built on: its holding force is the model's
// gravity and springs at the target, the gradient of a brute-force potential (tests/
// dynamics_brute_force.hpp, summed over 400 slices), and the closed loop settles off the target where
// its spring balances the plant's own potential (the plant's brute-force gradient): the mass error's
// offset, not the target. A force that returns false stops the rollout with invalid_input.
TEST(DynamicsPhysics, JointPDSettlesWhereItsSpringBalancesThePlantsPotential) {
  const auto arm = mk::paper::prototype_arm<double, mk::Modal<11>>();
  auto section = [](double mass) {
    auto p = mk::paper::prototype_section_physics<double>().with_mass(mass).with_disc_inertia(0.0125);
    p.with_joint_damping(100);  // heavier than the default 15 N s/m: the hung arm's swing settles in seconds
    return p.with_axial_stiffness(0.0, 0.15);  // the rest arc length the brute force's potential needs
  };
  mk::ArmDynamics<Prototype>::PhysicsList plant_physics, model_physics;
  plant_physics.fill(section(1.3 * mk::paper::kPrototypeSectionMass));
  model_physics.fill(section(mk::paper::kPrototypeSectionMass));
  const Eigen::Vector3d hung(0, 0, 9.81);  // from a ceiling: stable, where the upright arm buckles
  const mk::ArmDynamics<Prototype> plant(arm, plant_physics, {}, hung), model(arm, model_physics, {}, hung);
  const mk::test::BruteForceLagrangian<Prototype> plant_energy(plant), model_energy(model);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(9), step = Eigen::VectorXd::Constant(9, 1e-4);
  Prototype::Joints target;
  target << 0.02, 0.03, 0.04, 0.03, 0.03, 0.02, 0.01, 0.02, 0.03;
  const Prototype::Joints gains = Prototype::Joints::Constant(300), damping = Prototype::Joints::Constant(1);
  const mk::JointPD<Prototype> pd(model, target, gains, damping);
  const Eigen::VectorXd model_gradient = model_energy.bias_forces(target, zero, step);
  const double holding_error = (pd.holding_force() - model_gradient).norm() / model_gradient.norm();
  EXPECT_LT(holding_error, 1e-9);
  mk::DynamicsWorkspace<Prototype> ws(plant);
  Prototype::Joints q = target + Prototype::Joints::Constant(0.002), v = Prototype::Joints::Zero(), tau;
  int recorded = 0;
  auto count = [&](int, const Prototype::Joints&, const Prototype::Joints&) { ++recorded; };
  const mk::RolloutReport report =
      mk::try_rollout(plant, ws, q, v, tau, 20000, 1e-3, pd, count, mk::Integrator::semi_implicit_euler, 7);
  EXPECT_EQ(report.status, mk::StepStatus::ok);
  EXPECT_EQ(recorded, mk::recorded_states(20000, 7));
  const Eigen::VectorXd spring = gains.cwiseProduct(target - q) + pd.holding_force(),
                        plant_gradient = plant_energy.bias_forces(q, zero, step);
  const double offset = (q - target).cwiseAbs().maxCoeff(), imbalance = (spring - plant_gradient).norm();
  EXPECT_GT(offset, 1e-4) << "the heavier plant sags off the target";
  EXPECT_LT(imbalance, 1e-9 * plant_gradient.norm()) << (q - target).transpose();
  EXPECT_LT(v.norm(), 1e-6);
  std::cout << "JointPD on a 30 % heavier plant: settled " << offset << " m off the target, spring and potential "
            << "balance to " << imbalance << " N (holding force " << plant_gradient.norm()
            << " N); its holding force is "
            << "the model's potential gradient to " << holding_error << "\n";
  auto failing = [](int step, double, const Prototype::Joints&, const Prototype::Joints&, Prototype::Joints& t) {
    t.setZero();
    return step < 7;
  };
  const mk::RolloutReport stopped = mk::try_rollout(plant, ws, q, v, tau, 100, 1e-3, failing, count);
  EXPECT_EQ(stopped.status, mk::StepStatus::invalid_input);
  EXPECT_EQ(stopped.failed_step, 7);
  EXPECT_EQ(stopped.steps_taken, 7);
  EXPECT_EQ(mk::recorded_states(10, 3), 5);  // 0, 3, 6, 9 and the last, 10
  EXPECT_THROW(mk::JointPD<Prototype>(model, target, gains, Prototype::Joints::Constant(NAN)), std::invalid_argument);
}

// ComputedTorque with the simulated arm's own model turns the arm into e'' + kd e' + kp e = 0: from
// an offset start at rest on a constant path, the error decays as that linear system's does, up to
// the force held over each step while the stiff elastic and damping forces change: first order in dt.
TEST(DynamicsPhysics, ComputedTorqueWithTheArmsOwnModelGivesTheLinearErrorDynamics) {
  const auto dyn = mk::paper::prototype_dynamics(mk::paper::prototype_arm<double, mk::Modal<11>>());
  const double duration = 0.2, kp = 100, kd = 20;  // critically damped: e(t) = e0 (1 + 10 t) exp(-10 t)
  const double linear = 0.005 * (1 + 10 * duration) * std::exp(-10 * duration);
  const Prototype::Joints goal = Prototype::Joints::Constant(0.03);
  auto deviation = [&](double dt) {
    const int steps = static_cast<int>(std::lround(duration / dt));
    std::vector<double> path_q, zeros(static_cast<std::size_t>(9 * steps), 0.0);
    for (int i = 0; i < steps; ++i) path_q.insert(path_q.end(), goal.data(), goal.data() + 9);
    mk::ComputedTorque<Prototype> control(dyn, path_q.data(), zeros.data(), zeros.data(), steps,
                                          Prototype::Joints::Constant(kp), Prototype::Joints::Constant(kd));
    mk::DynamicsWorkspace<Prototype> ws(dyn);
    Prototype::Joints q = goal + Prototype::Joints::Constant(0.005), v = Prototype::Joints::Zero(), tau;
    auto none = [](int, const Prototype::Joints&, const Prototype::Joints&) {};
    const mk::RolloutReport report = mk::try_rollout(dyn, ws, q, v, tau, steps, dt, control, none, mk::Integrator::rk4);
    EXPECT_EQ(report.status, mk::StepStatus::ok);
    return (q - goal).array().abs().maxCoeff() - linear;
  };
  const double coarse = deviation(1e-4), fine = deviation(5e-5);
  std::cout << "computed torque: error at 0.2 s off the linear " << linear << " by " << coarse << " (dt 1e-4), " << fine
            << " (dt 5e-5)\n";
  EXPECT_NEAR(fine / coarse, 0.5, 0.15);  // measured 0.59: first order, with some of the second
  EXPECT_LT(std::abs(fine), 0.2 * linear);
}

// The controller's model is not the plant: a 50 g payload it does not know of and 20 % heavier
// sections. Holding a fixed goal, the loop settles where the plant's statics meet the controller's
// law: h(q, 0) = M_model(q) kp (goal - q) + h_model(q, 0), so the error it keeps is
// kp^-1 M_model^-1 (h - h_model) at the settled q: predicted from the two arms' statics, not from
// the rollout. With the plant's own model that error would be zero.
TEST(DynamicsPhysics, ComputedTorqueOnAPerturbedPlantKeepsThePredictedError) {
  const auto model = mk::paper::prototype_dynamics(mk::paper::prototype_arm<double, mk::Modal<11>>());
  mk::ArmDynamics<Prototype>::PhysicsList heavier;
  for (int k = 0; k < 3; ++k) {
    heavier[k] = model.physics(k);
    heavier[k].mass *= 1.2;
  }
  mk::ArmDynamics<Prototype>::BodyList payload;
  payload[2] = mk::TipBody<double>::point_mass(0.05);
  const mk::ArmDynamics<Prototype> plant(model.arm(), heavier, payload);
  const double kp = 1e4, kd = 200, dt = 1e-3;  // critically damped at 100 rad/s
  const int steps = 2000;                      // 2 s: the error's transient, exp(-100 t), is gone
  const Prototype::Joints goal = Prototype::Joints::Constant(0.03);
  std::vector<double> path_q, zeros(static_cast<std::size_t>(9 * steps), 0.0);
  for (int i = 0; i < steps; ++i) path_q.insert(path_q.end(), goal.data(), goal.data() + 9);
  mk::ComputedTorque<Prototype> control(model, path_q.data(), zeros.data(), zeros.data(), steps,
                                        Prototype::Joints::Constant(kp), Prototype::Joints::Constant(kd));
  mk::DynamicsWorkspace<Prototype> ws(plant);
  Prototype::Joints q = goal, v = Prototype::Joints::Zero(), tau;
  auto none = [](int, const Prototype::Joints&, const Prototype::Joints&) {};
  const mk::RolloutReport report =
      mk::try_rollout(plant, ws, q, v, tau, steps, dt, control, none, mk::Integrator::implicit_midpoint);
  ASSERT_EQ(report.status, mk::StepStatus::ok);
  EXPECT_LT(v.cwiseAbs().maxCoeff(), 1e-9) << "settled";
  Prototype::Joints h, h_model;
  ASSERT_EQ(mk::try_holding_forces(plant, ws, q, h), mk::Status::ok);
  mk::DynamicsWorkspace<Prototype> model_ws(model);
  ASSERT_EQ(mk::try_holding_forces(model, model_ws, q, h_model), mk::Status::ok);
  const Prototype::Joints predicted = mk::mass_matrix(model, q).ldlt().solve(h - h_model) / kp;
  const Prototype::Joints error = goal - q;
  EXPECT_GT(error.cwiseAbs().maxCoeff(), 1e-4) << "the model's error shows";
  EXPECT_LT((error - predicted).cwiseAbs().maxCoeff(), 1e-9 * error.cwiseAbs().maxCoeff());
  std::cout << "computed torque on a perturbed plant: settled error " << error.cwiseAbs().maxCoeff()
            << " m, off the prediction by " << (error - predicted).cwiseAbs().maxCoeff() << " m\n";
}
