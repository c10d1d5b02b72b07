// Four independent tendons per section (dynamics/tendon_drive.hpp): their pulls against the
// shortening of each tendon's path measured geometrically (a polyline through the library's poses,
// offset to the tendon's hole); their generalised forces against virtual work on those measured
// pulls; slack tendons carrying nothing; the least tensions >= 0 that hold a pose under gravity (and
// forward statics with them returning to it); the motor-space dynamics of a RoutedArm; bad input.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "modalkin/dynamics/dynamics.hpp"
#include "modalkin/dynamics/tendon_drive.hpp"
#include "modalkin/modalkin.hpp"

namespace mk = modalkin;

namespace {

using Chain = mk::Arm<double, 3, mk::Exact, mk::TendonPairs>;
using Drive = mk::TendonDrive<Chain>;

Chain sample_chain() {
  Chain::SectionList s;
  for (int k = 0; k < 3; ++k) {
    s[k] = mk::TendonPairsParametersd{}
               .with_length(0.15 + 0.02 * k)
               .with_radius(0.012 - 0.002 * k)
               .with_max_pull(0.012 - 0.002 * k);
  }
  Chain::OffsetList o;
  o[0] = Eigen::Translation3d(0, 0, 0.004) * Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ());
  o[1] = Eigen::Isometry3d(Eigen::AngleAxisd(-0.9, Eigen::Vector3d::UnitZ()));
  o[2] = Eigen::Isometry3d::Identity();
  return Chain(s, o);
}

// Tendon 4k + c's path length: its hole (angle c * 90 degrees, radius r_k, in section k's frame) as
// seen in each section j <= k through the offsets between them, carried along j's backbone frames.
double path_length(const Chain& arm, const Chain::Joints& q, int tendon, int segments = 1000) {
  const int k = tendon / 4, c = tendon % 4;
  const double a = c * M_PI / 2, r = arm.section(k).radius;
  double length = 0;
  for (int j = 0; j <= k; ++j) {
    Eigen::Vector3d hole(r * std::cos(a), r * std::sin(a), 0);
    for (int i = k - 1; i >= j; --i) hole = arm.joint_offset(i).linear() * hole;
    Eigen::Vector3d last = mk::pose(arm, q, double(j), mk::JointFrame::after_offset) * hole;
    for (int m = 1; m <= segments; ++m) {
      const double xi = j + double(m) / segments;
      const Eigen::Isometry3d T = mk::pose(arm, q, xi, mk::JointFrame::before_offset);
      const Eigen::Vector3d p = T * hole;
      length += (p - last).norm();
      last = p;
    }
  }
  return length;
}

Chain::Joints random_pulls(const Chain& arm, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Chain::Joints q;
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector2d d(u(rng), u(rng));
    d *= 0.7 * arm.section(k).max_pull / std::max(1.0, d.norm());
    q.segment<2>(2 * k) = d;
  }
  return q;
}

}  // namespace

TEST(TendonDrive, PullsAreTheGeometricShorteningOfEachTendonsPath) {
  const Chain arm = sample_chain();
  Drive drive(arm);
  std::mt19937_64 rng(3);
  const Chain::Joints straight = Chain::Joints::Zero();
  Drive::Tensions rest;
  for (int i = 0; i < 12; ++i) rest[i] = path_length(arm, straight, i);
  double worst = 0;
  for (int trial = 0; trial < 3; ++trial) {
    const Chain::Joints q = random_pulls(arm, rng);
    Drive::Tensions pulls;
    drive.pulls(q, pulls);
    for (int i = 0; i < 12; ++i) {
      const double measured = rest[i] - path_length(arm, q, i);
      EXPECT_NEAR(pulls[i], measured, 2e-7) << "tendon " << i;
      worst = std::max(worst, std::abs(pulls[i] - measured));
    }
  }
  std::cout << "worst |pull - measured shortening| " << worst << " m\n";
}

TEST(TendonDrive, GeneralisedForcesAreTheVirtualWorkOfTheTensions) {
  const Chain arm = sample_chain();
  Drive drive(arm);
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(0.0, 5.0);
  const Chain::Joints q = random_pulls(arm, rng);
  Drive::Tensions t;
  for (int i = 0; i < 12; ++i) t[i] = i % 3 == 0 ? 0.0 : u(rng);  // some slack
  Chain::Joints tau;
  ASSERT_EQ(drive.try_joint_forces(t, tau), mk::Status::ok);
  const double h = 1e-4;
  for (int j = 0; j < 6; ++j) {  // tau_j = sum_i t_i d(shortening_i)/dq_j, from measured lengths
    Chain::Joints plus = q, minus = q;
    plus[j] += h;
    minus[j] -= h;
    double work = 0;
    for (int i = 0; i < 12; ++i) {
      if (t[i] != 0) work += t[i] * (path_length(arm, minus, i) - path_length(arm, plus, i)) / (2 * h);
    }
    EXPECT_NEAR(tau[j], work, 1e-4 * t.maxCoeff()) << "joint " << j;
  }
}

TEST(TendonDrive, ASlackTendonCarriesNoTension) {
  const Chain arm = sample_chain();
  Drive drive(arm, 2000.0);
  std::mt19937_64 rng(5);
  const Chain::Joints q = random_pulls(arm, rng);
  Drive::Tensions pulls, motors, t;
  drive.pulls(q, pulls);
  motors = pulls;
  motors[0] += 1e-3;  // reeled in past the path: stretched by 1 mm
  motors[2] -= 1e-3;  // let out: slack
  ASSERT_EQ(drive.try_tensions(motors, q, t), mk::Status::ok);
  EXPECT_NEAR(t[0], 2.0, 1e-9);
  EXPECT_EQ(t[2], 0.0);
  for (int i = 0; i < 12; ++i) EXPECT_GE(t[i], 0.0);
}

TEST(TendonDrive, LeastTensionsHoldAPoseUnderGravityAndStaticsReturnsToIt) {
  using Two = mk::Arm<double, 2, mk::Exact, mk::TendonPairs>;
  const auto section = mk::TendonPairsParametersd{}.with_length(0.18).with_radius(0.01).with_max_pull(0.015);
  const Two arm({section, section},
                {Eigen::Isometry3d(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ())), Eigen::Isometry3d::Identity()});
  mk::ArmDynamics<Two>::PhysicsList physics;
  physics.fill(mk::SectionPhysics<double, 2>{}.with_mass(0.04).with_disc_inertia(0.01).with_bending_stiffness(0.1));
  mk::ArmDynamics<Two>::BodyList tips;
  tips[1] = mk::TipBody<double>::point_mass(0.05);
  const mk::ArmDynamics<Two> dyn(arm, physics, tips, Eigen::Vector3d(0, -9.81, 0));  // gravity across the arm
  mk::DynamicsWorkspace<Two> ws(dyn);
  mk::TendonDrive<Two> drive(arm, std::numeric_limits<double>::infinity(), 50.0);
  const Two::Joints target(0.006, -0.002, 0.004, 0.003);
  Two::Joints hold;
  ASSERT_EQ(mk::try_holding_forces(dyn, ws, target, hold), mk::Status::ok);
  mk::TendonDrive<Two>::Tensions t;
  ASSERT_EQ(drive.try_least_tensions(hold, t), mk::TensionStatus::ok);
  Two::Joints tau;
  ASSERT_EQ(drive.try_joint_forces(t, tau), mk::Status::ok);
  EXPECT_LT((tau - hold).cwiseAbs().maxCoeff(), 1e-12 * hold.cwiseAbs().maxCoeff());
  for (int i = 0; i < 8; i += 4) {  // opposite tendons: never both pulling in the least tensions
    EXPECT_EQ(std::min(t[i], t[i + 2]), 0.0);
    EXPECT_EQ(std::min(t[i + 1], t[i + 3]), 0.0);
  }
  // Least: any other tensions >= 0 giving tau add the same amount to both tendons of a pair.
  mk::TendonDrive<Two>::Tensions more = t;
  more[1] += 0.3;
  more[3] += 0.3;
  ASSERT_EQ(drive.try_joint_forces(more, tau), mk::Status::ok);
  EXPECT_LT((tau - hold).cwiseAbs().maxCoeff(), 1e-12 * hold.cwiseAbs().maxCoeff());
  EXPECT_GT(more.norm(), t.norm());
  // With a pretension every tendon is taut and tau is unchanged.
  mk::TendonDrive<Two>::Tensions taut;
  ASSERT_EQ(drive.try_least_tensions(hold, taut, 1.0), mk::TensionStatus::ok);
  EXPECT_GE(taut.minCoeff(), 1.0);
  ASSERT_EQ(drive.try_joint_forces(taut, tau), mk::Status::ok);
  EXPECT_LT((tau - hold).cwiseAbs().maxCoeff(), 1e-12 * hold.cwiseAbs().maxCoeff());
  // Forward statics under those tensions, from the straight pose, settles at the target.
  Two::Joints q = Two::Joints::Zero();
  ASSERT_EQ(mk::try_equilibrium(dyn, ws, tau, q), mk::StaticsStatus::converged);
  EXPECT_LT((q - target).cwiseAbs().maxCoeff(), 1e-9);
  // Motors that cannot pull that hard: the tensions are given, and the status says so.
  mk::TendonDrive<Two> weak(arm, std::numeric_limits<double>::infinity(), 0.5 * t.maxCoeff());
  EXPECT_EQ(weak.try_least_tensions(hold, t), mk::TensionStatus::above_max_tension);
  ASSERT_EQ(weak.try_joint_forces(t, tau), mk::Status::ok);
  EXPECT_LT((tau - hold).cwiseAbs().maxCoeff(), 1e-12 * hold.cwiseAbs().maxCoeff());
}

TEST(TendonDrive, MotorSpaceDynamicsIsTheChainsThroughTheRouting) {
  const Chain arm = sample_chain();
  const mk::RoutedArm<Chain> routed(arm);
  mk::ArmDynamics<Chain>::PhysicsList physics;
  physics.fill(mk::SectionPhysics<double, 2>{}.with_mass(0.03).with_disc_inertia(0.01).with_bending_stiffness(0.05));
  const mk::ArmDynamics<Chain> dyn(arm, physics);
  mk::DynamicsWorkspace<Chain> ws(dyn);
  std::mt19937_64 rng(6);
  const Chain::Joints q = random_pulls(arm, rng), v = 0.1 * random_pulls(arm, rng);
  const Chain::Joints mu = routed.motors(q), mu_dot = routed.motors(v), f = Chain::Joints::LinSpaced(6, -1, 2);
  Chain::Joints mu_ddot;
  ASSERT_EQ(mk::try_forward_dynamics_in_motor_space(dyn, routed, ws, mu, mu_dot, f, mu_ddot), mk::Status::ok);
  // In motor coordinates: M_mu mu_ddot + h_mu = f, with M_mu = R^-T M R^-1 and h_mu = R^-T h.
  const Eigen::MatrixXd Rinv = routed.chain_joint_map();
  const Eigen::MatrixXd M_mu = Rinv.transpose() * mk::mass_matrix(dyn, q) * Rinv;
  const Eigen::VectorXd h_mu = Rinv.transpose() * mk::bias_forces(dyn, q, v);
  EXPECT_LT((M_mu * mu_ddot + h_mu - f).cwiseAbs().maxCoeff(), 1e-10 * f.cwiseAbs().maxCoeff());
}

TEST(TendonDrive, BadInputIsRejected) {
  const Chain arm = sample_chain();
  EXPECT_THROW(Drive(arm, -1.0), std::invalid_argument);
  EXPECT_THROW(Drive(arm, 100.0, 0.0), std::invalid_argument);
  EXPECT_THROW(Drive(arm, std::nan("")), std::invalid_argument);
  Chain::OffsetList tilted;
  tilted.fill(Eigen::Isometry3d(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX())));
  EXPECT_THROW(Drive(Chain(arm.sections(), tilted)), std::invalid_argument);
  Drive drive(arm);  // force-controlled: no tendon stiffness
  Drive::Tensions t = Drive::Tensions::Ones(), out = Drive::Tensions::Constant(7.0);
  Chain::Joints tau = Chain::Joints::Constant(7.0);
  t[3] = -0.1;  // a tendon cannot push
  EXPECT_EQ(drive.try_joint_forces(t, tau), mk::Status::invalid_input);
  t[3] = std::nan("");
  EXPECT_EQ(drive.try_joint_forces(t, tau), mk::Status::invalid_input);
  EXPECT_EQ(drive.try_tensions(Drive::Tensions::Zero(), Chain::Joints::Zero(), out), mk::Status::invalid_input);
  tau[0] = std::nan("");
  EXPECT_EQ(drive.try_least_tensions(tau, out), mk::TensionStatus::invalid_input);
  EXPECT_EQ(drive.try_least_tensions(Chain::Joints::Zero(), out, -1.0), mk::TensionStatus::invalid_input);
  EXPECT_TRUE((out.array() == 7.0).all());
  EXPECT_EQ(tau[1], 7.0);
}
