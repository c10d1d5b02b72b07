// Section kinds (kinds/*.hpp): forward kinematics of every kind against the Webster-Jones transform
// written out here, at, near and away from the straight pose; the paper's extensors against the same
// shape as a configuration-space section; the (kappa, phi, ell) conversions; actuator layouts both
// ways; segmented sections against a product of rigid segments and their tendons' lengths (eq. A.12);
// Jacobians of every kind against central differences and AutoDiff; tendon routing in motor space
// against tendon paths measured along the backbone; and every kind's invalid parameters.
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "jacobian_checks.hpp"
#include "test_support.hpp"

namespace mk = modalkin;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Webster and Jones (2010), eq. (3)-(4) with 1 - cos t = 2 sin^2(t / 2) (accurate near straight):
// T = Rz(phi) [Ry(kappa ell), ((1 - cos(kappa ell)) / kappa, 0, sin(kappa ell) / kappa)] Rz(-phi).
Eigen::Isometry3d webster_jones(double kappa, double phi, double ell) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (kappa == 0.0) {
    T.translation() = Eigen::Vector3d(0, 0, ell);
    return T;
  }
  const double t = kappa * ell;
  const Eigen::Matrix3d Rz = Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d Ry = Eigen::AngleAxisd(t, Eigen::Vector3d::UnitY()).toRotationMatrix();
  T.linear() = Rz * Ry * Rz.transpose();
  const double half = std::sin(t / 2);
  T.translation() = Rz * Eigen::Vector3d(2 * half * half / kappa, 0, std::sin(t) / kappa);
  return T;
}

// The same from the bending vector and arc length, at xi of the section.
Eigen::Isometry3d webster_jones_b(const Eigen::Vector2d& b, double s, double xi) {
  const double theta = b.norm();
  return webster_jones(theta / s, theta > 0 ? std::atan2(b[1], b[0]) : 0.0, xi * s);
}

double pose_error(const Eigen::Isometry3d& A, const Eigen::Isometry3d& B, double length) {
  return std::max((A.linear() - B.linear()).cwiseAbs().maxCoeff(),
                  (A.translation() - B.translation()).cwiseAbs().maxCoeff() / length);
}

template <class Kind, class Model>
using OneSection = mk::Arm<double, 1, Model, Kind>;

mk::ExtensibleBendingParametersd extensible() {
  return mk::ExtensibleBendingParametersd{}.with_max_bend(kPi / 2).with_length_range(0.10, 0.14);
}
mk::InextensibleBendingParametersd inextensible() {
  return mk::InextensibleBendingParametersd{}.with_length(0.12).with_max_bend(kPi / 2);
}
mk::TendonPairsParametersd tendons() {
  return mk::TendonPairsParametersd{}.with_length(0.12).with_radius(0.008).with_max_pull(0.012);
}
mk::SegmentedSectionParametersd segmented() {
  return mk::SegmentedSectionParametersd{}
      .with_rest_length(0.15)
      .with_radius(0.0125)
      .with_limits(0.0, 0.06)
      .with_segments(4);
}

// Bending vector and arc length of each kind's q, written out independently of kinds/*.hpp.
Eigen::Vector3d shape_of(const mk::ExtensibleBendingParametersd&, const Eigen::Vector3d& q) { return q; }
Eigen::Vector3d shape_of(const mk::InextensibleBendingParametersd& p, const Eigen::Vector2d& q) {
  return {q[0], q[1], p.length};
}
Eigen::Vector3d shape_of(const mk::TendonPairsParametersd& p, const Eigen::Vector2d& q) {
  return {q[0] / p.radius, q[1] / p.radius, p.length};  // tendon at a: length s - r (b . (cos a, sin a))
}
Eigen::Vector3d shape_of(const mk::SectionParametersd& p, const Eigen::Vector3d& l) {  // appendix A
  const double X = l[1] + l[2] - 2 * l[0], Y = std::sqrt(3.0) * (l[2] - l[1]);
  return {X / (3 * p.radius), Y / (3 * p.radius), p.rest_length + (l[0] + l[1] + l[2]) / 3};
}
Eigen::Vector3d shape_of(const mk::SegmentedSectionParametersd& p, const Eigen::Vector3d& l) {  // eq. A.13
  const double X = l[1] + l[2] - 2 * l[0], Y = std::sqrt(3.0) * (l[2] - l[1]);
  const double u = std::hypot(X, Y) / 2;  // eq. (A.13)'s u by the chord identity, without cancellation
  const double phi = 2 * p.segments * std::asin(u / (3 * p.segments * p.radius));
  const double theta = std::atan2(Y, X);
  // arc through the discs over the links' total length: (phi / 2n) / sin(phi / 2n)
  const double half = phi / (2 * p.segments), ratio = u > 0 ? half / std::sin(half) : 1.0;
  return {phi * std::cos(theta), phi * std::sin(theta), ratio * (p.rest_length + (l[0] + l[1] + l[2]) / 3)};
}

template <class Kind, class Model>
void expect_matches_webster_jones(const typename Kind::template Parameters<double>& p, double tolerance,
                                  double min_bend = 0.0) {
  const OneSection<Kind, Model> arm({p});
  std::mt19937_64 rng(31);
  int checked = 0;
  for (int n = 0; n < 200; ++n) {
    const auto q = mk::test::random_feasible(arm, rng);
    const Eigen::Vector3d shape = shape_of(p, q);
    if (shape.head<2>().norm() < min_bend) continue;
    for (double xi : {1.0, 0.5, 0.13}) {
      const Eigen::Isometry3d expected = webster_jones_b(shape.head<2>(), shape[2], xi);
      EXPECT_LT(pose_error(mk::pose(arm, q, xi), expected, shape[2]), tolerance)
          << Kind::name() << " / " << Model::name() << " q = " << q.transpose() << " xi = " << xi;
    }
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

template <class Kind, class Model>
void expect_straight_and_near_straight(const typename Kind::template Parameters<double>& p,
                                       const typename OneSection<Kind, Model>::Joints& straight,
                                       const typename OneSection<Kind, Model>::Joints& nudge) {
  const OneSection<Kind, Model> arm({p});
  for (double scale : {0.0, 1e-9, 1e-6}) {
    const typename OneSection<Kind, Model>::Joints q = straight + scale * nudge;
    const Eigen::Vector3d shape = shape_of(p, q);
    for (double xi : {1.0, 0.4}) {
      const auto T = mk::pose(arm, q, xi);
      ASSERT_TRUE(T.matrix().allFinite()) << Kind::name() << " at scale " << scale;
      EXPECT_LT(pose_error(T, webster_jones_b(shape.head<2>(), shape[2], xi), shape[2]), 1e-14)
          << Kind::name() << " / " << Model::name() << " at scale " << scale;
    }
  }
}

TEST(SectionKinds, EveryKindMatchesWebsterJonesAwayFromStraight) {
  // Machine precision for the exact model and the full-precision MSFs; Modal<11> within its truncation
  // error for bends up to 90 degrees (|b|^12 / 12! ~ 3e-7); the CP model away from its singularity.
  expect_matches_webster_jones<mk::ExtensibleBending, mk::Exact>(extensible(), 1e-12);
  expect_matches_webster_jones<mk::ExtensibleBending, mk::ModalFull>(extensible(), 1e-12);
  expect_matches_webster_jones<mk::ExtensibleBending, mk::Modal<11>>(extensible(), 1e-6);
  expect_matches_webster_jones<mk::ExtensibleBending, mk::CurveParametric>(extensible(), 1e-12, 0.1);
  expect_matches_webster_jones<mk::InextensibleBending, mk::Exact>(inextensible(), 1e-12);
  expect_matches_webster_jones<mk::InextensibleBending, mk::ModalFull>(inextensible(), 1e-12);
  expect_matches_webster_jones<mk::InextensibleBending, mk::Modal<11>>(inextensible(), 1e-6);
  expect_matches_webster_jones<mk::TendonPairs, mk::Exact>(tendons(), 1e-12);
  expect_matches_webster_jones<mk::TendonPairs, mk::ModalFull>(tendons(), 1e-12);
  expect_matches_webster_jones<mk::Extensors, mk::Exact>(mk::paper::prototype_section<double>(), 1e-12);
  expect_matches_webster_jones<mk::Extensors, mk::ModalFull>(mk::paper::prototype_section<double>(), 1e-12);
  expect_matches_webster_jones<mk::SegmentedExtensors, mk::Exact>(segmented(), 1e-12);
  expect_matches_webster_jones<mk::SegmentedExtensors, mk::ModalFull>(segmented(), 1e-12);
}

TEST(SectionKinds, EveryKindIsFiniteAndExactAtAndNearStraight) {
  expect_straight_and_near_straight<mk::ExtensibleBending, mk::Exact>(extensible(), {0, 0, 0.12}, {1, -0.5, 0});
  expect_straight_and_near_straight<mk::ExtensibleBending, mk::Modal<11>>(extensible(), {0, 0, 0.12}, {1, -0.5, 0});
  expect_straight_and_near_straight<mk::InextensibleBending, mk::Exact>(inextensible(), {0, 0}, {0.3, 1});
  expect_straight_and_near_straight<mk::InextensibleBending, mk::Modal<11>>(inextensible(), {0, 0}, {0.3, 1});
  expect_straight_and_near_straight<mk::TendonPairs, mk::Modal<11>>(tendons(), {0, 0}, {-1, 0.2});
  expect_straight_and_near_straight<mk::Extensors, mk::Modal<11>>(mk::paper::prototype_section<double>(),
                                                                  {0.03, 0.03, 0.03}, {1, -0.5, 0.2});
  expect_straight_and_near_straight<mk::SegmentedExtensors, mk::Modal<11>>(segmented(), {0.02, 0.02, 0.02},
                                                                           {1, -0.5, 0.2});
}

TEST(SectionKinds, MultisectionArmOfBendingSectionsIsTheProductOfWebsterJonesAndOffsets) {
  using Arm = mk::Arm<double, 3, mk::Exact, mk::ExtensibleBending>;
  Arm::OffsetList offsets;
  for (int k = 0; k < 3; ++k) {
    offsets[k] = Eigen::Isometry3d::Identity();
    offsets[k].linear() = Eigen::AngleAxisd(0.4 + k, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    offsets[k].translation() = Eigen::Vector3d(0, 0, 0.01 * (k + 1));
  }
  const Arm arm({extensible(), extensible(), extensible()}, offsets);
  std::mt19937_64 rng(3);
  for (int n = 0; n < 50; ++n) {
    const Arm::Joints q = mk::test::random_feasible(arm, rng);
    for (double xi : {3.0, 2.5, 1.2}) {
      Eigen::Isometry3d expected = Eigen::Isometry3d::Identity();
      for (int k = 0; k < 3 && xi > k; ++k) {
        const double local = std::min(1.0, xi - k);
        expected = expected * webster_jones_b(q.segment<2>(3 * k), q[3 * k + 2], local);
        if (local == 1.0) expected = expected * offsets[k];
      }
      EXPECT_LT(pose_error(mk::pose(arm, q, xi), expected, 0.4), 1e-12) << "xi = " << xi;
    }
  }
}

TEST(SectionKinds, PaperExtensorsEqualTheSameShapeAsAnExtensibleBendingSection) {
  // The extensors' map (appendix A) and the configuration-space section it describes give one transform.
  const auto paper = mk::paper::prototype_arm<double, mk::Exact, 3>();
  using Config = mk::Arm<double, 3, mk::Exact, mk::ExtensibleBending>;
  const auto wide = mk::ExtensibleBendingParametersd{}.with_max_bend(2 * kPi).with_length_range(0.1, 0.3);
  const Config config({wide, wide, wide}, paper.joint_offsets());
  std::mt19937_64 rng(8);
  for (int n = 0; n < 100; ++n) {
    const auto l = mk::test::random_joints(paper, rng);
    Config::Joints q;
    for (int k = 0; k < 3; ++k)
      q.segment<3>(3 * k) = shape_of(mk::paper::prototype_section<double>(), l.segment<3>(3 * k));
    for (double xi : {3.0, 1.5}) EXPECT_LT(pose_error(mk::pose(paper, l, xi), mk::pose(config, q, xi), 0.5), 2e-15);
  }
}

TEST(SectionKinds, ConversionsToAndFromCurvatureCoordinatesRoundTrip) {
  std::mt19937_64 rng(4);
  const mk::test::Uniform kappa(0.0, 20.0), phi(-kPi + 1e-9, kPi), ell(0.05, 0.3);
  for (int n = 0; n < 500; ++n) {
    const mk::CurvatureCoordinates<double> c{kappa(rng), phi(rng), ell(rng)};
    const Eigen::Vector2d b = mk::bending_vector(c);
    EXPECT_NEAR(b.norm(), c.kappa * c.ell, 1e-14);
    const auto back = mk::curvature_coordinates(b, c.ell);
    EXPECT_NEAR(back.kappa, c.kappa, 1e-12);
    EXPECT_NEAR(back.phi, c.phi, 1e-12);
    EXPECT_EQ(back.ell, c.ell);
    const auto bend = mk::bend_coordinates(b, c.ell);
    EXPECT_NEAR(bend.theta, c.kappa * c.ell, 1e-14);
    EXPECT_LT((mk::bending_vector(bend) - b).norm(), 1e-15);
    // the same transform both ways
    EXPECT_LT(pose_error(webster_jones(c.kappa, c.phi, c.ell), webster_jones_b(b, c.ell, 1.0), c.ell), 1e-14);
  }
  // Straight: every phi is the same shape; the way back says phi = 0, and is finite.
  const auto straight = mk::curvature_coordinates(Eigen::Vector2d(0, 0), 0.1);
  EXPECT_EQ(straight.kappa, 0.0);
  EXPECT_EQ(straight.phi, 0.0);
  EXPECT_EQ(mk::bending_vector(mk::CurvatureCoordinates<double>{0.0, 1.3, 0.1}), Eigen::Vector2d(0, 0));
}

TEST(SectionKinds, SectionConfigurationReadsBackAConstantCurvatureTransform) {
  std::mt19937_64 rng(6);
  const mk::test::Uniform bend(-2.0, 2.0), length(0.05, 0.3);
  for (int n = 0; n < 500; ++n) {
    Eigen::Vector2d b(bend(rng), bend(rng));
    if (n % 50 == 0) b *= 1e-10 * (n / 50);  // at and next to straight
    const double s = length(rng);
    const auto fit = mk::section_configuration(webster_jones_b(b, s, 1.0));
    EXPECT_LT((fit.b - b).norm(), 1e-12) << b.transpose();
    EXPECT_NEAR(fit.s, s, 1e-13);
    EXPECT_LT(fit.position_residual, 1e-15);
    EXPECT_LT(fit.rotation_residual, 1e-12);
  }
  // A transform no section has (twisted about its own axis) is read with its residual.
  Eigen::Isometry3d twisted = webster_jones_b(Eigen::Vector2d(0.3, 0.1), 0.12, 1.0);
  twisted.linear() = (twisted.linear() * Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ())).eval();
  EXPECT_NEAR(mk::section_configuration(twisted).rotation_residual, 0.2, 1e-12);
}

TEST(ActuatorLayouts, ThreeExtensorsAreThePapersMapBothWays) {
  const auto p = mk::paper::prototype_section<double>();
  const auto layout = mk::ActuatorLayout<double>::evenly_spaced(3, p.radius);
  std::mt19937_64 rng(9);
  for (int n = 0; n < 100; ++n) {
    const Eigen::Vector3d l = mk::test::random_section_q<double>(rng);
    const Eigen::Vector3d shape = shape_of(p, l);
    const Eigen::VectorXd d = layout.displacements(shape.head<2>(), shape[2] - p.rest_length);
    EXPECT_LT((d - l).cwiseAbs().maxCoeff(), 1e-16);
    const auto fit = layout.configuration_of(l, true);
    EXPECT_LT((fit.b - shape.head<2>()).norm(), 1e-13);
    EXPECT_NEAR(fit.extension, shape[2] - p.rest_length, 1e-16);
    EXPECT_LT(fit.residual, 1e-16);
  }
}

TEST(ActuatorLayouts, FourTendonsRoundTripAndTheirRedundantConstraintIsReported) {
  const auto p = tendons();
  const auto layout = mk::ActuatorLayout<double>::evenly_spaced(4, p.radius);
  std::mt19937_64 rng(10);
  const mk::test::Uniform pull(-p.max_pull, p.max_pull);
  for (int n = 0; n < 100; ++n) {
    const Eigen::Vector2d q(pull(rng), pull(rng));  // TendonPairs' joints: pulls on the 0 and 90 degree tendons
    const Eigen::Vector2d b = shape_of(p, q).head<2>();
    const Eigen::VectorXd d = layout.displacements(b);
    EXPECT_LT((d - Eigen::Vector4d(-q[0], -q[1], q[0], q[1])).cwiseAbs().maxCoeff(), 1e-17);  // a pull shortens
    const auto inextensible_fit = layout.configuration_of(d, false);
    EXPECT_LT((inextensible_fit.b - b).norm(), 1e-14);
    EXPECT_EQ(inextensible_fit.extension, 0.0);
    const auto extensible_fit = layout.configuration_of(d, true);
    EXPECT_LT((extensible_fit.b - b).norm(), 1e-14);
    EXPECT_LT(std::abs(extensible_fit.extension), 1e-17);
  }
  // One tendon pulled alone breaks d1 + d3 = d2 + d4: no constant-curvature shape has it.
  const Eigen::Vector4d lone(-0.001, 0, 0, 0);
  const auto fit = layout.fit(lone, true);
  EXPECT_NEAR(fit.residual, 0.00025, 1e-12);  // the misfit spreads evenly over the four
  EXPECT_NEAR(fit.b[0], 0.0005 / p.radius, 1e-12);
  try {
    layout.configuration_of(lone, true);
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("not realised by any constant-curvature shape (residual 0.00025"),
              std::string::npos)
        << e.what();
  }
}

TEST(ActuatorLayouts, ThreeTendonsOnAnInextensibleBackboneRoundTrip) {
  const auto layout = mk::ActuatorLayout<double>({0.3, 0.3 + 2 * kPi / 3, 0.3 + 4 * kPi / 3}, {0.01, 0.01, 0.01});
  std::mt19937_64 rng(12);
  const mk::test::Uniform bend(-1.0, 1.0);
  for (int n = 0; n < 100; ++n) {
    const Eigen::Vector2d b(bend(rng), bend(rng));
    const Eigen::VectorXd d = layout.displacements(b);
    EXPECT_LT(std::abs(d.sum()), 1e-17);  // inextensible: the three displacements cancel
    const auto fit = layout.configuration_of(d, false);
    EXPECT_LT((fit.b - b).norm(), 1e-14);
  }
  // Three tendons all pulled (sum != 0) need an extension the inextensible backbone does not have.
  const Eigen::Vector3d all(-0.001, -0.001, -0.001);
  EXPECT_NEAR(layout.fit(all, false).residual, 0.001, 1e-15);
  EXPECT_THROW(layout.configuration_of(all, false), std::invalid_argument);
  EXPECT_NEAR(layout.configuration_of(all, true).extension, -0.001, 1e-17);
}

TEST(ActuatorLayouts, InvalidLayoutsAreRejectedWithTheReason) {
  const auto message = [](auto&& make) {
    try {
      make();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no throw");
  };
  using L = mk::ActuatorLayout<double>;
  EXPECT_NE(message([] {
              L({0.0, 1.0}, {0.01, 0.01});
            }).find("2 actuators; a section needs at least 3"),
            std::string::npos);
  EXPECT_NE(message([] { L({0.0, 1.0, 2.0}, {0.01, 0.01}); }).find("3 angles but 2 radii"), std::string::npos);
  EXPECT_NE(message([] {
              L({0.0, 1.0, 2.0}, {0.01, 0.0, 0.01});
            }).find("actuator 2: angle = 1, radius = 0"),
            std::string::npos);
  EXPECT_NE(message([] {
              L({0.0, kPi, 2 * kPi}, {0.01, 0.01, 0.01});
            }).find("one line through the axis"),
            std::string::npos);
  const auto layout = L::evenly_spaced(4, 0.01);
  EXPECT_NE(message([&] { layout.fit(Eigen::Vector3d::Zero(), true); }).find("3 displacements for 4 actuators"),
            std::string::npos);
  EXPECT_NE(message([&] { layout.fit(Eigen::Vector4d(0, NAN, 0, 0), true); }).find("must be finite"),
            std::string::npos);
}

// From first principles (docs/segmented_sections.md): n rigid links between discs, each disc i+1 =
// disc i * R(phi/2n) Tz(c) R(phi/2n) about the axis normal to the bending plane; the tendons run
// straight between the discs at radius r.
TEST(SegmentedSections, DiscsAreTheProductOfRigidSegmentsAndTendonLengthsAreEqA12) {
  const auto p = segmented();
  const mk::Arm<double, 1, mk::Exact, mk::SegmentedExtensors> arm({p});
  const mk::Arm<double, 1, mk::ModalFull, mk::SegmentedExtensors> modal({p});
  const int n = p.segments;
  std::mt19937_64 rng(14);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Vector3d l = mk::test::random_section_q<double>(rng);
    const double u = mk::test::bend_measure(l);
    const double phi = 2 * n * std::asin(u / (3 * n * p.radius));  // eq. (A.13)
    const double theta = std::atan2(std::sqrt(3.0) * (l[2] - l[1]), l[1] + l[2] - 2 * l[0]);
    const double link = (p.rest_length + l.sum() / 3) / n;
    const Eigen::Vector3d axis(-std::sin(theta), std::cos(theta), 0);
    Eigen::Isometry3d half = Eigen::Isometry3d::Identity();
    half.linear() = Eigen::AngleAxisd(phi / (2 * n), axis).toRotationMatrix();
    Eigen::Isometry3d segment = half * Eigen::Translation3d(0, 0, link) * half;
    std::vector<Eigen::Isometry3d> discs{Eigen::Isometry3d::Identity()};
    for (int i = 0; i < n; ++i) discs.push_back(discs.back() * segment);
    for (int i = 0; i <= n; ++i) {
      EXPECT_LT(pose_error(mk::pose(arm, Eigen::Vector3d(l), double(i) / n), discs[i], 0.2), 3e-14) << "disc " << i;
      EXPECT_LT(pose_error(mk::pose(modal, Eigen::Vector3d(l), double(i) / n), discs[i], 0.2), 3e-14) << "disc " << i;
    }
    for (int m = 0; m < 3; ++m) {  // each tendon, straight from disc to disc
      const double a = 2 * kPi * m / 3;
      const Eigen::Vector3d hole(p.radius * std::cos(a), p.radius * std::sin(a), 0);
      double length = 0;
      for (int i = 0; i < n; ++i) length += ((discs[i + 1] * hole) - (discs[i] * hole)).norm();
      EXPECT_NEAR(length, p.rest_length + l[m], 1e-15) << "tendon " << m + 1;
    }
  }
}

// ---- Jacobians of every kind -------------------------------------------------------------------------
using mk::test::autodiff_jacobian;
using mk::test::central_differences;

template <class Kind, class Model>
void expect_jacobians(const typename Kind::template Parameters<double>& p,
                      const typename Eigen::Matrix<double, Kind::kDof, 1>& straight) {
  using Arm = mk::Arm<double, 2, Model, Kind>;
  typename Arm::OffsetList offsets{Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity()};
  offsets[0].linear() = Eigen::AngleAxisd(kPi / 3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  offsets[0].translation() = Eigen::Vector3d(0, 0, 0.01);
  const Arm arm({p, p}, offsets);
  std::mt19937_64 rng(17);
  std::vector<typename Arm::Joints> points;
  typename Arm::Joints q;
  q << straight, straight;
  points.push_back(q);  // straight
  typename Arm::Joints nudge = Arm::Joints::LinSpaced(arm.num_joints(), 1.0, -0.7);
  points.push_back(q + 1e-9 * nudge);  // within 1e-9 of straight
  for (int n = 0; n < 5; ++n) points.push_back(mk::test::random_feasible(arm, rng));
  for (const auto& point : points) {
    for (double xi : {2.0, 1.5, 0.6}) {
      const auto J = mk::jacobian(arm, point, xi);
      const double scale = J.cwiseAbs().maxCoeff();
      EXPECT_LT((J - central_differences(arm, point, xi, 1e-7)).cwiseAbs().maxCoeff(), 1e-6 * scale)
          << Kind::name() << " / " << Model::name() << " xi = " << xi << " q = " << point.transpose();
#ifndef MODALKIN_SANITIZED  // AutoDiff through the generated MSFs takes the sanitizers' compiler minutes
      EXPECT_LT((J - autodiff_jacobian<6>(arm, point, xi)).cwiseAbs().maxCoeff(), 1e-12 * scale)
          << Kind::name() << " / " << Model::name() << " xi = " << xi << " q = " << point.transpose();
#endif
    }
  }
}

TEST(SectionKinds, JacobiansOfEveryKindMatchCentralDifferencesAndAutoDiff) {
  expect_jacobians<mk::ExtensibleBending, mk::Modal<11>>(extensible(), Eigen::Vector3d(0, 0, 0.12));
  expect_jacobians<mk::ExtensibleBending, mk::Exact>(extensible(), Eigen::Vector3d(0, 0, 0.12));
  expect_jacobians<mk::InextensibleBending, mk::Modal<11>>(inextensible(), Eigen::Vector2d(0, 0));
  expect_jacobians<mk::InextensibleBending, mk::Exact>(inextensible(), Eigen::Vector2d(0, 0));
  expect_jacobians<mk::TendonPairs, mk::Modal<11>>(tendons(), Eigen::Vector2d(0, 0));
  expect_jacobians<mk::TendonPairs, mk::Exact>(tendons(), Eigen::Vector2d(0, 0));
  expect_jacobians<mk::TendonPairs, mk::ModalFull>(tendons(), Eigen::Vector2d(0, 0));
  expect_jacobians<mk::TendonPairs, mk::Modal<5>>(tendons(), Eigen::Vector2d(0, 0));
  expect_jacobians<mk::SegmentedExtensors, mk::Modal<11>>(segmented(), Eigen::Vector3d(0.02, 0.02, 0.02));
  expect_jacobians<mk::SegmentedExtensors, mk::Exact>(segmented(), Eigen::Vector3d(0.02, 0.02, 0.02));
}

// ---- tendon routing ------------------------------------------------------------------------------
using TendonArm = mk::Arm<double, 3, mk::Exact, mk::TendonPairs>;

TendonArm tendon_arm(double twist) {
  TendonArm::OffsetList offsets;
  for (auto& T : offsets) {
    T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(twist, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    T.translation() = Eigen::Vector3d(0, 0, 0.005);
  }
  return TendonArm({tendons(), tendons().with_radius(0.006), tendons().with_radius(0.005)}, offsets);
}

// Length of a tendon fixed at angle a, radius r in section k's frame, from the base of section j to
// section k's tip, measured along the backbone: the polyline through its hole in 4000 frames per section
// (no twist: the hole keeps its place in every frame), with the offsets' z-rotations carried back.
double tendon_path(const TendonArm& arm, const TendonArm::Joints& q, int k, double a, double r) {
  double twist = 0;  // the hole's angle in section j's frame is a + (offset rotations of j..k-1)
  for (int j = k - 1; j >= 0; --j) {
    const Eigen::Matrix3d R = arm.joint_offset(j).linear();
    twist += std::atan2(R(1, 0), R(0, 0));
  }
  double length = 0;
  for (int j = 0; j <= k; ++j) {
    const double angle = a + twist;
    const Eigen::Vector3d hole(r * std::cos(angle), r * std::sin(angle), 0);
    const int steps = 4000;
    Eigen::Vector3d previous = mk::pose(arm, q, j, mk::JointFrame::after_offset) * hole;
    if (j == 0) previous = hole;
    for (int i = 1; i <= steps; ++i) {
      const Eigen::Vector3d next = mk::pose(arm, q, j + double(i) / steps, mk::JointFrame::before_offset) * hole;
      length += (next - previous).norm();
      previous = next;
    }
    if (j < k) {
      const Eigen::Matrix3d R = arm.joint_offset(j).linear();
      twist -= std::atan2(R(1, 0), R(0, 0));
    }
  }
  return length;
}

TEST(TendonRouting, MotorPullsAreTheTendonsShorteningAlongTheWholeArm) {
  for (double twist : {0.0, kPi / 4}) {
    const mk::RoutedArm<TendonArm> routed(tendon_arm(twist));
    const auto& arm = routed.chain();
    std::mt19937_64 rng(21);
    for (int n = 0; n < 8; ++n) {  // several shapes per twist: the map is linear, its slope is what is checked
      const TendonArm::Joints q = mk::test::random_feasible(arm, rng);
      const TendonArm::Joints mu = routed.motors(q);
      EXPECT_LT((routed.section_joints(mu) - q).cwiseAbs().maxCoeff(), 1e-17);
      const TendonArm::Joints straight = TendonArm::Joints::Zero();
      for (int k = 0; k < 3; ++k) {
        const double r = arm.section(k).radius;
        for (int m = 0; m < 2; ++m) {  // section k's tendons at 0 and 90 degrees
          const double pull = tendon_path(arm, straight, k, m * kPi / 2, r) - tendon_path(arm, q, k, m * kPi / 2, r);
          // 5e-9: the 4000-frame polyline's own error at the strongest bends drawn (1.7e-9 seen)
          EXPECT_NEAR(mu[2 * k + m], pull, 5e-9) << "twist " << twist << ", section " << k + 1 << ", tendon " << m + 1;
        }
      }
    }
    // Block lower-triangular with identity blocks: a section's motors move only it and what lies beyond.
    EXPECT_TRUE(routed.motor_map().diagonal().isOnes(0.0));
    EXPECT_TRUE(routed.motor_map().triangularView<Eigen::StrictlyUpper>().toDenseMatrix().isZero(0.0));
  }
}

TEST(TendonRouting, JacobianInMotorSpaceMatchesCentralDifferencesAndPositionIkCommandsMotors) {
  const mk::RoutedArm<TendonArm> routed(tendon_arm(kPi / 4));
  std::mt19937_64 rng(22);
  for (int n = 0; n < 5; ++n) {
    const TendonArm::Joints mu = mk::test::random_feasible(routed, rng);
    for (double xi : {3.0, 1.5}) {
      const auto J = mk::jacobian(routed, mu, xi);
      EXPECT_LT((J - central_differences(routed, mu, xi, 1e-7)).cwiseAbs().maxCoeff(), 1e-6 * J.cwiseAbs().maxCoeff());
    }
    // Motors beyond xi do not move the frame at xi.
    EXPECT_TRUE(mk::jacobian(routed, mu, 1.5).rightCols<2>().isZero(0.0));
    const Eigen::Vector3d target = mk::tip_pose(routed, mu).translation();
    const auto result = mk::solve_position(routed, target, routed.zero_joints());
    EXPECT_EQ(result.status, mk::SolveStatus::converged);
    EXPECT_TRUE(mk::within_limits(routed, result.q));
    EXPECT_LT((mk::tip_pose(routed, result.q).translation() - target).norm(), 1e-8);
  }
}

TEST(TendonRouting, TiltedJointOffsetsAreRejected) {
  TendonArm::OffsetList offsets;
  for (auto& T : offsets) T = Eigen::Isometry3d::Identity();
  offsets[1].linear() = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const TendonArm tilted({tendons(), tendons(), tendons()}, offsets);
  try {
    mk::RoutedArm<TendonArm> routed(tilted);
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("joint offset of section 2 is not a rotation about z"), std::string::npos);
  }
}

// ---- invalid parameters ------------------------------------------------------------------------
template <class Arm>
std::string construction_error(const typename Arm::SectionList& sections) {
  try {
    Arm arm(sections);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no throw";
}

TEST(SectionKinds, InvalidParametersOfEveryKindAreRejectedNamingSectionFieldAndValue) {
  using Ext = mk::Arm<double, 2, mk::Modal<11>, mk::ExtensibleBending>;
  using Inext = mk::Arm<double, 2, mk::Modal<11>, mk::InextensibleBending>;
  using Pairs = mk::Arm<double, 2, mk::Modal<11>, mk::TendonPairs>;
  using Seg = mk::Arm<double, 2, mk::Modal<11>, mk::SegmentedExtensors>;
  const auto contains = [](const std::string& text, const std::string& part) {
    EXPECT_NE(text.find(part), std::string::npos) << text;
  };
  contains(construction_error<Ext>({extensible(), extensible().with_max_bend(-1)}),
           "section 2: max_bend must be > 0 (got max_bend = -1)");
  contains(construction_error<Ext>({extensible().with_length_range(0.2, 0.1), extensible()}),
           "section 1: min_length must be <= max_length = 0.1 (got min_length = 0.2)");
  contains(construction_error<Ext>({mk::ExtensibleBendingParametersd{}.with_max_bend(1), extensible()}),
           "section 1: min_length must be finite (got min_length = nan: not set?)");
  contains(construction_error<Inext>({inextensible(), inextensible().with_length(0)}),
           "section 2: length must be > 0 (got length = 0)");
  contains(construction_error<Pairs>({tendons().with_max_pull(NAN), tendons()}),
           "section 1: max_pull must be finite (got max_pull = nan: not set?)");
  contains(construction_error<Seg>({segmented(), segmented().with_segments(0)}), "section 2: segments must be >= 1");
  contains(construction_error<Seg>({segmented().with_segments(1).with_radius(0.001), segmented()}),
           "section 1: segments is too small for these limits");
  contains(construction_error<Seg>({segmented().with_limits(0.1, 0.0), segmented()}),
           "section 1: l_min must be <= l_max = 0");
  // Non-finite joints name the kind's joint variable.
  const Ext ext({extensible(), extensible()});
  Ext::Joints q = Ext::Joints::Constant(0.12);
  q[4] = NAN;
  contains(mk::diagnose(ext, q, 1.0), "q[4] (section 2, by) = nan");
  Eigen::Isometry3d T;
  EXPECT_EQ(mk::try_pose(ext, q, 1.0, T), mk::Status::invalid_input);
}

// Parameters no section can have: a unit mistake (millimetres for metres, degrees for radians) or an
// impossible geometry, rejected where the arm is built with a message that names the likely mistake.
TEST(SectionKinds, UnitMistakesAndImpossibleGeometryAreRejected) {
  using Inext = mk::Arm<double, 1, mk::Exact, mk::InextensibleBending>;
  using Ext = mk::Arm<double, 1, mk::Exact, mk::ExtensibleBending>;
  using Pairs = mk::Arm<double, 1, mk::Exact, mk::TendonPairs>;
  using Extensor = mk::Arm<double, 1, mk::Exact, mk::Extensors>;
  const auto contains = [](const std::string& text, const std::string& part) {
    EXPECT_NE(text.find(part), std::string::npos) << text;
  };
  contains(construction_error<Inext>({mk::InextensibleBendingParametersd{}.with_length(0.12).with_max_bend(120)}),
           "max_bend allows a bend of 120 rad, more than two whole turns (angles are in radians: degrees?)");
  contains(construction_error<Ext>({mk::ExtensibleBendingParametersd{}.with_max_bend(90).with_length_range(0.1, 0.14)}),
           "degrees?");
  contains(construction_error<Ext>({mk::ExtensibleBendingParametersd{}.with_max_bend(1).with_length_range(100, 140)}),
           "max_length is over 10 m: lengths are in metres (millimetres where metres belong?)");
  contains(construction_error<Pairs>({mk::TendonPairsParametersd{}.with_length(180).with_radius(8).with_max_pull(15)}),
           "length is over 10 m");
  contains(
      construction_error<Pairs>({mk::TendonPairsParametersd{}.with_length(0.1).with_radius(0.01).with_max_pull(0.5)}),
      "max_pull must be shorter than the section's length: a tendon drawn in by max_pull spans length - max_pull");
  // A short piece of a split section, wider than it is long: the model needs no radius-to-length rule.
  EXPECT_EQ(construction_error<Pairs>(
                {mk::TendonPairsParametersd{}.with_length(0.0075).with_radius(0.012).with_max_pull(7.5e-4)}),
            "no throw");
  contains(
      construction_error<Pairs>({mk::TendonPairsParametersd{}.with_length(0.1).with_radius(0.001).with_max_pull(0.05)}),
      "max_pull allows a bend of 50 rad");
  contains(construction_error<Extensor>({mk::SectionParametersd{150, 12.5, 0, 60}}), "rest_length is over 10 m");
  EXPECT_EQ(construction_error<Extensor>({mk::SectionParametersd{0.015, 0.0125, 0, 0.006}}), "no throw");
  // The library's own arms pass.
  EXPECT_EQ(construction_error<Extensor>({mk::paper::prototype_section<double>()}), "no throw");
}

// The bending disk's projection: its Jacobian (d project / dq, outside the disk) against central
// differences of the projection itself; on the circle, the held directions are the circle's tangent,
// which is what the projection's derivative is just outside; inside, nothing is held.
template <class Kind>
void expect_disk_derivatives(const typename Kind::template Parameters<double>& p) {
  using Joints = typename Kind::template Joints<double>;
  using Square = Eigen::Matrix<double, Kind::kDof, Kind::kDof>;
  const auto project = [&](Joints q) {
    Kind::project(p, q);
    return q;
  };
  std::mt19937_64 rng(33);
  for (int n = 0; n < 200; ++n) {
    const double angle = mk::test::uniform(rng, -kPi, kPi), radius = mk::test::uniform(rng, 1.05, 3.0) * p.max_bend;
    Joints q = Joints::Zero();
    q[0] = radius * std::cos(angle);
    q[1] = radius * std::sin(angle);
    if constexpr (Kind::kDof == 3) q[2] = 0.5 * (p.min_length + p.max_length);
    Square J;
    Joints projected = q;
    Kind::project(p, projected, &J);
    EXPECT_NEAR(std::hypot(projected[0], projected[1]), p.max_bend, 1e-12 * p.max_bend);
    Square numeric;
    for (int j = 0; j < Kind::kDof; ++j) {
      const double h = 1e-6 * p.max_bend;
      Joints plus = q, minus = q;
      plus[j] += h;
      minus[j] -= h;
      numeric.col(j) = (project(plus) - project(minus)) / (2 * h);
    }
    EXPECT_LT((J - numeric).cwiseAbs().maxCoeff(), 1e-8) << "q = " << q.transpose() << "\nJ\n"
                                                         << J << "\nnumeric\n"
                                                         << numeric;
    // On the circle with a descent outward: the held set is the tangent, the derivative just outside.
    const Joints on_circle = projected;
    Joints outward = on_circle;
    outward[0] *= 1 + 1e-9;
    outward[1] *= 1 + 1e-9;
    Joints descent = Joints::Zero();
    descent[0] = on_circle[0];
    descent[1] = on_circle[1];
    const Square P = Kind::free_directions(p, on_circle, descent);
    Square just_outside;
    Joints at = outward;
    Kind::project(p, at, &just_outside);
    EXPECT_LT((P.template topLeftCorner<2, 2>() - just_outside.template topLeftCorner<2, 2>()).cwiseAbs().maxCoeff(),
              1e-8);
    const Eigen::Vector2d tangent(-on_circle[1], on_circle[0]);
    EXPECT_LT((P.template topLeftCorner<2, 2>() * tangent - tangent).norm(), 1e-12 * tangent.norm());
    EXPECT_LT((P.template topLeftCorner<2, 2>() * Eigen::Vector2d(on_circle[0], on_circle[1])).norm(),
              1e-12 * p.max_bend);
    // A descent inward, or a point inside the disk: every direction free.
    EXPECT_TRUE(Kind::free_directions(p, on_circle, Joints(-descent)).isIdentity(0.0));
    Joints inside = on_circle * 0.5;
    if constexpr (Kind::kDof == 3) inside[2] = on_circle[2];
    EXPECT_TRUE(Kind::free_directions(p, inside, descent).isIdentity(0.0));
    // The projection lands in the feasible set judged here, from the parameters.
    EXPECT_LE(projected[0] * projected[0] + projected[1] * projected[1], p.max_bend * p.max_bend);
  }
}

TEST(BendingDisk, ProjectionJacobianAndHeldDirectionsMatchCentralDifferences) {
  expect_disk_derivatives<mk::InextensibleBending>(
      mk::InextensibleBendingParametersd{}.with_length(0.12).with_max_bend(kPi / 2));
  expect_disk_derivatives<mk::ExtensibleBending>(
      mk::ExtensibleBendingParametersd{}.with_max_bend(2.5).with_length_range(0.1, 0.2));
}

// ActuatorLayout::map() is the derivative of displacements() (which is linear): columns by differences.
TEST(ActuatorLayouts, MapIsTheSlopeOfTheDisplacements) {
  const mk::ActuatorLayout<double> four = mk::ActuatorLayout<double>::evenly_spaced(4, 0.01, 0.3);
  const auto A = four.map();
  ASSERT_EQ(A.rows(), 4);
  ASSERT_EQ(A.cols(), 3);
  const Eigen::Vector2d b(0.4, -0.7);
  const double e = 0.02;
  const Eigen::VectorXd d = four.displacements(b, e);
  EXPECT_LT((A * Eigen::Vector3d(b[0], b[1], e) - d).cwiseAbs().maxCoeff(), 1e-17);
  for (int c = 0; c < 3; ++c) {
    Eigen::Vector3d x(b[0], b[1], e);
    x[c] += 1.0;
    EXPECT_LT(((four.displacements(Eigen::Vector2d(x[0], x[1]), x[2]) - d) - A.col(c)).cwiseAbs().maxCoeff(), 1e-15)
        << c;
  }
  // Tendon m at angle 0.3 + m pi / 2, radius 0.01: a pull where the bend points at it.
  EXPECT_NEAR(A(0, 0), -0.01 * std::cos(0.3), 1e-17);
  EXPECT_NEAR(A(1, 1), -0.01 * std::sin(0.3 + kPi / 2), 1e-17);
}

// float arms of every kind: poses and Jacobians against the double arm at the same q (float's
// rounding, scaled), and position IK in float judged by the double arm's forward kinematics.
template <class Kind, class Model>
void expect_float_matches_double(const typename Kind::template Parameters<double>& p) {
  using ArmD = mk::Arm<double, 2, Model, Kind>;
  using ArmF = mk::Arm<float, 2, Model, Kind>;
  const ArmD armd({p, p});
  const ArmF armf({p.template cast<float>(), p.template cast<float>()});
  std::mt19937_64 rng(44);
  int converged = 0;
  for (int n = 0; n < 50; ++n) {
    const typename ArmF::Joints qf = mk::test::random_feasible(armf, rng);
    const typename ArmD::Joints qd = qf.template cast<double>();
    for (double xi : {0.7, 2.0}) {
      const Eigen::Matrix4d Td = mk::pose(armd, qd, xi).matrix();
      const Eigen::Matrix4d Tf = mk::pose(armf, qf, float(xi)).matrix().template cast<double>();
      EXPECT_LT((Td - Tf).cwiseAbs().maxCoeff(), 2e-6) << Kind::name() << " xi " << xi;
      const Eigen::MatrixXd Jd = mk::jacobian(armd, qd, xi);
      const Eigen::MatrixXd Jf = mk::jacobian(armf, qf, float(xi)).template cast<double>();
      EXPECT_LT((Jd - Jf).cwiseAbs().maxCoeff(), 2e-5 * std::max(1.0, Jd.cwiseAbs().maxCoeff())) << Kind::name();
    }
    const Eigen::Vector3f target = mk::tip_pose(armf, qf).translation();
    mk::PositionOptions options;
    options.tolerance = 1e-5;  // float carries ~1e-7 m at these sizes; 1e-5 leaves the solver room
    const auto r = mk::solve_position(armf, target, armf.zero_joints(), options);
    EXPECT_TRUE(mk::within_limits(armf, r.q));
    const double judged =
        (mk::tip_pose(armd, r.q.template cast<double>()).translation() - target.template cast<double>()).norm();
    if (r.ok()) {
      EXPECT_LE(judged, 1.1e-5) << Kind::name();
    }
    converged += r.ok() && judged <= 1.1e-5;
  }
  EXPECT_EQ(converged, 50) << Kind::name();
}

TEST(SectionKinds, FloatArmsOfEveryKindMatchDoubleAndSolve) {
  expect_float_matches_double<mk::Extensors, mk::Modal<11>>(mk::paper::prototype_section<double>());
  expect_float_matches_double<mk::Extensors, mk::Exact>(mk::paper::prototype_section<double>());
  expect_float_matches_double<mk::ExtensibleBending, mk::Exact>(
      mk::ExtensibleBendingParametersd{}.with_max_bend(kPi / 2).with_length_range(0.1, 0.14));
  expect_float_matches_double<mk::InextensibleBending, mk::Modal<11>>(
      mk::InextensibleBendingParametersd{}.with_length(0.12).with_max_bend(kPi / 2));
  expect_float_matches_double<mk::TendonPairs, mk::Exact>(tendons());
  expect_float_matches_double<mk::SegmentedExtensors, mk::Modal<11>>(
      mk::SegmentedSectionParametersd{}.with_rest_length(0.15).with_radius(0.0125).with_limits(0, 0.06).with_segments(
          3));
}

}  // namespace
