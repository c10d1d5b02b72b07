// Zero heap allocations on the hot path (test_no_allocation.cpp says how they are counted) for every
// section kind and the routed arm, at a compile-time section count and at a runtime one given the
// workspaces made beforehand (Workspace, PositionWorkspace, SensingWorkspace), shape sensing included.
#include <gtest/gtest.h>

#include "allocation_counter.hpp"  // first: it configures Eigen
#include "modalkin/paper/prototype.hpp"
#include "modalkin/sensing/shape_sensing.hpp"
#include "test_support.hpp"

namespace mk = modalkin;

namespace {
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

// One section of each kind, for the arms of both tests below.
struct KindSections {
  static constexpr double pi = 3.14159265358979323846;
  mk::ExtensibleBendingParametersd extensible =
      mk::ExtensibleBendingParametersd{}.with_max_bend(pi / 2).with_length_range(0.1, 0.14);
  mk::InextensibleBendingParametersd inextensible =
      mk::InextensibleBendingParametersd{}.with_length(0.12).with_max_bend(pi / 2);
  mk::TendonPairsParametersd tendon_pairs =
      mk::TendonPairsParametersd{}.with_length(0.12).with_radius(0.008).with_max_pull(0.012);
  mk::SegmentedSectionParametersd segmented =
      mk::SegmentedSectionParametersd{}.with_rest_length(0.15).with_radius(0.0125).with_limits(0, 0.06).with_segments(
          3);
};

TEST(NoAllocation, EverySectionKindAndTheRoutedArm) {
  using Ext = mk::Arm<double, 2, mk::Modal<11>, mk::ExtensibleBending>;
  using Inext = mk::Arm<double, 2, mk::Modal<11>, mk::InextensibleBending>;
  using Pairs = mk::Arm<double, 2, mk::Modal<11>, mk::TendonPairs>;
  using Seg = mk::Arm<double, 2, mk::Modal<11>, mk::SegmentedExtensors>;
  const KindSections p;
  const auto& e = p.extensible;
  const auto& i = p.inextensible;
  const auto& t = p.tendon_pairs;
  const auto& g = p.segmented;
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
  using Ext = mk::Arm<double, Eigen::Dynamic, mk::Modal<11>, mk::ExtensibleBending>;
  using Inext = mk::Arm<double, Eigen::Dynamic, mk::Exact, mk::InextensibleBending>;
  using Pairs = mk::Arm<double, Eigen::Dynamic, mk::Modal<11>, mk::TendonPairs>;
  using Seg = mk::Arm<double, Eigen::Dynamic, mk::Modal<11>, mk::SegmentedExtensors>;
  const KindSections p;
  const auto& e = p.extensible;
  const auto& i = p.inextensible;
  const auto& t = p.tendon_pairs;
  const auto& g = p.segmented;
  expect_runtime_allocation_free(mk::paper::prototype_arm_dynamic<double, mk::Modal<11>>(4));
  expect_runtime_allocation_free(mk::paper::prototype_arm_dynamic<double, mk::ModalFull>(3));
  expect_runtime_allocation_free(Ext(Ext::SectionList{e, e, e}));
  expect_runtime_allocation_free(Inext(Inext::SectionList{i, i}));
  expect_runtime_allocation_free(Seg(Seg::SectionList{g, g}));
  expect_runtime_allocation_free(mk::RoutedArm<Pairs>(Pairs(Pairs::SectionList{t, t, t})));
  expect_runtime_allocation_free(
      mk::RoutedArm<Pairs>(Pairs(Pairs::SectionList{t, t, t}), mk::RoutedLimits::section_pulls));
}

}  // namespace
