// The arm: eq. (9) with joint offsets, the xi rule of Table 2, backbone sampling, fixed and runtime
// section counts, and the errors for invalid parameters and xi.
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace mk = modalkin;

namespace {

using Arm3 = mk::Arm<double, 3, mk::Exact>;
using Transform = Arm3::Transform;

Transform section_transform(const mk::SectionParameters<double>& s, const mk::Vector3<double>& q, double xi) {
  mk::ElementVector<double> e;
  mk::evaluate_extensor_section<mk::Exact>(s, q, xi, e);
  Transform T = Transform::Identity();
  T.linear() = mk::rotation_from_elements(e);
  T.translation() = mk::translation_from_elements(e);
  return T;
}

TEST(Arm, AllActuatorsAtLmaxGiveAStraightArmOfThreeTimes021m) {
  const auto arm = mk::paper::prototype_arm<double, mk::Exact>();
  const Arm3::Joints q = Arm3::Joints::Constant(0.06);
  const Transform tip = mk::tip_pose(arm, q);
  EXPECT_LT((tip.translation() - Eigen::Vector3d(0, 0, 3 * 0.21)).norm(), 1e-14);
  // three Rz(pi/3) offsets: a half turn about z
  EXPECT_LT(
      (tip.linear() - Eigen::AngleAxisd(EIGEN_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix()).cwiseAbs().maxCoeff(),
      1e-14);
  for (const auto& frame : mk::backbone(arm, q, 31)) {
    EXPECT_LT(frame.translation().head<2>().norm(), 1e-15);
  }
  const auto modal = mk::paper::prototype_arm<double, mk::Modal<11>>();
  EXPECT_LT((mk::tip_pose(modal, q).translation() - Eigen::Vector3d(0, 0, 0.63)).norm(), 1e-15);
}

// Eq. (9) by hand for a four-section arm at xi = 3.3: sections 1-3 whole with their offsets, then
// 30 % of section 4.
TEST(Arm, XiRuleOfTable2OnFourSections) {
  const auto arm = mk::paper::prototype_arm<double, mk::Exact, 4>();
  std::mt19937_64 rng(3);
  const auto q = mk::test::random_joints(arm, rng);
  Transform expected = Transform::Identity();
  for (int k = 0; k < 3; ++k) {
    expected = expected * section_transform(arm.section(k), q.segment<3>(3 * k), 1.0) * arm.joint_offset(k);
  }
  expected = expected * section_transform(arm.section(3), q.segment<3>(9), 0.3);
  EXPECT_LT((mk::pose(arm, q, 3.3).matrix() - expected.matrix()).cwiseAbs().maxCoeff(), 1e-14);
  // An integer xi is a section's tip, offset included, which is where the next section starts.
  const Transform tip2 = mk::pose(arm, q, 2.0);
  EXPECT_LT((mk::pose(arm, q, 2.0 + 1e-12).translation() - tip2.translation()).norm(), 1e-12);
  EXPECT_LT((mk::pose(arm, q, 2.0 + 1e-12).linear() - tip2.linear()).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_TRUE(mk::pose(arm, q, 0.0).isApprox(Transform::Identity()));
}

TEST(Arm, RuntimeSectionCountMatchesCompileTime) {
  const auto fixed = mk::paper::prototype_arm<double, mk::Modal<11>, 4>();
  const auto dynamic = mk::paper::prototype_arm_dynamic<double, mk::Modal<11>>(4);
  std::mt19937_64 rng(5);
  for (int n = 0; n < 50; ++n) {
    const auto q = mk::test::random_joints(fixed, rng);
    const Eigen::VectorXd qd = q;
    for (double xi : {0.0, 0.7, 2.0, 3.3, 4.0}) {
      EXPECT_EQ(mk::pose(fixed, q, xi).matrix(), mk::pose(dynamic, qd, xi).matrix());
      EXPECT_EQ(mk::jacobian(fixed, q, xi), mk::jacobian(dynamic, qd, xi));
    }
  }
}

TEST(Arm, BackboneMatchesPoseAtEachSample) {
  const auto arm = mk::paper::prototype_arm<double, mk::Exact>();
  std::mt19937_64 rng(9);
  const auto q = mk::test::random_joints(arm, rng);
  const int count = 100;
  const auto frames = mk::backbone(arm, q, count);
  ASSERT_EQ(frames.size(), 100u);
  for (int m = 0; m < count; ++m) {
    const double xi = 3.0 * m / (count - 1);
    EXPECT_LT((frames[m].matrix() - mk::pose(arm, q, xi).matrix()).cwiseAbs().maxCoeff(), 1e-15) << m;
  }
}

void expect_rejected(const mk::SectionParameters<double>& s, const std::string& field) {
  Arm3::SectionList sections{mk::paper::prototype_section<double>(), s, mk::paper::prototype_section<double>()};
  Arm3::OffsetList offsets{Transform::Identity(), Transform::Identity(), Transform::Identity()};
  try {
    Arm3 arm(sections, offsets);
    ADD_FAILURE() << "accepted invalid " << field;
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("section 2"), std::string::npos) << what;  // the middle one: numbered from 1
    EXPECT_NE(what.find(field), std::string::npos) << what;
  }
}

TEST(Arm, InvalidSectionParametersAreRejectedNamingSectionAndField) {
  const auto good = mk::paper::prototype_section<double>();
  auto s = good;
  s.rest_length = 0;
  expect_rejected(s, "rest_length");
  s = good;
  s.rest_length = -0.1;
  expect_rejected(s, "rest_length");
  s = good;
  s.radius = 0;
  expect_rejected(s, "radius");
  s = good;
  s.radius = -1;
  expect_rejected(s, "radius");
  s = good;
  s.l_min = 0.07;
  expect_rejected(s, "l_min");
  s = good;
  s.l_max = std::nan("");
  expect_rejected(s, "l_max");
  s = good;
  s.radius = INFINITY;
  expect_rejected(s, "radius");
  s = good;
  s.l_min = -0.2;  // actuator length L0 + l_min would be negative
  expect_rejected(s, "l_min");
}

TEST(Arm, MismatchedOrNonRigidOffsetsAreRejected) {
  using ArmD = mk::Arm<double, Eigen::Dynamic, mk::Exact>;
  ArmD::SectionList sections(2, mk::paper::prototype_section<double>());
  EXPECT_THROW(ArmD(sections, ArmD::OffsetList(1, Transform::Identity())), std::invalid_argument);
  EXPECT_THROW(ArmD(ArmD::SectionList{}, ArmD::OffsetList{}), std::invalid_argument);
  ArmD::OffsetList offsets(2, Transform::Identity());
  offsets[1].linear() *= 2.0;
  EXPECT_THROW(ArmD(sections, offsets), std::invalid_argument);
}

TEST(Arm, XiOutsideTheArmOrNonFiniteInputIsRejected) {
  const auto arm = mk::paper::prototype_arm<double, mk::Exact>();
  const Arm3::Joints q = Arm3::Joints::Constant(0.01);
  Transform T = Transform::Identity();
  for (double xi : {-1e-9, 3.0 + 1e-9, 7.0, std::nan(""), double(INFINITY)}) {
    EXPECT_EQ(mk::try_pose(arm, q, xi, T), mk::Status::invalid_input) << xi;
    EXPECT_THROW(mk::pose(arm, q, xi), std::invalid_argument) << xi;
  }
  EXPECT_TRUE(T.isApprox(Transform::Identity()));  // outputs untouched
  Arm3::Joints bad = q;
  bad[4] = std::nan("");
  EXPECT_EQ(mk::try_pose(arm, bad, 3.0, T), mk::Status::invalid_input);
  const auto dynamic = mk::paper::prototype_arm_dynamic<double, mk::Exact>(3);
  EXPECT_EQ(mk::try_pose(dynamic, Eigen::VectorXd::Zero(6), 3.0, T), mk::Status::invalid_input);
  EXPECT_THROW(mk::pose(dynamic, Eigen::VectorXd::Zero(6), 1.0), std::invalid_argument);
}

TEST(Arm, FloatArmAgreesWithDouble) {
  const auto arm = mk::paper::prototype_arm<double, mk::Modal<11>>();
  const auto armf = arm.cast<float>();
  std::mt19937_64 rng(13);
  for (int n = 0; n < 100; ++n) {
    const auto q = mk::test::random_joints(arm, rng);
    EXPECT_LT(
        (mk::tip_pose(armf, q.cast<float>()).translation().cast<double>() - mk::tip_pose(arm, q).translation()).norm(),
        2e-6);
  }
}

// try_position_jacobian is the Jacobian's top rows (another order of the same products), with the pose.
template <class Arm>
void expect_position_jacobian_matches(const Arm& arm, unsigned seed) {
  std::mt19937_64 rng(seed);
  for (int n = 0; n < 20; ++n) {
    const auto q = mk::test::random_feasible(arm, rng);
    for (double xi : {double(arm.num_sections()), arm.num_sections() - 0.5, 1.0, 0.3, 0.0}) {
      for (mk::JointFrame frame : {mk::JointFrame::after_offset, mk::JointFrame::before_offset}) {
        typename Arm::Jacobian J;
        typename Arm::PositionJacobian Jp;
        typename Arm::Transform T, Tp;
        ASSERT_EQ(mk::try_jacobian(arm, q, xi, J, &T, frame), mk::Status::ok);
        ASSERT_EQ(mk::try_position_jacobian(arm, q, xi, Jp, &Tp, frame), mk::Status::ok);
        const double scale = std::max(1.0, J.template topRows<3>().cwiseAbs().maxCoeff());
        EXPECT_LT((Jp - J.template topRows<3>()).cwiseAbs().maxCoeff(), 1e-14 * scale) << "xi " << xi;
        EXPECT_LT((Tp.matrix() - T.matrix()).cwiseAbs().maxCoeff(), 1e-15) << "xi " << xi;
      }
    }
  }
  typename Arm::PositionJacobian Jp;
  typename Arm::Joints bad = arm.zero_joints();
  bad[0] = NAN;
  EXPECT_EQ(mk::try_position_jacobian(arm, bad, 1.0, Jp), mk::Status::invalid_input);
  EXPECT_EQ(mk::try_position_jacobian(arm, arm.zero_joints(), arm.num_sections() + 0.5, Jp), mk::Status::invalid_input);
}

TEST(Arm, PositionJacobianIsTheJacobiansTopRows) {
  expect_position_jacobian_matches(mk::paper::prototype_arm<double, mk::Modal<11>>(), 1);
  expect_position_jacobian_matches(mk::paper::prototype_arm<double, mk::Exact>(), 2);
  expect_position_jacobian_matches(mk::paper::prototype_arm<double, mk::ModalFull, 4>(), 3);
  using Arm2 = mk::Arm<double, 2, mk::Modal<11>, mk::ExtensibleBending>;
  Arm2::OffsetList offsets{};
  for (auto& T : offsets) {
    T = Arm2::Transform::Identity();
    T.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d(0.3, 0.1, 1).normalized()).toRotationMatrix();
    T.translation() = Eigen::Vector3d(0.002, -0.001, 0.01);
  }
  Arm2::Transform base = Arm2::Transform::Identity();
  base.linear() = Eigen::AngleAxisd(1.0, Eigen::Vector3d(1, 0, 0)).toRotationMatrix();
  base.translation() = Eigen::Vector3d(0.1, 0.2, 0.3);
  const auto e = mk::ExtensibleBendingParametersd{}.with_max_bend(1.5).with_length_range(0.1, 0.14);
  expect_position_jacobian_matches(Arm2({e, e}, offsets, base), 4);
  using Dyn = mk::Arm<double, Eigen::Dynamic, mk::Modal<11>>;
  const auto s = mk::paper::prototype_section<double>();
  expect_position_jacobian_matches(Dyn(Dyn::SectionList{s, s, s}), 5);
  using Pairs = mk::Arm<double, 2, mk::Modal<11>, mk::TendonPairs>;
  const auto t = mk::TendonPairsParametersd{}.with_length(0.12).with_radius(0.008).with_max_pull(0.012);
  expect_position_jacobian_matches(mk::RoutedArm<Pairs>(Pairs({t, t})), 6);
}

}  // namespace
