// What the dynamics' own identities cannot show, judged from outside: the Coriolis matrix against the
// Christoffel symbols of the brute-force mass matrix (dynamics_brute_force.hpp) and M_dot - 2C skew
// with that M_dot; the derivatives of forward and inverse dynamics against finite differences of the
// whole call; for every kind.

#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <random>
#include <type_traits>
#include <vector>

#include "dynamics_arms.hpp"
#include "dynamics_brute_force.hpp"
#include "modalkin/dynamics/dynamics.hpp"

namespace mk = modalkin;

namespace {

#ifdef MODALKIN_SANITIZED
constexpr int kTrials = 1;  // the sanitizers' run: the same checks, fewer states
#else
constexpr int kTrials = 3;
#endif

double relative(const Eigen::MatrixXd& got, const Eigen::MatrixXd& want) {
  return (got - want).cwiseAbs().maxCoeff() / std::max(want.cwiseAbs().maxCoeff(), 1e-300);
}

// d/ds f(s) at 0 by the seven-point central difference, Richardson-extrapolated (error h^8).
template <class F>
Eigen::MatrixXd rate(F&& f, double h) {
  auto seven = [&](double s) {
    return Eigen::MatrixXd((-f(-3 * s) + 9 * f(-2 * s) - 45 * f(-s) + 45 * f(s) - 9 * f(2 * s) + f(3 * s)) / (60 * s));
  };
  return (64 * seven(h / 2) - seven(h)) / 63;
}

struct Worst {
  double christoffel = 0, skew = 0;
};

// C_ij = sum_k Gamma_ijk v_k, Gamma_ijk = (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i) / 2, with dM/dq_k by
// differences of the brute force's M (its kinetic energy summed over 400 slices, by polarisation).
template <class Kind>
void expect_brute_force_christoffel(std::uint64_t seed, Worst& worst) {
  std::mt19937_64 rng(seed);
  const auto arm = mk::test::sample_arm<mk::Exact, Kind>(2, rng);
  using A = std::decay_t<decltype(arm)>;
  const mk::ArmDynamics<A> dyn = mk::test::sample_dynamics(arm, rng);
  const mk::test::BruteForceLagrangian<A> brute(dyn);
  const int n = dyn.num_joints();
  const Eigen::VectorXd range = dyn.upper_limits() - dyn.lower_limits();
  for (int trial = 0; trial < kTrials; ++trial) {
    const typename A::Joints q = mk::test::random_joints(dyn, rng), v = mk::test::random_velocity(dyn, rng);
    std::vector<Eigen::MatrixXd> dM(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) {
      dM[static_cast<std::size_t>(k)] = rate(
          [&](double s) {
            typename A::Joints x = q;
            x[k] += s;
            return Eigen::MatrixXd(brute.mass_matrix(x));
          },
          0.01 * range[k]);
    }
    Eigen::MatrixXd C = Eigen::MatrixXd::Zero(n, n), M_dot = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        for (int k = 0; k < n; ++k) {
          const auto& Mk = dM[static_cast<std::size_t>(k)];
          C(i, j) +=
              0.5 * (Mk(i, j) + dM[static_cast<std::size_t>(j)](i, k) - dM[static_cast<std::size_t>(i)](j, k)) * v[k];
          M_dot(i, j) += Mk(i, j) * v[k];
        }
      }
    }
    const Eigen::MatrixXd got = mk::coriolis_matrix(dyn, q, v);
    const double christoffel = relative(got, C);
    const Eigen::MatrixXd S = M_dot - 2 * got;
    const double skew = (S + S.transpose()).cwiseAbs().maxCoeff() / M_dot.cwiseAbs().maxCoeff();
    EXPECT_LT(christoffel, 1e-9) << Kind::name() << ", trial " << trial;  // the differences' error
    EXPECT_LT(skew, 1e-9) << Kind::name() << ", trial " << trial;
    worst.christoffel = std::max(worst.christoffel, christoffel);
    worst.skew = std::max(worst.skew, skew);
  }
}

}  // namespace

TEST(DynamicsOutside, CoriolisIsTheChristoffelMatrixOfTheBruteForceMassMatrix) {
  Worst worst;
  expect_brute_force_christoffel<mk::Extensors>(2100, worst);
  expect_brute_force_christoffel<mk::SegmentedExtensors>(2200, worst);
  expect_brute_force_christoffel<mk::ExtensibleBending>(2300, worst);
  expect_brute_force_christoffel<mk::InextensibleBending>(2400, worst);
  expect_brute_force_christoffel<mk::TendonPairs>(2500, worst);
  std::cout << "C against the brute force's Christoffel matrix: worst " << worst.christoffel
            << " of |C|; M_dot - 2C skew to " << worst.skew << " of |M_dot| (brute-force M_dot)\n";
}

namespace {

struct DerivativeWorst {
  double forward = 0, inverse = 0;
};

// Each partial times a random direction against seven-point differences of the whole call along it.
template <class Kind>
void expect_finite_difference_derivatives(std::uint64_t seed, DerivativeWorst& worst) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const auto arm = mk::test::sample_arm<mk::Exact, Kind>(3, rng);
  using A = std::decay_t<decltype(arm)>;
  using Joints = typename A::Joints;
  const mk::ArmDynamics<A> dyn = mk::test::sample_dynamics(arm, rng);
  mk::DerivativeWorkspace<A> dws(dyn);
  mk::DynamicsWorkspace<A> ws(dyn);
  const int n = dyn.num_joints();
  const Eigen::VectorXd range = dyn.upper_limits() - dyn.lower_limits();
  for (int trial = 0; trial < kTrials; ++trial) {
    const Joints q = mk::test::random_joints(dyn, rng), v = mk::test::random_velocity(dyn, rng);
    Joints tau(n), a(n), dq(n), dv(n), dtau(n), out(n);
    for (int j = 0; j < n; ++j) {
      tau[j] = normal(rng);
      dq[j] = normal(rng) * range[j];
      dv[j] = normal(rng) * range[j];
      dtau[j] = normal(rng);
    }
    Eigen::MatrixXd da_dq(n, n), da_dv(n, n), da_dtau(n, n), dt_dq(n, n), dt_dv(n, n);
    ASSERT_EQ(mk::try_forward_dynamics_derivatives(dyn, dws, q, v, tau, a, da_dq, da_dv, da_dtau), mk::Status::ok);
    ASSERT_EQ(mk::try_inverse_dynamics_derivatives(dyn, dws, q, v, a, dt_dq, dt_dv), mk::Status::ok);
    const double h = 1e-3;  // of the direction, whose joints are of the order of their range
    auto fd = [&](const Joints& x, const Joints& y, const Joints& z) {
      EXPECT_EQ(mk::try_forward_dynamics(dyn, ws, x, y, z, out), mk::Status::ok);
      return Eigen::MatrixXd(out);
    };
    auto id = [&](const Joints& x, const Joints& y) {
      EXPECT_EQ(mk::try_inverse_dynamics(dyn, ws, x, y, a, out), mk::Status::ok);
      return Eigen::MatrixXd(out);
    };
    const double forward =
        std::max({relative(da_dq * dq, rate([&](double s) { return fd(q + s * dq, v, tau); }, h)),
                  relative(da_dv * dv, rate([&](double s) { return fd(q, v + s * dv, tau); }, h)),
                  relative(da_dtau * dtau, rate([&](double s) { return fd(q, v, tau + s * dtau); }, h))});
    const double inverse = std::max({relative(dt_dq * dq, rate([&](double s) { return id(q + s * dq, v); }, h)),
                                     relative(dt_dv * dv, rate([&](double s) { return id(q, v + s * dv); }, h))});
    EXPECT_LT(forward, 1e-8) << Kind::name() << ", trial " << trial;
    EXPECT_LT(inverse, 1e-8) << Kind::name() << ", trial " << trial;
    worst.forward = std::max(worst.forward, forward);
    worst.inverse = std::max(worst.inverse, inverse);
  }
}

}  // namespace

TEST(DynamicsOutside, DerivativesAreTheFiniteDifferencesOfTheWholeCall) {
  DerivativeWorst worst;
  expect_finite_difference_derivatives<mk::Extensors>(3100, worst);
  expect_finite_difference_derivatives<mk::SegmentedExtensors>(3200, worst);
  expect_finite_difference_derivatives<mk::ExtensibleBending>(3300, worst);
  expect_finite_difference_derivatives<mk::InextensibleBending>(3400, worst);
  expect_finite_difference_derivatives<mk::TendonPairs>(3500, worst);
  std::cout << "derivatives against differences of the whole call: forward dynamics " << worst.forward
            << ", inverse dynamics " << worst.inverse << "\n";
}
