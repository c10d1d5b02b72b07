// The Python package's single-configuration pose and jacobian allocate nothing on the C++ side: its
// arm type (python/src/arm/typed_arm.hpp, the class behind every Python Arm, runtime-sized) keeps a
// workspace, the Jacobian and the joints, sized when the arm is built. (The numpy output, unless
// `out=` is given, is Python's allocation, made before these calls.)
#include <gtest/gtest.h>

#include "allocation_counter.hpp"  // first: it configures Eigen
#include "arm/typed_arm.hpp"
#include "dynamics/typed_dynamics.hpp"  // the module's dynamics/kinds/*.cpp: here, implicitly
#include "test_support.hpp"

namespace mk = modalkin;

namespace {

template <class ArmType>
void expect_typed_arm_allocation_free(const ArmType& arm) {
  const mk::python::TypedArm<ArmType> bound(arm, "test");
  std::mt19937_64 rng(8);
  const int n = bound.num_joints();
  Eigen::VectorXd& q = bound.joints_scratch();
  ASSERT_EQ(q.size(), n);
  double T[16], T2[16];
  std::vector<double> J(static_cast<std::size_t>(6 * n));
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd drawn = mk::test::random_feasible(arm, rng);
    const long allocations = mk::test::count_allocations([&] {
      q = drawn;  // what the binding's copy_row does: into storage of the right size
      EXPECT_EQ(bound.pose(q, 1.5, mk::JointFrame::after_offset, T), mk::Status::ok);
      EXPECT_EQ(bound.jacobian(q, 2.0, mk::JointFrame::after_offset, J.data(), T2), mk::Status::ok);
    });
    EXPECT_EQ(allocations, 0) << "trial " << trial;
  }
  // The dynamics' single calls, as the binding makes them: into the scratch of the arm's size.
  mk::python::DynamicsSpec spec;
  mk::python::PhysicsSpec physics;
  physics.mass = 0.05;
  physics.slice_inertia = Eigen::Vector3d(1e-6, 1e-6, 2e-6);
  physics.joint_stiffness = Eigen::VectorXd::Constant(1, 100.0);
  spec.physics.assign(static_cast<std::size_t>(bound.num_sections()), physics);
  const std::unique_ptr<mk::python::AnyDynamics> dynamics(bound.new_dynamics(spec));
  const int m = dynamics->num_joints();
  std::vector<double> M(static_cast<std::size_t>(m * m)), out(static_cast<std::size_t>(m));
  Eigen::VectorXd &x = dynamics->scratch(0), &v = dynamics->scratch(1), &f = dynamics->scratch(2);
  x = 0.5 * (dynamics->lower_limits() + dynamics->upper_limits());
  v.setConstant(0.01);
  f.setConstant(0.5);
  mk::Energies<double> e;
  const long allocations = mk::test::count_allocations([&] {
    EXPECT_EQ(dynamics->mass_matrix(x, M.data()), mk::Status::ok);
    EXPECT_EQ(dynamics->forward_dynamics(x, v, f, out.data()), mk::Status::ok);
    EXPECT_EQ(dynamics->inverse_dynamics(x, v, f, out.data()), mk::Status::ok);
    EXPECT_EQ(dynamics->energies(x, v, e), mk::Status::ok);
  });
  EXPECT_EQ(allocations, 0) << "dynamics";
}

TEST(PythonArm, KinematicsAndDynamicsAllocateNothing) {
  constexpr double pi = 3.14159265358979323846;
  using Inextensible = mk::Arm<double, Eigen::Dynamic, mk::Exact, mk::InextensibleBending>;
  using Pairs = mk::Arm<double, Eigen::Dynamic, mk::Modal<11>, mk::TendonPairs>;
  const auto i = mk::InextensibleBendingParametersd{}.with_length(0.12).with_max_bend(pi / 2);
  const auto t = mk::TendonPairsParametersd{}.with_length(0.12).with_radius(0.008).with_max_pull(0.012);
  expect_typed_arm_allocation_free(mk::paper::prototype_arm_dynamic<double, mk::Modal<11>>(3));
  expect_typed_arm_allocation_free(Inextensible(Inextensible::SectionList{i, i}));
  expect_typed_arm_allocation_free(mk::RoutedArm<Pairs>(Pairs(Pairs::SectionList{t, t})));
}

}  // namespace
