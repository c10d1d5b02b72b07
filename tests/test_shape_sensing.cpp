// Shape sensing (sensing/shape_sensing.hpp) judged on synthetic tracker data made here: the arm's
// forward kinematics at known joints, a base mount and joint offsets, seeded noise of 0.2 mm and
// 0.2 degrees, every kind, bends through 270 degrees along a time series. The judges: the joints' and
// bending vectors' errors measured in the standard deviations the estimate reports (their spread
// must be the noise's, and no error a wrong branch's), the kinds' inverse maps written out below by
// hand, apart from the library's.

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "modalkin/arm/routed_arm.hpp"
#include "modalkin/sensing/shape_sensing.hpp"
#include "test_support.hpp"
#include "tracker_noise.hpp"

namespace mk = modalkin;

namespace {

using mk::test::gaussian;
using mk::test::kPi;
using mk::test::kPositionSigma;
using mk::test::kRotationSigma;
using mk::test::noisy;
using mk::test::rigid;

// The arms under test: two sections of each kind, every bend to 5 rad allowed, a tilted base mount and
// a joint offset turning about z (what a routed tendon passes), the exact model.
template <class Kind>
typename Kind::template Parameters<double> wide_section();
template <>
mk::SectionParametersd wide_section<mk::Extensors>() {
  return mk::SectionParametersd{}.with_rest_length(0.15).with_radius(0.008).with_limits(0.0, 0.06);
}
template <>
mk::ExtensibleBendingParametersd wide_section<mk::ExtensibleBending>() {
  return mk::ExtensibleBendingParametersd{}.with_max_bend(5.0).with_length_range(0.10, 0.16);
}
template <>
mk::InextensibleBendingParametersd wide_section<mk::InextensibleBending>() {
  return mk::InextensibleBendingParametersd{}.with_length(0.12).with_max_bend(5.0);
}
template <>
mk::TendonPairsParametersd wide_section<mk::TendonPairs>() {
  return mk::TendonPairsParametersd{}.with_length(0.15).with_radius(0.008).with_max_pull(0.04);
}
template <>
mk::SegmentedSectionParametersd wide_section<mk::SegmentedExtensors>() {
  return mk::SegmentedSectionParametersd{}
      .with_rest_length(0.15)
      .with_radius(0.008)
      .with_limits(0.0, 0.06)
      .with_segments(6);
}

template <class Kind>
mk::Arm<double, Eigen::Dynamic, mk::Exact, Kind> wide_arm(int sections = 2) {
  using A = mk::Arm<double, Eigen::Dynamic, mk::Exact, Kind>;
  typename A::SectionList s(static_cast<std::size_t>(sections), wide_section<Kind>());
  typename A::OffsetList offsets(static_cast<std::size_t>(sections), Eigen::Isometry3d::Identity());
  for (int k = 0; k + 1 < sections; ++k) offsets[k] = rigid(0.4 + k, Eigen::Vector3d::UnitZ(), Eigen::Vector3d::Zero());
  return A(s, offsets, rigid(2.5, Eigen::Vector3d(1, 0.3, 0), Eigen::Vector3d(0.1, -0.2, 1.5)));  // hung from a ceiling
}

// Each kind's joints for a configuration (b, s), written out from the maps in kinds/*.hpp.
Eigen::Vector3d extensor_lengths(const Eigen::Vector2d& b, double extension, double r) {
  Eigen::Vector3d l;
  for (int i = 0; i < 3; ++i) {
    const double a = 2 * kPi * i / 3;
    l[i] = extension - r * (b[0] * std::cos(a) + b[1] * std::sin(a));
  }
  return l;
}
template <class Kind>
typename Kind::template Joints<double> joints_for(const typename Kind::template Parameters<double>& p,
                                                  const Eigen::Vector2d& b, double s) {
  if constexpr (std::is_same_v<Kind, mk::Extensors>) {
    return extensor_lengths(b, s - p.rest_length, p.radius);
  } else if constexpr (std::is_same_v<Kind, mk::ExtensibleBending>) {
    return Eigen::Vector3d(b[0], b[1], s);
  } else if constexpr (std::is_same_v<Kind, mk::InextensibleBending>) {
    return b;
  } else if constexpr (std::is_same_v<Kind, mk::TendonPairs>) {
    return p.radius * b;
  } else {  // |b| = 2 n asin(y), b_chord = 2 n y b / |b|, s_chord = s y / asin(y)
    const double n = p.segments, bend = b.norm(), y = std::sin(bend / (2 * n));
    const double ratio = bend > 0 ? 2 * n * y / bend : 1.0;
    return extensor_lengths(ratio * b, ratio * s - p.rest_length, p.radius);
  }
}

// A bend growing from 0.05 rad to 270 degrees over the series, each section in its own plane, the
// extensible kinds extending as they bend.
struct PathPoint {
  std::vector<Eigen::Vector2d> b;
  std::vector<double> s;
};
PathPoint path_point(int step, int steps, int sections, double base_length) {
  PathPoint p;
  const double t = double(step) / (steps - 1), bend = 0.05 + t * (1.5 * kPi - 0.05);
  for (int k = 0; k < sections; ++k) {
    const double phi = 0.7 + 2.1 * k + 0.3 * t;
    p.b.emplace_back(bend * std::cos(phi), bend * std::sin(phi));
    p.s.push_back(base_length * (1.0 + 0.05 * t));
  }
  return p;
}

template <class A>
typename A::Joints chain_joints_for(const A& chain, const PathPoint& p) {
  using Kind = typename A::Kind;
  typename A::Joints q(chain.num_joints());
  for (int k = 0; k < chain.num_sections(); ++k) {
    q.template segment<A::kDof>(A::kDof * k) = joints_for<Kind>(chain.sections()[k], p.b[k], p.s[k]);
  }
  return q;
}

// The first section's arc length half way through its limits: the path's length.
template <class A>
double mid_length(const A& arm) {
  const auto& chain = mk::chain_of(arm);
  typename A::Kind::template Joints<double> lower, upper;
  A::Kind::limits(chain.sections()[0], lower, upper);
  return A::Kind::configuration(chain.sections()[0], ((lower + upper) / 2).eval()).arc_length();
}

// The arm's own joints (a routed arm's motors) at a path point.
template <class A>
typename A::Joints arm_joints_for(const A& arm, const PathPoint& p) {
  const typename A::Joints q_chain = chain_joints_for(mk::chain_of(arm), p);
  if constexpr (mk::kMapsJoints<A>) {
    return arm.motors(q_chain);
  } else {
    return q_chain;
  }
}

template <class A>
mk::Observationsd tip_frames(const A& arm, const typename A::Joints& q, std::mt19937_64* rng) {
  mk::Observationsd o;
  for (int k = 1; k <= arm.num_sections(); ++k) {
    const Eigen::Isometry3d T = mk::pose(arm, q, double(k), mk::JointFrame::before_offset);
    o.frames.push_back({double(k), rng != nullptr ? noisy(T, *rng) : T, Eigen::Isometry3d::Identity()});
  }
  return o;
}

// Three markers on a ring of radius 15 mm on each tip disc, positions alone.
template <class A>
mk::Observationsd tip_rings(const A& arm, const typename A::Joints& q, std::mt19937_64& rng) {
  mk::Observationsd o;
  for (int k = 1; k <= arm.num_sections(); ++k) {
    const Eigen::Isometry3d T = mk::pose(arm, q, double(k), mk::JointFrame::before_offset);
    for (int m = 0; m < 3; ++m) {
      const double a = 2 * kPi * m / 3 + 0.3;
      const Eigen::Vector3d offset(0.015 * std::cos(a), 0.015 * std::sin(a), 0.0);
      const Eigen::Vector3d noise(gaussian(rng), gaussian(rng), gaussian(rng));
      o.points.push_back({double(k), T * offset + kPositionSigma * noise, offset});
    }
  }
  return o;
}

// The errors of a series in reported standard deviations.
struct Spread {
  double sum_squares = 0, worst = 0;
  int count = 0, beyond_three = 0;
  void add(double error, double sigma) {
    const double z = error / sigma;
    sum_squares += z * z;
    worst = std::max(worst, std::abs(z));
    beyond_three += std::abs(z) > 3;
    ++count;
  }
  double rms() const { return std::sqrt(sum_squares / count); }
};

template <class A>
void track_through_270_degrees(const A& arm, bool rings) {
  std::mt19937_64 rng(2026);
  mk::SensingWorkspace<A> ws(arm);
  mk::ShapeEstimateOf<A> estimate;
  mk::SensingOptions<double> options;
  options.position_sigma = kPositionSigma;
  options.rotation_sigma = kRotationSigma;
  const int steps = 120;
  Spread b_spread, q_spread;
  typename A::Joints previous;
  for (int step = 0; step < steps; ++step) {
    const PathPoint truth = path_point(step, steps, arm.num_sections(), mid_length(arm));
    const typename A::Joints q = arm_joints_for(arm, truth);
    const mk::Observationsd obs = rings ? tip_rings(arm, q, rng) : tip_frames(arm, q, &rng);
    const mk::SensingStatus status =
        mk::try_estimate_shape(arm, ws, obs, step > 0 ? &previous : nullptr, estimate, options);
    ASSERT_EQ(status, mk::SensingStatus::ok) << "step " << step << ", residual " << estimate.residual_rms;
    for (int k = 0; k < arm.num_sections(); ++k) {
      for (int c = 0; c < 2; ++c)
        b_spread.add(estimate.sections[k].b[c] - truth.b[k][c], estimate.sections[k].b_sigma[c]);
    }
    for (int j = 0; j < arm.num_joints(); ++j) q_spread.add(estimate.q[j] - q[j], estimate.joint_sigma[j]);
    previous = estimate.q;
  }
  // Errors in units of their reported sigma: a spread of 1 (the noise, as the covariance predicts it),
  // 99 % within 3 sigma, none a wrong branch (that would be hundreds of sigma).
  std::printf("b: rms %.3f sigma, %d of %d beyond 3 sigma, worst %.3f; q: rms %.3f, %d of %d beyond 3, worst %.3f\n",
              b_spread.rms(), b_spread.beyond_three, b_spread.count, b_spread.worst, q_spread.rms(),
              q_spread.beyond_three, q_spread.count, q_spread.worst);
  for (const Spread* s : {&b_spread, &q_spread}) {
    EXPECT_GT(s->rms(), 0.8);
    EXPECT_LT(s->rms(), 1.2);
    EXPECT_LE(s->beyond_three, s->count / 100 + 1) << "of " << s->count;
    EXPECT_LT(s->worst, 5.0);
  }
}

}  // namespace

template <class Kind>
class SensingEveryKind : public ::testing::Test {};
using Kinds = ::testing::Types<mk::Extensors, mk::ExtensibleBending, mk::InextensibleBending, mk::TendonPairs,
                               mk::SegmentedExtensors>;
TYPED_TEST_SUITE(SensingEveryKind, Kinds);

TYPED_TEST(SensingEveryKind, ReadsExactWorldFramesBackToRounding) {
  const auto arm = wide_arm<TypeParam>(3);
  std::mt19937_64 rng(7);
  for (int n = 0; n < 20; ++n) {
    const auto q = mk::test::random_feasible(arm, rng);
    bool within_a_turn = true;  // beyond 360 degrees a single reading cannot tell the turns: continuity does
    for (int k = 0; k < arm.num_sections(); ++k) {
      const auto c =
          TypeParam::configuration(arm.sections()[k], q.template segment<TypeParam::kDof>(TypeParam::kDof * k).eval());
      within_a_turn = within_a_turn && std::hypot(c.bx, c.by) < 6.0;
    }
    if (!within_a_turn) continue;
    const auto estimate = mk::estimate_shape(arm, tip_frames(arm, q, nullptr));
    EXPECT_EQ(estimate.status, mk::SensingStatus::ok) << mk::to_string(estimate.status);
    EXPECT_LT((estimate.q - q).cwiseAbs().maxCoeff(), 1e-9) << q.transpose();
    EXPECT_LT(estimate.max_position_error, 1e-12);
  }
}

TYPED_TEST(SensingEveryKind, FollowsFramesThrough270DegreesAtTheNoise) {
  track_through_270_degrees(wide_arm<TypeParam>(), false);
}

TYPED_TEST(SensingEveryKind, FollowsThreeMarkersPerSectionThrough270Degrees) {
  track_through_270_degrees(wide_arm<TypeParam>(), true);
}

TEST(Sensing, FollowsARoutedTendonArmThrough270Degrees) {
  track_through_270_degrees(mk::RoutedArm(wide_arm<mk::TendonPairs>()), false);
}

TEST(Sensing, HoldsTheLengthOfAnInextensibleSection) {
  const auto arm = wide_arm<mk::InextensibleBending>(1);
  std::mt19937_64 rng(3);
  const Eigen::Vector2d q(2.0, -1.0);
  const auto estimate = mk::estimate_shape(arm, tip_frames(arm, q, &rng));
  EXPECT_EQ(estimate.sections[0].s, 0.12);
  EXPECT_EQ(estimate.sections[0].s_sigma, 0.0);
  for (int j = 0; j < 2; ++j) EXPECT_LT(std::abs(estimate.q[j] - q[j]), 3 * estimate.joint_sigma[j]) << j;
  // Noise-free, the bend itself, to rounding.
  EXPECT_LT((mk::estimate_shape(arm, tip_frames(arm, q, nullptr)).q - q).norm(), 1e-10);
}

TEST(Sensing, ReportsAPoorFitForAShapeTheModelCannotTake) {
  const auto arm = wide_arm<mk::Extensors>(1);
  const Eigen::Vector3d q(0.01, 0.03, 0.0);
  mk::Observationsd obs = tip_frames(arm, q, nullptr);
  obs.frames[0].measured.linear() =
      obs.frames[0].measured.linear() * Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const auto estimate = mk::estimate_shape(arm, obs);
  EXPECT_EQ(estimate.status, mk::SensingStatus::poor_fit);
  EXPECT_GT(estimate.max_rotation_error, 0.03);  // the twist, shared out over the joints as best they can
  EXPECT_GT(estimate.residual_rms, 3.0);
}

TEST(Sensing, ReportsWhatTheMarkersCannotSee) {
  const auto arm = wide_arm<mk::Extensors>(2);
  const Eigen::VectorXd q = (Eigen::VectorXd(6) << 0.01, 0.03, 0.0, 0.02, 0.0, 0.01).finished();
  mk::Observationsd obs;
  obs.points.push_back({2.0, mk::pose(arm, q, 2.0).translation(), Eigen::Vector3d::Zero()});  // the tip, nothing else
  const auto estimate = mk::estimate_shape(arm, obs, &q);
  EXPECT_EQ(estimate.status, mk::SensingStatus::unobservable);
  EXPECT_EQ(estimate.rank, 3);
  EXPECT_TRUE(std::isinf(estimate.joint_sigma.maxCoeff()));
}

TEST(Sensing, SaysWhenTwoBranchesFitAndFollowsThePrevious) {
  // An extensible section at theta and at theta + 2 pi with its length scaled to the same radius has
  // the same tip frame: only continuity tells them apart.
  const auto arm = wide_arm<mk::ExtensibleBending>(1);
  const Eigen::Vector2d b(0.8, 0.6);  // theta = 1
  const Eigen::Vector3d near(b[0], b[1], 0.12), wound = near * (1 + 2 * kPi);
  const mk::Observationsd obs = tip_frames(arm, near, nullptr);
  const auto fresh = mk::estimate_shape(arm, obs);
  EXPECT_EQ(fresh.status, mk::SensingStatus::ok);
  EXPECT_LT((fresh.q - near).norm(), 1e-9);
  const Eigen::VectorXd previous = wound * 1.001;
  const auto tracked = mk::estimate_shape(arm, obs, &previous);
  EXPECT_EQ(tracked.status, mk::SensingStatus::ambiguous);
  EXPECT_LT((tracked.q - wound).norm(), 1e-6);
}

TEST(Sensing, RejectsInvalidObservations) {
  const auto arm = wide_arm<mk::Extensors>(2);
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
  mk::Observationsd obs = tip_frames(arm, q, nullptr);
  obs.frames[1].xi = 2.5;
  EXPECT_THROW(mk::estimate_shape(arm, obs), std::invalid_argument);
  obs = tip_frames(arm, q, nullptr);
  obs.frames[0].measured.translation()[1] = NAN;
  EXPECT_THROW(mk::estimate_shape(arm, obs), std::invalid_argument);
  EXPECT_THROW(mk::estimate_shape(arm, mk::Observationsd{}), std::invalid_argument);
  const Eigen::VectorXd short_previous = Eigen::VectorXd::Zero(3);
  EXPECT_THROW(mk::estimate_shape(arm, tip_frames(arm, q, nullptr), &short_previous), std::invalid_argument);
}

TEST(Sensing, TakesTheTrackerFrame) {
  const auto arm = wide_arm<mk::TendonPairs>(2);
  const Eigen::VectorXd q = (Eigen::VectorXd(4) << 0.01, -0.02, 0.03, 0.005).finished();
  mk::Observationsd world = tip_frames(arm, q, nullptr), tracker = world;
  tracker.world_from_tracker = rigid(-1.1, Eigen::Vector3d(0.2, 1, 0.5), Eigen::Vector3d(2, 1, 0));
  for (auto& o : tracker.frames) o.measured = tracker.world_from_tracker.inverse() * o.measured;
  EXPECT_LT((mk::estimate_shape(arm, tracker).q - q).norm(), 1e-10);
}

// ---- frames that are not the identity, judged from outside -----------------------------------------
// The measurements are made here by composing transforms by hand: a tracked body at xi seen as
// tracker_from_world * pose(xi) * F, a marker as tracker_from_world * (pose(xi) * m). An offset composed
// on the wrong side (F * pose), its inverse used for it, or a tracker frame dropped each move q by
// millimetres of joint, far beyond the 1e-9 asked here.

// Tilted, non-symmetric rigid transforms: a turn about a skew axis and a translation off every axis.
Eigen::Isometry3d tilted_body(int k) {
  return rigid(0.6 + 0.35 * k, Eigen::Vector3d(1.0, -2.0, 0.5 + k), Eigen::Vector3d(0.012, -0.02 + 0.004 * k, 0.031));
}
const Eigen::Isometry3d kTrackerInWorld = rigid(-1.1, Eigen::Vector3d(0.2, 1, 0.5), Eigen::Vector3d(2, 1, -0.3));

template <class A>
typename A::Joints bent_joints(const A& arm) {
  return arm_joints_for(arm, path_point(50, 120, arm.num_sections(), mid_length(arm)));
}

template <class Kind>
class SensingTiltedFrames : public ::testing::Test {};
TYPED_TEST_SUITE(SensingTiltedFrames, Kinds);

TYPED_TEST(SensingTiltedFrames, ReadsBodiesOffTheBackboneThroughTheirOffsets) {
  const auto arm = wide_arm<TypeParam>(2);
  const auto q = bent_joints(arm);
  mk::Observationsd obs;
  for (const double xi : {0.6, 1.0, 2.0}) {
    const Eigen::Isometry3d F = tilted_body(static_cast<int>(10 * xi));
    obs.frames.push_back({xi, mk::pose(arm, q, xi, mk::JointFrame::before_offset) * F, F});
  }
  const auto estimate = mk::estimate_shape(arm, obs);
  EXPECT_EQ(estimate.status, mk::SensingStatus::ok) << mk::to_string(estimate.status);
  EXPECT_LT((estimate.q - q).norm(), 1e-9) << TypeParam::name() << ": " << (estimate.q - q).transpose();
}

TYPED_TEST(SensingTiltedFrames, ReadsRingsAndBodiesInATiltedTrackerFrame) {
  const auto arm = wide_arm<TypeParam>(2);
  const auto q = bent_joints(arm);
  mk::Observationsd obs;
  obs.world_from_tracker = kTrackerInWorld;
  const Eigen::Isometry3d tracker_from_world = kTrackerInWorld.inverse();
  const Eigen::Isometry3d F = tilted_body(3);
  obs.frames.push_back({1.0, tracker_from_world * mk::pose(arm, q, 1.0, mk::JointFrame::before_offset) * F, F});
  const Eigen::Isometry3d tip = mk::pose(arm, q, 2.0, mk::JointFrame::before_offset);
  for (int m = 0; m < 3; ++m) {  // a ring of 15 mm radius, 4 mm above the tip disc
    const double a = 2 * kPi * m / 3 + 0.3;
    const Eigen::Vector3d offset(0.015 * std::cos(a), 0.015 * std::sin(a), 0.004);
    obs.points.push_back({2.0, tracker_from_world * (tip * offset), offset});
  }
  const auto estimate = mk::estimate_shape(arm, obs);
  EXPECT_EQ(estimate.status, mk::SensingStatus::ok) << mk::to_string(estimate.status);
  EXPECT_LT((estimate.q - q).norm(), 1e-9) << TypeParam::name() << ": " << (estimate.q - q).transpose();
  // The same markers read as if the tracker were the world: the tracker frame is no small term.
  obs.world_from_tracker = Eigen::Isometry3d::Identity();
  EXPECT_GT((mk::estimate_shape(arm, obs).q - q).norm(), 1e-3);
}

TEST(Sensing, ReadsABodyOnTheToolThroughItsFrameOffset) {
  // Observations are before the joint offset at their xi, so a body on the tool (after the last joint
  // offset, a gripper 30 mm out and turned) is given at xi = N with the tool offset in its frame
  // offset: measured tip_pose * F (the arm's frame after the offset), offset T_tool * F.
  using A = mk::Arm<double, Eigen::Dynamic, mk::Exact, mk::Extensors>;
  const Eigen::Isometry3d tool = rigid(0.9, Eigen::Vector3d(0.3, -1, 2), Eigen::Vector3d(0.004, -0.01, 0.03));
  const A arm({wide_section<mk::Extensors>(), wide_section<mk::Extensors>()},
              {rigid(0.4, Eigen::Vector3d::UnitZ(), Eigen::Vector3d::Zero()), tool},
              rigid(2.5, Eigen::Vector3d(1, 0.3, 0), Eigen::Vector3d(0.1, -0.2, 1.5)));
  const auto q = bent_joints(arm);
  const Eigen::Isometry3d F = tilted_body(4);
  mk::Observationsd obs;
  obs.frames.push_back({1.0, mk::pose(arm, q, 1.0, mk::JointFrame::before_offset), Eigen::Isometry3d::Identity()});
  obs.frames.push_back({2.0, mk::tip_pose(arm, q) * F, tool * F});
  const auto estimate = mk::estimate_shape(arm, obs);
  EXPECT_EQ(estimate.status, mk::SensingStatus::ok) << mk::to_string(estimate.status);
  EXPECT_LT((estimate.q - q).norm(), 1e-9) << (estimate.q - q).transpose();
  obs.frames[1].offset = F;  // the tool offset left out: the tip is read 30 mm off
  EXPECT_GT((mk::estimate_shape(arm, obs).q - q).norm(), 1e-3);
}

TEST(SectionConfiguration, ReadsBendsBeyond180Degrees) {
  const auto arm = wide_arm<mk::ExtensibleBending>(1);
  std::mt19937_64 rng(11);
  for (int n = 0; n < 500; ++n) {
    const double bend = mk::test::uniform(rng, 0.01, 6.2), phi = mk::test::uniform(rng, -kPi, kPi);
    const Eigen::Vector2d b(bend * std::cos(phi), bend * std::sin(phi));
    const double s = mk::test::uniform(rng, 0.05, 0.3);
    const Eigen::Isometry3d section = arm.base().inverse() * mk::pose(arm, Eigen::Vector3d(b[0], b[1], s), 1.0);
    const auto fit = mk::section_configuration(section);
    EXPECT_LT((fit.b - b).norm(), 1e-9) << b.transpose();
    EXPECT_NEAR(fit.s, s, 1e-10);
    const auto held = mk::section_configuration(section, s);
    EXPECT_LT((held.b - b).norm(), 1e-9);
  }
  // The case users met: b = (-3.54, 0) read back as (2.74, 0) before.
  const auto fit = mk::section_configuration(mk::constant_curvature_transform(Eigen::Vector2d(-3.54, 0), 0.18));
  EXPECT_LT((fit.b - Eigen::Vector2d(-3.54, 0)).norm(), 1e-12);
}
