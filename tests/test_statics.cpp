// Statics judged from outside the code: forward statics against an independent minimiser (NLopt's
// derivative-free BOBYQA on the brute-force potential of dynamics_brute_force.hpp, nothing of
// dynamics/) on 10 seeded cases per kind; the stability of an equilibrium against the buckling
// criterion of an upright section under gravity, derived by hand, and against the brute-force
// potential's Hessian; the least tendon tensions against an optimiser's (SLSQP).

#include <gtest/gtest.h>

#include <nlopt.h>

#include <algorithm>
#include <cmath>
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
constexpr int kCases = 2;  // the sanitizers' run: the same checks, fewer of them
#else
constexpr int kCases = 10;
#endif

// The minimum of V(q) - tau . q that BOBYQA finds from start, within a box around the limits wide
// enough for the penalty to be what stops it.
template <class A>
std::vector<double> minimise(const mk::test::BruteForceLagrangian<A>& brute, const mk::ArmDynamics<A>& dyn,
                             const typename A::Joints& tau, const typename A::Joints& start, double& energy) {
  struct Objective {
    const mk::test::BruteForceLagrangian<A>& brute;
    const typename A::Joints& tau;
    static double f(unsigned n, const double* x, double*, void* data) {
      const auto& self = *static_cast<const Objective*>(data);
      const typename A::Joints q = Eigen::Map<const Eigen::VectorXd>(x, n);
      return self.brute.potential(q) - self.tau.dot(q);
    }
  } objective{brute, tau};
  const unsigned n = static_cast<unsigned>(dyn.num_joints());
  const Eigen::VectorXd range = dyn.upper_limits() - dyn.lower_limits();
  std::vector<double> lo(n), hi(n), step(n), x(start.data(), start.data() + n);
  for (unsigned j = 0; j < n; ++j) {
    lo[j] = dyn.lower_limits()[j] - 0.2 * range[j];
    hi[j] = dyn.upper_limits()[j] + 0.2 * range[j];
    step[j] = 0.02 * range[j];
  }
  // Restarted from its own answer until that stops improving: one run can stall at the penalty's
  // kink, where its quadratic model is wrong.
  energy = HUGE_VAL;
  for (int run = 0; run < 8; ++run) {
    nlopt_opt opt = nlopt_create(NLOPT_LN_BOBYQA, n);
    nlopt_set_min_objective(opt, &Objective::f, &objective);
    nlopt_set_lower_bounds(opt, lo.data());
    nlopt_set_upper_bounds(opt, hi.data());
    nlopt_set_initial_step(opt, step.data());
    nlopt_set_xtol_rel(opt, 1e-12);
    nlopt_set_maxeval(opt, 40000);
    double found = 0;
    const nlopt_result result = nlopt_optimize(opt, x.data(), &found);
    nlopt_destroy(opt);
    EXPECT_GT(result, 0) << "BOBYQA: " << nlopt_result_to_string(result);
    const bool improved = found < energy - 1e-15 * std::abs(found);
    energy = std::min(energy, found);
    if (!improved) break;
  }
  return x;
}

// The two answers agree to about sqrt(2 dV / curvature), dV the energy's resolution: 1e-4 of the
// range on the flattest of these arms. The energy is the sharper test: BOBYQA finds none lower.
struct Worst {
  double distance = 0;     // max |q_bobyqa - q_statics| / range
  double energy_gap = -1;  // max (V_statics - V_bobyqa) / |V|: > 0 where BOBYQA found lower
};

// Forces that a random pose needs to be held, so that the minimum is somewhere in the middle of the
// feasible set; both start from the straight pose.
template <class Kind>
void expect_minimiser_agreement(std::uint64_t seed, Worst& worst) {
  std::mt19937_64 rng(seed);
  const auto arm = mk::test::sample_arm<mk::Exact, Kind>(2, rng);
  using A = std::decay_t<decltype(arm)>;
  const mk::ArmDynamics<A> dyn = mk::test::sample_dynamics(arm, rng);
  mk::DynamicsWorkspace<A> ws(dyn);
  const mk::test::BruteForceLagrangian<A> brute(dyn);
  typename A::Joints tau(dyn.num_joints());
  ASSERT_EQ(mk::try_holding_forces(dyn, ws, mk::test::random_joints(dyn, rng), tau), mk::Status::ok);
  const typename A::Joints start = mk::test::straight_joints(dyn);
  typename A::Joints q = start;
  mk::StaticsReport report;
  const mk::StaticsStatus status = mk::try_equilibrium(dyn, ws, tau, q, {}, &report);
  ASSERT_TRUE(status == mk::StaticsStatus::converged || status == mk::StaticsStatus::beyond_limits)
      << mk::to_string(status);
  EXPECT_GT(report.smallest_curvature, 0.0) << "a minimum";
  // From the same start BOBYQA may settle in another basin (a tendon arm bent the other way), so two
  // checks: from the straight pose it finds no lower energy; from the answer moved by 1 % of the
  // range it comes back to the answer.
  const double statics_energy = brute.potential(q) - tau.dot(q);
  double from_start = 0, from_near = 0;
  minimise(brute, dyn, tau, start, from_start);
  const Eigen::VectorXd range = dyn.upper_limits() - dyn.lower_limits();
  std::uniform_real_distribution<double> u(-0.01, 0.01);
  typename A::Joints near = q;
  for (int j = 0; j < near.size(); ++j) near[j] += u(rng) * range[j];
  const std::vector<double> x = minimise(brute, dyn, tau, near, from_near);
  const double distance =
      (Eigen::Map<const Eigen::VectorXd>(x.data(), dyn.num_joints()) - q).cwiseAbs().cwiseQuotient(range).maxCoeff();
  const double gap = (statics_energy - std::min(from_start, from_near)) / std::abs(statics_energy);
  EXPECT_LT(distance, 1e-4) << "seed " << seed;
  EXPECT_LT(gap, 1e-12) << "seed " << seed << ": the minimiser found lower energy than the statics' answer";
  worst.distance = std::max(worst.distance, distance);
  worst.energy_gap = std::max(worst.energy_gap, gap);
}

template <class Kind>
void check_kind() {
  Worst worst;
  for (int c = 0; c < kCases; ++c) expect_minimiser_agreement<Kind>(8100 + 7 * c, worst);
  std::cout << Kind::name() << ": " << kCases << " cases, worst |q - q_bobyqa| " << worst.distance
            << " of the range, worst energy gap " << worst.energy_gap << " of |V|\n";
}

}  // namespace

TEST(Statics, ForwardStaticsFindsTheMinimumAnIndependentMinimiserFinds) {
  check_kind<mk::Extensors>();
  check_kind<mk::SegmentedExtensors>();
  check_kind<mk::ExtensibleBending>();
  check_kind<mk::InextensibleBending>();
  check_kind<mk::TendonPairs>();
}

namespace {

// One inextensible section of length L standing upright under gravity, with a tip mass: the arc's
// heights are L sin(b xi) / b, so V = EI |b|^2 / (2 L) + m g L (1 - cos b) / b^2 + m_b g L sin(b) / b,
// whose curvature at b = 0 is EI / L - g L (m / 12 + m_b / 3) in every bending direction: it
// buckles when that is negative.
struct Upright {
  using A = mk::Arm<double, 1, mk::Exact, mk::InextensibleBending>;
  static constexpr double L = 0.2, m = 0.1, mb = 0.05, g = 9.81;
  static double curvature(double EI) { return EI / L - g * L * (m / 12 + mb / 3); }
  static mk::ArmDynamics<A> make(double EI) {
    const A arm{{mk::InextensibleBendingParametersd{}.with_length(L).with_max_bend(3.0)}};
    mk::ArmDynamics<A>::PhysicsList physics;
    physics[0] = mk::SectionPhysics<double, 2>{}.with_mass(m).with_disc_inertia(0.01).with_bending_stiffness(EI);
    mk::ArmDynamics<A>::BodyList tips;
    tips[0] = mk::TipBody<double>::point_mass(mb);
    return mk::ArmDynamics<A>(arm, physics, tips, Eigen::Vector3d(0, 0, -g));
  }
};

}  // namespace

// Stiff enough, the straight pose is a minimum; too soft, a saddle that inverse statics holds and
// calls unstable, and that forward statics started there reports as unstable; started a little off
// it, forward statics falls to the bent minimum. The curvature against the hand-derived one.
TEST(Statics, AnUprightSectionBucklesWhereItsHandDerivedCurvatureSaysSo) {
  for (const double EI : {0.02, 0.005}) {
    const auto dyn = Upright::make(EI);
    mk::DynamicsWorkspace<Upright::A> ws(dyn);
    const Upright::A::Joints straight = Upright::A::Joints::Zero();
    mk::StaticStability stability;
    ASSERT_EQ(mk::try_static_stability(dyn, ws, straight, stability), mk::Status::ok);
    const double want = Upright::curvature(EI);
    EXPECT_NEAR(stability.smallest_curvature, want, 1e-7 * EI / Upright::L) << "EI " << EI;
    EXPECT_EQ(stability.stable, want > 0) << "EI " << EI;

    Upright::A::Joints tau, q = straight;
    ASSERT_EQ(mk::try_holding_forces(dyn, ws, q, tau), mk::Status::ok);
    EXPECT_LT(tau.cwiseAbs().maxCoeff(), 1e-15) << "upright, nothing holds it";
    mk::StaticsReport report;
    EXPECT_EQ(mk::try_equilibrium(dyn, ws, tau, q, {}, &report),
              want > 0 ? mk::StaticsStatus::converged : mk::StaticsStatus::unstable);
    EXPECT_NEAR(report.smallest_curvature, want, 1e-7 * EI / Upright::L);

    q << 0.01, 0.0;
    EXPECT_EQ(mk::try_equilibrium(dyn, ws, tau, q, {}, &report), mk::StaticsStatus::converged);
    EXPECT_GT(report.smallest_curvature, 0.0);
    if (want > 0) {
      EXPECT_LT(q.norm(), 1e-9) << "back upright";
    } else {
      // The bent equilibrium: EI b / L = the gravity torques' derivative of V_g, by hand in b alone.
      const double b = q.norm();
      const double dVg =
          Upright::m * Upright::g * Upright::L * (b * std::sin(b) - 2 * (1 - std::cos(b))) / (b * b * b) +
          Upright::mb * Upright::g * Upright::L * (b * std::cos(b) - std::sin(b)) / (b * b);
      EXPECT_GT(b, 0.1) << "it fell";
      EXPECT_NEAR(EI * b / Upright::L + dVg, 0.0, 1e-10) << "bent to " << b << " rad";
    }
    mk::StaticStability untouched;
    untouched.smallest_curvature = 42;
    const Upright::A::Joints bad(NAN, 0.0);
    EXPECT_EQ(mk::try_static_stability(dyn, ws, bad, untouched), mk::Status::invalid_input);
    EXPECT_EQ(untouched.smallest_curvature, 42) << "bad input leaves the answer untouched";
    static_assert(noexcept(mk::try_static_stability(dyn, ws, bad, untouched)));
    std::cout << "EI " << EI << ": curvature at the straight pose " << stability.smallest_curvature << " (by hand "
              << want << "), forward statics from 0.01 rad ends at |b| = " << q.norm() << " rad\n";
  }
}

namespace {

// The smallest eigenvalue of the brute-force potential's Hessian, by central second differences.
template <class A>
double brute_force_smallest_curvature(const mk::test::BruteForceLagrangian<A>& brute, const mk::ArmDynamics<A>& dyn,
                                      const typename A::Joints& q) {
  const int n = dyn.num_joints();
  const Eigen::VectorXd h = 1e-4 * (dyn.upper_limits() - dyn.lower_limits());
  Eigen::MatrixXd H(n, n);
  auto V = [&](int i, double si, int j, double sj) {
    typename A::Joints x = q;
    x[i] += si * h[i];
    x[j] += sj * h[j];
    return brute.potential(x);
  };
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      H(i, j) = (V(i, 1, j, 1) - V(i, 1, j, -1) - V(i, -1, j, 1) + V(i, -1, j, -1)) / (4 * h[i] * h[j]);
    }
  }
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>((H + H.transpose()) / 2).eigenvalues()[0];
}

}  // namespace

// The same arm with its bending stiffness times factor.
template <class A>
mk::ArmDynamics<A> stiffened(const mk::ArmDynamics<A>& dyn, double factor) {
  typename mk::ArmDynamics<A>::PhysicsList physics;
  typename mk::ArmDynamics<A>::BodyList tips;
  for (int k = 0; k < dyn.num_sections(); ++k) {
    physics.push_back(dyn.physics(k));
    physics.back().bending_stiffness *= factor;
    tips.push_back(dyn.tip_body(k));
  }
  return mk::ArmDynamics<A>(dyn.arm(), physics, tips, dyn.gravity());
}

// Inverse statics on tendon arms under sideways gravity, soft and stiff: many of the poses that
// constant tensions can hold on the soft ones are saddles. Each pose's smallest curvature against the
// brute-force potential's.
TEST(Statics, HoldingPosesOfATendonArmAreCalledStableOrSaddlesAsTheBruteForceSays) {
  int saddles = 0, poses = 0;
  double worst = 0;
  for (int c = 0; c < kCases; ++c) {
    std::mt19937_64 rng(8300 + c);
    const auto arm = mk::test::sample_arm<mk::Exact, mk::TendonPairs>(2, rng);
    using A = std::decay_t<decltype(arm)>;
    const mk::ArmDynamics<A> dyn = stiffened(mk::test::sample_dynamics(arm, rng), c % 2 == 0 ? 1.0 : 100.0);
    mk::DynamicsWorkspace<A> ws(dyn);
    const mk::test::BruteForceLagrangian<A> brute(dyn);
    for (int i = 0; i < 4; ++i, ++poses) {
      const typename A::Joints q = mk::test::random_joints(dyn, rng);
      mk::StaticStability stability;
      ASSERT_EQ(mk::try_static_stability(dyn, ws, q, stability), mk::Status::ok);
      const double want = brute_force_smallest_curvature(brute, dyn, q);
      const double error = std::abs(stability.smallest_curvature - want) / stability.largest_curvature;
      EXPECT_LT(error, 1e-5) << "case " << c << ", pose " << i;
      EXPECT_EQ(stability.stable, want > 0) << "case " << c << ", pose " << i << ": curvature " << want;
      worst = std::max(worst, error);
      saddles += want < 0;
    }
  }
  EXPECT_GT(saddles, 0);
  EXPECT_LT(saddles, poses);
  std::cout << saddles << " of " << poses << " holding poses are saddles; smallest curvature against the brute "
            << "force's to " << worst << " of the largest\n";
}

namespace {

// min |t|^2 over t >= floor with W^T t = tau, by NLopt's SLSQP, W^T column by column from the drive's
// joint forces of one unit tension at a time.
template <class Drive>
Eigen::VectorXd optimised_tensions(Drive& drive, const Eigen::VectorXd& tau, double floor) {
  const int m = drive.num_tendons(), n = static_cast<int>(tau.size());
  Eigen::MatrixXd WT(n, m);
  for (int i = 0; i < m; ++i) {
    typename Drive::Tensions unit = Drive::Tensions::Unit(m, i);
    typename Drive::Joints column(n);
    EXPECT_EQ(drive.try_joint_forces(unit, column), mk::Status::ok);
    WT.col(i) = column;
  }
  struct Problem {
    Eigen::MatrixXd WT;
    Eigen::VectorXd tau;
    static double objective(unsigned size, const double* x, double* grad, void*) {
      double f = 0;
      for (unsigned i = 0; i < size; ++i) {
        f += x[i] * x[i];
        if (grad != nullptr) grad[i] = 2 * x[i];
      }
      return f;
    }
    static void balance(unsigned rows, double* result, unsigned size, const double* x, double* grad, void* data) {
      const auto& p = *static_cast<const Problem*>(data);
      const Eigen::Map<const Eigen::VectorXd> t(x, size);
      Eigen::Map<Eigen::VectorXd>(result, rows) = p.WT * t - p.tau;
      if (grad != nullptr) {  // row-major: d result_r / d x_i at grad[r * size + i]
        for (unsigned r = 0; r < rows; ++r) {
          for (unsigned i = 0; i < size; ++i) grad[r * size + i] = p.WT(r, i);
        }
      }
    }
  } problem{WT, tau};
  nlopt_opt opt = nlopt_create(NLOPT_LD_SLSQP, static_cast<unsigned>(m));
  nlopt_set_min_objective(opt, &Problem::objective, nullptr);
  const std::vector<double> tolerances(static_cast<std::size_t>(n), 1e-12 * tau.cwiseAbs().maxCoeff());
  nlopt_add_equality_mconstraint(opt, static_cast<unsigned>(n), &Problem::balance, &problem, tolerances.data());
  nlopt_set_lower_bound(opt, 0, floor);
  for (int i = 0; i < m; ++i) nlopt_set_lower_bound(opt, static_cast<unsigned>(i), floor);
  nlopt_set_xtol_rel(opt, 1e-14);
  nlopt_set_maxeval(opt, 5000);
  std::vector<double> x(static_cast<std::size_t>(m), floor + 1.0);
  double f = 0;
  const nlopt_result result = nlopt_optimize(opt, x.data(), &f);
  nlopt_destroy(opt);
  // At the answer its last steps are at rounding: the answer is then judged by the comparison.
  EXPECT_TRUE(result > 0 || result == NLOPT_ROUNDOFF_LIMITED) << "SLSQP: " << nlopt_result_to_string(result);
  return Eigen::Map<const Eigen::VectorXd>(x.data(), m);
}

}  // namespace

// The least tensions (opposite tendons' difference on the one that pulls, by the drive's closed form)
// against an optimiser's least-norm tensions >= 0 (or >= a pretension) that give the same force, on
// three-section tendon arms with twisted offsets holding random poses under sideways gravity.
TEST(Statics, LeastTensionsAreTheLeastAnOptimiserFinds) {
  using Three = mk::Arm<double, 3, mk::Exact, mk::TendonPairs>;
  double worst = 0;
  for (int c = 0; c < kCases; ++c) {
    std::mt19937_64 rng(8500 + c);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Three::SectionList sections;
    Three::OffsetList offsets;
    for (int k = 0; k < 3; ++k) {
      sections[k] =
          mk::TendonPairsParametersd{}.with_length(0.12 + 0.05 * u(rng)).with_radius(0.008).with_max_pull(0.012);
      offsets[k] = Eigen::Isometry3d(Eigen::AngleAxisd(3 * u(rng), Eigen::Vector3d::UnitZ()));
    }
    const Three arm(sections, offsets);
    mk::ArmDynamics<Three>::PhysicsList list;
    for (auto& p : list)
      p = mk::SectionPhysics<double, 2>{}
              .with_mass(0.03 + 0.05 * u(rng))
              .with_disc_inertia(0.01)
              .with_bending_stiffness(0.01 + 0.1 * u(rng));
    const mk::ArmDynamics<Three> dyn(arm, list, {}, Eigen::Vector3d(0, -9.81, 0));
    mk::DynamicsWorkspace<Three> ws(dyn);
    mk::TendonDrive<Three> drive(arm);
    Three::Joints hold;
    ASSERT_EQ(mk::try_holding_forces(dyn, ws, mk::test::random_joints(dyn, rng), hold), mk::Status::ok);
    for (const double pretension : {0.0, 0.5}) {
      mk::TendonDrive<Three>::Tensions t;
      ASSERT_EQ(drive.try_least_tensions(hold, t, pretension), mk::TensionStatus::ok);
      const Eigen::VectorXd want = optimised_tensions(drive, hold, pretension);
      const double error = (t - want).cwiseAbs().maxCoeff() / t.cwiseAbs().maxCoeff();
      EXPECT_LT(error, 1e-9) << "case " << c << ", pretension " << pretension << "\n"
                             << t.transpose() << "\n"
                             << want.transpose();
      worst = std::max(worst, error);
    }
  }
  std::cout << "least tensions against SLSQP's: worst " << worst << " of the largest tension\n";
}
