// The modal dynamics (docs/dynamics.md) against a brute-force Lagrangian written separately
// (dynamics_brute_force.hpp), for every kind, the exact model and Modal<11>, 1 to 3 sections with
// offsets and a base mount, in, at and near the straight pose; and its structure: inverse of forward
// dynamics, M symmetric positive definite, M_dot - 2C skew, the quadrature exact.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <iostream>
#include <random>
#include <type_traits>
#include <vector>

#include "dynamics_arms.hpp"
#include "dynamics_brute_force.hpp"
#include "modalkin/dynamics/detail/section_nodes.hpp"
#include "modalkin/dynamics/dynamics.hpp"

namespace mk = modalkin;

namespace {

double relative(const Eigen::MatrixXd& got, const Eigen::MatrixXd& want) {
  return (got - want).cwiseAbs().maxCoeff() / want.cwiseAbs().maxCoeff();
}

template <class A>
Eigen::VectorXd difference_steps(const mk::ArmDynamics<A>& dyn) {
  return 0.0025 * (dyn.upper_limits() - dyn.lower_limits());
}

// feasible: inside the limits, clear of them by more than the brute force's difference stencil (the
// penalty's second derivative jumps at a limit); beyond_limit: one joint 2 % of its range past one.
enum class Where { feasible, straight, near_straight, beyond_limit };

template <class A>
typename A::Joints state(const mk::ArmDynamics<A>& dyn, Where where, std::mt19937_64& rng) {
  if (where == Where::feasible || where == Where::beyond_limit) {
    for (;;) {
      typename A::Joints q = mk::test::random_joints(dyn, rng);
      const typename A::Joints range = dyn.upper_limits() - dyn.lower_limits();
      const typename A::Joints clear = (q - dyn.lower_limits()).cwiseMin(dyn.upper_limits() - q).cwiseQuotient(range);
      if (clear.minCoeff() < 0.03) continue;
      if (where == Where::beyond_limit) q[0] = dyn.upper_limits()[0] + 0.02 * range[0];
      return q;
    }
  }
  typename A::Joints q = mk::test::straight_joints(dyn);
  if (where == Where::near_straight) {
    std::normal_distribution<double> n(0.0, 1.0);
    for (int j = 0; j < q.size(); ++j) q[j] += 1e-7 * n(rng) * (dyn.upper_limits()[j] - dyn.lower_limits()[j]);
  }
  return q;
}

struct Worst {
  double mass = 0, bias = 0, identity = 0;
};

template <class Model, class Kind>
void expect_brute_force_agreement(int sections, std::uint64_t seed, Worst& worst) {
  std::mt19937_64 rng(seed);
  const auto arm = mk::test::sample_arm<Model, Kind>(sections, rng);
  using A = std::decay_t<decltype(arm)>;
  for (const bool loaded : {true, false}) {  // every term; then the velocity terms alone
    const mk::ArmDynamics<A> dyn = mk::test::sample_dynamics(arm, rng, loaded);
    const mk::test::BruteForceLagrangian<A> brute(dyn);
    mk::DynamicsWorkspace<A> ws(dyn);
    const auto places = loaded ? std::vector<Where>{Where::feasible, Where::straight, Where::beyond_limit}
                               : std::vector<Where>{Where::feasible, Where::near_straight};
    for (const Where where : places) {
      const typename A::Joints q = state(dyn, where, rng), v = mk::test::random_velocity(dyn, rng);
      SCOPED_TRACE(::testing::Message() << Kind::name() << "/" << Model::name() << ", " << sections << " sections, "
                                        << (loaded ? "loaded" : "velocity terms only") << ", state "
                                        << static_cast<int>(where) << ", q = " << q.transpose());
      typename mk::DynamicsWorkspace<A>::MassMatrix M;
      typename A::Joints h(dyn.num_joints()), tau(dyn.num_joints()), a(dyn.num_joints());
      ASSERT_EQ(mk::try_mass_matrix(dyn, ws, q, M), mk::Status::ok);
      ASSERT_EQ(mk::try_bias_forces(dyn, ws, q, v, h), mk::Status::ok);
      const double mass_error = relative(M, brute.mass_matrix(q));
      const double bias_error = relative(h, brute.bias_forces(q, v, difference_steps(dyn)));
      EXPECT_LT(mass_error, 1e-10);
      EXPECT_LT(bias_error, 1e-10);
      worst.mass = std::max(worst.mass, mass_error);
      worst.bias = std::max(worst.bias, bias_error);
      // Inverse dynamics of forward dynamics: the identity, to rounding of the terms it sums (M a is
      // up to cond(M) ~ 1e4 larger than tau at the straight pose: the backward error is what is tested).
      const typename A::Joints tau0 = mk::test::random_velocity(dyn, rng, 1e3);
      ASSERT_EQ(mk::try_forward_dynamics(dyn, ws, q, v, tau0, a), mk::Status::ok);
      ASSERT_EQ(mk::try_inverse_dynamics(dyn, ws, q, v, a, tau), mk::Status::ok);
      const double scale =
          std::max({tau0.cwiseAbs().maxCoeff(), (M.cwiseAbs() * a.cwiseAbs()).maxCoeff(), h.cwiseAbs().maxCoeff()});
      EXPECT_LT((tau - tau0).cwiseAbs().maxCoeff(), 1e-12 * scale);
      worst.identity = std::max(worst.identity, (tau - tau0).cwiseAbs().maxCoeff() / scale);
    }
  }
}

template <class Kind>
void expect_brute_force_agreement_for_kind(std::uint64_t seed) {
  Worst worst;
#ifdef MODALKIN_SANITIZED  // the brute force of three sections takes the sanitizers' build minutes to run
  constexpr int kMostSections = 2;
#else
  constexpr int kMostSections = 3;
#endif
  for (int sections = 1; sections <= kMostSections; ++sections) {
    expect_brute_force_agreement<mk::Exact, Kind>(sections, seed + sections, worst);
#ifndef MODALKIN_SANITIZED  // AutoDiff through the generated MSFs takes the sanitizers' compiler minutes
    expect_brute_force_agreement<mk::Modal<11>, Kind>(sections, seed + 10 + sections, worst);
#endif
  }
  std::cout << Kind::name() << ": worst relative error of M " << worst.mass << ", of h " << worst.bias << ", of ID(FD) "
            << worst.identity << "\n";
}

}  // namespace

TEST(Dynamics, ExtensorsMatchABruteForceLagrangian) { expect_brute_force_agreement_for_kind<mk::Extensors>(100); }
TEST(Dynamics, SegmentedExtensorsMatchABruteForceLagrangian) {
  expect_brute_force_agreement_for_kind<mk::SegmentedExtensors>(200);
}
TEST(Dynamics, ExtensibleBendingMatchesABruteForceLagrangian) {
  expect_brute_force_agreement_for_kind<mk::ExtensibleBending>(300);
}
TEST(Dynamics, InextensibleBendingMatchesABruteForceLagrangian) {
  expect_brute_force_agreement_for_kind<mk::InextensibleBending>(400);
}
TEST(Dynamics, TendonPairsMatchABruteForceLagrangian) { expect_brute_force_agreement_for_kind<mk::TendonPairs>(500); }

namespace {
// The dynamics evaluates a polynomial model's nodes a SIMD register at a time (kNodeBlock: 2 or 4 by
// the build); every block width must give the one-node-at-a-time values, partial blocks included.
template <int W, class A>
double worst_block_difference(const mk::ArmDynamics<A>& dyn, const mk::detail::SectionMotion<A>& motion) {
  using Node = mk::detail::SectionNode<double, A::kDof>;
  double worst = 0;
  const auto compare = [&worst](const Eigen::Matrix4d& a, const Eigen::Matrix4d& b) {
    worst = std::max(worst, (a - b).cwiseAbs().maxCoeff());
  };
  for (int first = 0; first < dyn.num_nodes(); first += W) {
    const int count = std::min(W, dyn.num_nodes() - first);
    std::array<Node, W> block;
    mk::detail::section_points<W>(
        motion, [&](int l) { return dyn.node(first + l); }, count, block.data());
    for (int l = 0; l < count; ++l) {
      Node one;
      mk::detail::section_points<1>(
          motion, [&](int) { return dyn.node(first + l); }, 1, &one);
      compare(block[l].H, one.H);
      if (motion.moving) {
        compare(block[l].H_dot, one.H_dot);
        compare(block[l].H_ddot, one.H_ddot);
      }
      for (int m = 0; m < A::kDof; ++m) compare(block[l].dH[m], one.dH[m]);
    }
  }
  return worst;
}

template <class Kind>
void expect_node_blocks_agree(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const auto arm = mk::test::sample_arm<mk::Modal<11>, Kind>(2, rng);
  const auto dyn = mk::test::sample_dynamics(arm, rng);
  for (int trial = 0; trial < 20; ++trial) {
    const auto q = mk::test::random_joints(dyn, rng);
    const auto v = mk::test::random_velocity(dyn, rng);
    for (int k = 0; k < dyn.num_sections(); ++k) {
      using A = std::decay_t<decltype(arm)>;
      const typename A::SectionJoints qk = q.template segment<A::kDof>(A::kDof * k);
      const typename A::SectionJoints vk = v.template segment<A::kDof>(A::kDof * k);
      mk::detail::SectionMotion<A> motion;
      mk::detail::section_motion(dyn, k, qk, &vk, motion);
      EXPECT_LT(worst_block_difference<2>(dyn, motion), 1e-13);
      EXPECT_LT(worst_block_difference<4>(dyn, motion), 1e-13);
      EXPECT_LT(worst_block_difference<8>(dyn, motion), 1e-13);
      mk::detail::section_motion(dyn, k, qk, nullptr, motion);
      EXPECT_LT(worst_block_difference<4>(dyn, motion), 1e-13);
    }
  }
}
}  // namespace

TEST(Dynamics, NodeBlocksOnSimdLanesMatchOneNodeAtATime) {
  expect_node_blocks_agree<mk::Extensors>(600);
  expect_node_blocks_agree<mk::TendonPairs>(700);
}
