#pragma once
// Shared helpers: seeded random joints, the models under test, tolerances per scalar, and the judges
// of a solve written here, apart from the solvers (forward kinematics at the returned q, the angle
// between rotations by a formula the library does not use).

#include <cmath>
#include <random>

#include <Eigen/Core>
#include <Eigen/SVD>
#include <gtest/gtest.h>

#include "modalkin/modalkin.hpp"
#include "modalkin/paper/prototype.hpp"

namespace modalkin::test {

template <class Scalar>
struct Tolerance;
template <>
struct Tolerance<double> {
  static constexpr double tight = 1e-12;
};
template <>
struct Tolerance<float> {
  static constexpr float tight = 2e-5f;
};

// Uniform in [lo, hi), mapped by hand from mt19937_64's output (which the standard fixes, unlike
// uniform_real_distribution's mapping): every standard library draws the same numbers.
inline double uniform(std::mt19937_64& rng, double lo = 0.0, double hi = 1.0) {
  const double unit = double(rng() >> 11) * 0x1p-53;  // 53 random bits in [0, 1)
  return lo + unit * (hi - lo);
}

// The same as a distribution object: Uniform u(lo, hi); u(rng).
struct Uniform {
  double lo, hi;
  Uniform(double lo_, double hi_) : lo(lo_), hi(hi_) {}
  double operator()(std::mt19937_64& rng) const { return uniform(rng, lo, hi); }
};

// Uniform in [lo, hi]^3, seeded: every run sees the same points.
template <class Scalar>
Vector3<Scalar> random_section_q(std::mt19937_64& rng, double lo = 0.0, double hi = 0.06) {
  const double a = uniform(rng, lo, hi), b = uniform(rng, lo, hi), c = uniform(rng, lo, hi);
  return Vector3<Scalar>(Scalar(a), Scalar(b), Scalar(c));
}

template <class Arm>
typename Arm::Joints random_joints(const Arm& arm, std::mt19937_64& rng) {
  typename Arm::Joints q(arm.num_joints());
  for (int j = 0; j < arm.num_joints(); ++j) {
    const auto& s = arm.sections()[static_cast<std::size_t>(j / 3)];
    q[j] = typename Arm::Scalar(uniform(rng, double(s.l_min), double(s.l_max)));
  }
  return q;
}

// Uniform in any kind's feasible set: uniform in its box of limits, rejecting points outside (a disk
// of bending fills pi/4 of its square).
template <class Arm>
typename Arm::Joints random_feasible(const Arm& arm, std::mt19937_64& rng) {
  const typename Arm::Joints lo = modalkin::lower_limits(arm), hi = modalkin::upper_limits(arm);
  typename Arm::Joints q(arm.num_joints());
  do {
    for (int j = 0; j < arm.num_joints(); ++j) q[j] = lo[j] + typename Arm::Scalar(uniform(rng)) * (hi[j] - lo[j]);
  } while (!modalkin::within_limits(arm, q));
  return q;
}

// Distance of q from the nearest straight pose l1 = l2 = l3 (the CP singularity), u of eq. (2).
template <class Scalar>
double bend_measure(const Vector3<Scalar>& q) {
  const double a = double(q[0]), b = double(q[1]), c = double(q[2]);
  return std::sqrt(std::max(0.0, a * a + b * b + c * c - a * b - a * c - b * c));
}

// The rotation nearest to M (its polar factor U V^T, by SVD): the orientation a truncated model's
// matrix, off SO(3) by its truncation error, stands for. A rotation is its own.
inline Eigen::Matrix3d nearest_rotation(const Eigen::Matrix3d& M) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d U = svd.matrixU();
  if ((U * svd.matrixV().transpose()).determinant() < 0) U.col(2) = -U.col(2);
  return U * svd.matrixV().transpose();
}

// Angle between the orientations of two matrices from the Frobenius distance of their nearest
// rotations, |Ra - Rb|_F = 2 sqrt(2) sin(theta / 2): accurate near 0, where successes are judged;
// not the library's formula (ik/pose.hpp).
inline double angle_between(const Eigen::Matrix3d& Ma, const Eigen::Matrix3d& Mb) {
  const double d = (nearest_rotation(Ma) - nearest_rotation(Mb)).norm();
  return 2 * std::asin(std::min(1.0, d / (2 * std::sqrt(2.0))));
}

// How far the arm's own forward kinematics at q lands from a target: what a success is judged by.
struct Miss {
  double position;  // m
  double angle;     // rad
};
template <class Arm>
Miss miss(const Arm& arm, const typename Arm::Joints& q, const Eigen::Vector3d& p, const Eigen::Matrix3d& R,
          double xi = -1, JointFrame frame = JointFrame::after_offset) {
  const auto T = modalkin::pose(arm, q, xi < 0 ? double(arm.num_sections()) : xi, frame);
  const Eigen::Vector3d t = T.translation().template cast<double>();
  const Eigen::Matrix3d L = T.linear().template cast<double>();
  return {(t - p).norm(), angle_between(L, R)};
}

// The two measures of orientation agree to rounding for rotations. A truncated model's matrices
// are off SO(3) by their defects, and a redundant arm meets the target's orientation at a q whose
// matrix is stretched otherwise (|R - R*|_F up to 4e-4 where the angle is 1e-8): the library's
// measure (the angle of R*^T R) then differs from the angle between nearest rotations by at most
// the defects times that difference, to first order.
inline double orientation_slack(double judged, const Eigen::Matrix3d& target, const Eigen::Matrix3d& reached) {
  const auto defect = [](const Eigen::Matrix3d& M) {
    return (M.transpose() * M - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  };
  return 1e-12 + 0.05 * judged + (defect(target) + defect(reached)) * (reached - target).norm();
}
inline ::testing::AssertionResult orientations_agree(double reported, double judged, const Eigen::Matrix3d& target,
                                                     const Eigen::Matrix3d& reached) {
  const double allowed = orientation_slack(judged, target, reached);
  if (std::abs(reported - judged) <= allowed) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "reported " << reported << " rad, judged " << judged << " rad, allowed "
                                       << allowed;
}

// A pose solve counts as reached when the forward kinematics at its q is within (position, angle) of
// the target. The solver's own figures must then agree with the judge's (they are reported to users).
template <class Arm, class Result>
bool reached(const Arm& arm, const Result& r, const Eigen::Vector3d& p, const Eigen::Matrix3d& R, double position,
             double angle, double xi = -1, JointFrame frame = JointFrame::after_offset) {
  const Miss m = miss(arm, r.q, p, R, xi, frame);
  const bool ok = m.position <= position && m.angle <= angle;
  if (ok) {
    EXPECT_NEAR(double(r.position_error), m.position, 1e-12) << "the solver's position error is not the arm's";
    const Eigen::Matrix3d at = modalkin::pose(arm, r.q, xi < 0 ? double(arm.num_sections()) : xi, frame).linear();
    EXPECT_TRUE(orientations_agree(double(r.orientation_error), m.angle, R, at))
        << "the solver's orientation error is not the arm's";
  }
  return ok;
}

// A converged status must hold by the judge at the solver's own tolerances (options' defaults:
// 1e-7 m, 1e-6 rad), up to rounding and the measures' difference for truncated models.
template <class Arm, class Result>
void expect_converged_is_true(const Arm& arm, const Result& r, const Eigen::Vector3d& p, const Eigen::Matrix3d& R,
                              double position = 1e-7, double angle = 1e-6) {
  if (!r.ok()) return;
  const Miss m = miss(arm, r.q, p, R);
  EXPECT_LE(m.position, position * (1 + 1e-9)) << "converged, but the arm is not there";
  const Eigen::Matrix3d at = modalkin::tip_pose(arm, r.q).linear();
  EXPECT_LE(m.angle, angle + orientation_slack(m.angle, R, at)) << "converged, but the arm is not turned so";
}

// The position alone, likewise.
template <class Arm, class Result>
bool reached_position(const Arm& arm, const Result& r, const Eigen::Vector3d& p, double position, double xi = -1,
                      JointFrame frame = JointFrame::after_offset) {
  const double m = miss(arm, r.q, p, Eigen::Matrix3d::Identity(), xi, frame).position;
  if (m <= position) {
    EXPECT_NEAR(double(r.position_error), m, 1e-12) << "the solver's error is not the arm's";
  }
  return m <= position;
}

}  // namespace modalkin::test
