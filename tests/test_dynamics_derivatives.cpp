// The derivatives of forward dynamics (dynamics/derivatives.hpp: the recursion in dual numbers, then
// -M^-1 dID) against Eigen's AutoDiff through the whole of forward dynamics (the recursion, then the
// Cholesky solve) in the library's scalar templating: a different differentiation by a different
// route, for every kind with the exact model and two with Modal<11>, at feasible and straight poses.

#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <random>

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "dynamics_arms.hpp"
#include "modalkin/dynamics/dynamics.hpp"

namespace mk = modalkin;

namespace {

using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;

// d/ds FD(q + s dq, v + s dv, tau + s dtau) at s = 0, by AutoDiff through forward_dynamics.
template <class A, class ADDynamics>
Eigen::VectorXd autodiff_direction(const ADDynamics& dyn_ad, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                   const Eigen::VectorXd& tau, const Eigen::VectorXd& dq, const Eigen::VectorXd& dv,
                                   const Eigen::VectorXd& dtau) {
  using J = Eigen::Matrix<AD, Eigen::Dynamic, 1>;
  const auto seeded = [](const Eigen::VectorXd& x, const Eigen::VectorXd& dx) {
    J y(x.size());
    for (int i = 0; i < x.size(); ++i) y[i] = AD(x[i], Eigen::Matrix<double, 1, 1>(dx[i]));
    return y;
  };
  const J a = mk::forward_dynamics(dyn_ad, seeded(q, dq), seeded(v, dv), seeded(tau, dtau));
  Eigen::VectorXd da(a.size());
  for (int i = 0; i < a.size(); ++i) da[i] = a[i].derivatives()[0];
  return da;
}

double relative(const Eigen::VectorXd& got, const Eigen::VectorXd& want) {
  return (got - want).cwiseAbs().maxCoeff() / std::max(want.cwiseAbs().maxCoeff(), 1e-300);
}

struct Worst {
  double dq = 0, dv = 0, dtau = 0;
};

template <class Model, class Kind>
void expect_autodiff_agreement(int sections, std::uint64_t seed, Worst& worst) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  const auto arm = mk::test::sample_arm<Model, Kind>(sections, rng);
  using A = std::decay_t<decltype(arm)>;
  const mk::ArmDynamics<A> dyn = mk::test::sample_dynamics(arm, rng);
  const auto dyn_ad = dyn.template cast<AD>();
  mk::DerivativeWorkspace<A> dws(dyn);
  const int joints = dyn.num_joints();
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd q = trial == 0 ? mk::test::straight_joints(dyn) : mk::test::random_joints(dyn, rng);
    const Eigen::VectorXd v = mk::test::random_velocity(dyn, rng);
    Eigen::VectorXd tau(joints);
    for (int j = 0; j < joints; ++j) tau[j] = n(rng);
    Eigen::VectorXd a(joints);
    Eigen::MatrixXd da_dq(joints, joints), da_dv(joints, joints), da_dtau(joints, joints);
    ASSERT_EQ(mk::try_forward_dynamics_derivatives(dyn, dws, q, v, tau, a, da_dq, da_dv, da_dtau), mk::Status::ok);
    EXPECT_LT(relative(a, mk::forward_dynamics(dyn, q, v, tau)), 1e-14);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(joints);
    for (int direction = 0; direction < 2; ++direction) {
      Eigen::VectorXd d(joints);
      for (int j = 0; j < joints; ++j) d[j] = n(rng) * (dyn.upper_limits()[j] - dyn.lower_limits()[j]);
      const double eq = relative(da_dq * d, autodiff_direction<A>(dyn_ad, q, v, tau, d, zero, zero));
      const double ev = relative(da_dv * d, autodiff_direction<A>(dyn_ad, q, v, tau, zero, d, zero));
      const double et = relative(da_dtau * d, autodiff_direction<A>(dyn_ad, q, v, tau, zero, zero, d));
      EXPECT_LT(eq, 1e-10) << Kind::name() << " " << sections << " sections, trial " << trial;
      EXPECT_LT(ev, 1e-10) << Kind::name() << " " << sections << " sections, trial " << trial;
      EXPECT_LT(et, 1e-10) << Kind::name() << " " << sections << " sections, trial " << trial;
      worst.dq = std::max(worst.dq, eq);
      worst.dv = std::max(worst.dv, ev);
      worst.dtau = std::max(worst.dtau, et);
    }
  }
}

// The model enters the derivatives only through its evaluation at the nodes, which the dynamics tests
// check for every kind and model; here Modal<11> for the kinds whose maps differ most (extensors'
// lengths, tendon pulls), since AutoDiff through the generated MSFs is the build's slowest compile.
template <class Kind, bool kWithModal>
void expect_autodiff_agreement_for_kind(std::uint64_t seed) {
  Worst worst;
  for (int sections : {1, 3}) {
    expect_autodiff_agreement<mk::Exact, Kind>(sections, seed + sections, worst);
#ifndef MODALKIN_SANITIZED  // AutoDiff through the generated MSFs takes the sanitizers' compiler minutes
    if constexpr (kWithModal) expect_autodiff_agreement<mk::Modal<11>, Kind>(sections, seed + 10 + sections, worst);
#endif
  }
  std::cout << Kind::name() << ": worst relative error against AutoDiff of da/dq " << worst.dq << ", da/dv " << worst.dv
            << ", da/dtau " << worst.dtau << "\n";
}

}  // namespace

TEST(DynamicsDerivatives, ExtensorsMatchAutoDiff) { expect_autodiff_agreement_for_kind<mk::Extensors, true>(1100); }
TEST(DynamicsDerivatives, SegmentedExtensorsMatchAutoDiff) {
  expect_autodiff_agreement_for_kind<mk::SegmentedExtensors, false>(1200);
}
TEST(DynamicsDerivatives, ExtensibleBendingMatchesAutoDiff) {
  expect_autodiff_agreement_for_kind<mk::ExtensibleBending, false>(1300);
}
TEST(DynamicsDerivatives, InextensibleBendingMatchesAutoDiff) {
  expect_autodiff_agreement_for_kind<mk::InextensibleBending, false>(1400);
}
TEST(DynamicsDerivatives, TendonPairsMatchAutoDiff) { expect_autodiff_agreement_for_kind<mk::TendonPairs, true>(1500); }

TEST(DynamicsDerivatives, BadInputIsRejectedAndLeavesTheOutputs) {
  std::mt19937_64 rng(7);
  const auto arm = mk::test::sample_arm<mk::Exact, mk::Extensors>(2, rng);
  using A = std::decay_t<decltype(arm)>;
  const mk::ArmDynamics<A> dyn = mk::test::sample_dynamics(arm, rng);
  const mk::ArmDynamics<A> other = dyn;  // equal, but not the one the workspace was built for
  mk::DerivativeWorkspace<A> dws(dyn);
  const int joints = dyn.num_joints();
  const Eigen::VectorXd q = mk::test::random_joints(dyn, rng), v = Eigen::VectorXd::Zero(joints);
  Eigen::VectorXd tau = Eigen::VectorXd::Ones(joints), a = Eigen::VectorXd::Constant(joints, 7.0);
  Eigen::MatrixXd X = Eigen::MatrixXd::Constant(joints, joints, 7.0), Y = X, Z = X, small(joints - 1, joints);
  EXPECT_EQ(mk::try_forward_dynamics_derivatives(other, dws, q, v, tau, a, X, Y, Z), mk::Status::invalid_input);
  EXPECT_EQ(mk::try_forward_dynamics_derivatives(dyn, dws, q, v, tau, a, small, Y, Z), mk::Status::invalid_input);
  tau[1] = std::nan("");
  EXPECT_EQ(mk::try_forward_dynamics_derivatives(dyn, dws, q, v, tau, a, X, Y, Z), mk::Status::invalid_input);
  EXPECT_EQ(mk::try_inverse_dynamics_derivatives(dyn, dws, q, tau, v, X, Y), mk::Status::invalid_input);
  EXPECT_TRUE((a.array() == 7.0).all() && (X.array() == 7.0).all() && (Y.array() == 7.0).all() &&
              (Z.array() == 7.0).all());
  EXPECT_THROW(mk::forward_dynamics_derivatives(dyn, q, v, tau), std::invalid_argument);
}
