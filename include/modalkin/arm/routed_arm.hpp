#pragma once
// A multisection tendon-driven arm commanded in motor space. Each section's tendons (TendonPairs:
// two antagonistic pairs at 0/90/180/270 degrees, radius r_k, anchored at the section's tip) run
// through every section before it, so a motor's pull is the sum of its tendon's shortening over the
// sections it crosses:
//
//   pull of section k's tendon at angle a through section j <= k:  r_k (bx_j cos a_jk + by_j sin a_jk),
//   a_jk = a + (z-rotations of the joint offsets of sections j..k-1),
//
// with the tendon keeping its angle and radius along the arm (no twist). With the sections' pulls
// d_j = r_j b_j as joint variables, motors mu = M q where M is block lower-triangular with identity
// blocks on the diagonal: always invertible, and mu of sections beyond xi does not move the frame at
// xi. RoutedArm<Arm> is a joint-mapped arm (arm/arm_traits.hpp) with motors for joints: every
// algorithm (pose, Jacobian dT/dmu = (dT/dq) M^-1, backbone, the solvers) works in motor space. Its
// feasible set is one of RoutedLimits: the box of motor travel, or each section's own pull in its box.

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "modalkin/arm/arm.hpp"
#include "modalkin/kinds/tendon_pairs.hpp"

namespace modalkin {

// What bounds a routed arm's motors mu. motor_travel: each motor's travel, |mu_i| <= max_pull of its
// section (a box). section_pulls: each section's own pull, |q_i| <= max_pull with q = M^-1 mu (the
// section's bend, as a bench arm's backbone limits it, whatever the proximal sections pull on its
// tendons): a parallelotope in motor space, the box of the chain's joints.
enum class RoutedLimits { motor_travel, section_pulls };

template <class Arm_>
class RoutedArm {
  static_assert(std::is_same_v<typename Arm_::Kind, TendonPairs>, "RoutedArm: sections of kind TendonPairs");

 public:
  using Chain = Arm_;  // the arm of section pulls it maps its motors onto
  using Scalar = typename Chain::Scalar;
  using Model = typename Chain::Model;
  using Kind = typename Chain::Kind;
  static constexpr int kSections = Chain::kSections;
  static constexpr int kDof = Chain::kDof;
  static constexpr bool kBoxLimits = false;  // a box for motor_travel only: box_limits() says at run time
  static constexpr int kJoints = Chain::kJoints;
  using Joints = typename Chain::Joints;  // motor pulls, m: two per section
  using SectionJoints = typename Chain::SectionJoints;
  using Transform = typename Chain::Transform;
  using Jacobian = typename Chain::Jacobian;
  using PositionJacobian = typename Chain::PositionJacobian;
  using PoseDerivatives = typename Chain::PoseDerivatives;
  using Frames = typename Chain::Frames;
  template <class T>
  using PerSection = typename Chain::template PerSection<T>;
  template <class T>
  using PerJoint = typename Chain::template PerJoint<T>;
  using MotorMap = Eigen::Matrix<Scalar, kJoints, kJoints>;

  // Throws std::invalid_argument when a joint offset between sections tilts the backbone (not a
  // rotation about z): a tendon routed through it is not modelled.
  explicit RoutedArm(Chain arm, RoutedLimits limits = RoutedLimits::motor_travel)
      : arm_(std::move(arm)), limits_(limits) {
    if (limits != RoutedLimits::motor_travel && limits != RoutedLimits::section_pulls) {
      throw std::invalid_argument("modalkin: RoutedArm: limits must be motor_travel or section_pulls");
    }
    const int n = arm_.num_joints();
    M_ = MotorMap::Identity(n, n);
    for (int k = 1; k < arm_.num_sections(); ++k) {
      const Scalar r_k = arm_.sections()[static_cast<std::size_t>(k)].radius;
      Scalar twist(0);  // a_jk - a, accumulated from section k back to j
      for (int j = k - 1; j >= 0; --j) {
        const auto& offset = arm_.joint_offsets()[static_cast<std::size_t>(j)];
        twist += z_rotation(offset, j);
        const Scalar r_j = arm_.sections()[static_cast<std::size_t>(j)].radius;
        using std::cos;
        using std::sin;
        for (int m = 0; m < 2; ++m) {  // section k's tendon at angle m * 90 degrees
          const Scalar a = Scalar(m * EIGEN_PI / 2) + twist;
          // pull through j = r_k (bx_j cos a + by_j sin a), bx_j = d1_j / r_j, by_j = d2_j / r_j
          M_(2 * k + m, 2 * j) = r_k / r_j * cos(a);
          M_(2 * k + m, 2 * j + 1) = r_k / r_j * sin(a);
        }
      }
    }
    // M is unit lower-triangular: its inverse by forward substitution, column by column (Eigen's
    // general inverse goes through GEMM kernels that GCC 12 warns about under AVX-512).
    M_inverse_ = MotorMap::Identity(n, n);
    for (int c = 0; c < n; ++c) {
      for (int i = c + 1; i < n; ++i) {
        Scalar v(0);
        for (int k = c; k < i; ++k) v -= M_(i, k) * M_inverse_(k, c);
        M_inverse_(i, c) = v;
      }
    }
  }

  const Chain& chain() const noexcept { return arm_; }
  const MotorMap& motor_map() const noexcept { return M_; }                // mu = M q
  const MotorMap& chain_joint_map() const noexcept { return M_inverse_; }  // q = M^-1 mu

  int num_sections() const noexcept { return arm_.num_sections(); }
  int num_joints() const noexcept { return arm_.num_joints(); }
  Joints zero_joints() const { return arm_.zero_joints(); }

  // Section pulls q from motor pulls mu (into caller storage of the right size, or returned), and back.
  void chain_joints(const Joints& mu, Joints& q) const noexcept { q.noalias() = M_inverse_.lazyProduct(mu); }
  Joints section_joints(const Joints& mu) const noexcept { return M_inverse_.lazyProduct(mu); }
  Joints motors(const Joints& q) const noexcept { return M_.lazyProduct(q); }

  RoutedLimits limits() const noexcept { return limits_; }
  bool box_limits() const noexcept { return limits_ == RoutedLimits::motor_travel; }

  // The box of section k's motors: their travel, or the bounds of the parallelotope of section pulls.
  void motor_limits(int k, SectionJoints& lower, SectionJoints& upper) const noexcept {
    Kind::limits(section(k), lower, upper);
    if (box_limits()) return;
    SectionJoints lo, hi;
    for (int m = 0; m < kDof; ++m) {
      const int i = kDof * k + m;
      lower[m] = upper[m] = Scalar(0);
      for (int s = 0; s <= k; ++s) {
        Kind::limits(section(s), lo, hi);
        for (int c = 0; c < kDof; ++c) {
          const Scalar a = M_(i, kDof * s + c) * lo[c], b = M_(i, kDof * s + c) * hi[c];
          lower[m] += a < b ? a : b;
          upper[m] += a < b ? b : a;
        }
      }
    }
  }

  // Section k's own pulls at motors mu, by rows of M^-1 (no storage for the whole q).
  SectionJoints section_pulls(const Joints& mu, int k) const noexcept {
    SectionJoints qk;
    for (int m = 0; m < kDof; ++m) {
      const int i = kDof * k + m;
      qk[m] = M_inverse_.row(i).head(i + 1).dot(mu.head(i + 1));
    }
    return qk;
  }

  // Whether motors mu (of the arm's size, finite) are within the limits.
  bool feasible(const Joints& mu) const noexcept {
    SectionJoints qk;
    for (int k = 0; k < num_sections(); ++k) {
      if (box_limits()) {
        qk = mu.template segment<kDof>(kDof * k);
      } else {  // to the rounding of M^-1 M (the box holds 0): project's own answers are feasible
        qk = section_pulls(mu, k) * (Scalar(1) - Scalar(16) * Eigen::NumTraits<Scalar>::epsilon());
      }
      if (!Kind::feasible(section(k), qk)) return false;
    }
    return true;
  }

  // Motors mu moved into the limits, in place: the nearest travel in the box; for section pulls, each
  // section's pull moved to the nearest in its box, the motors following (nearest in the sections'
  // coordinates, not in the motors').
  void project(Joints& mu) const noexcept {
    const int n = num_joints();
    if (!box_limits()) {  // feasible motors stay as they are, to the bit
      if (feasible(mu)) return;
      // q = M^-1 mu by forward substitution, in place (M is unit lower-triangular)
      for (int i = 0; i < n; ++i) mu[i] -= M_.row(i).head(i).dot(mu.head(i));
    }
    for (int k = 0; k < num_sections(); ++k) {
      SectionJoints qk = mu.template segment<kDof>(kDof * k);
      Kind::project(section(k), qk);
      mu.template segment<kDof>(kDof * k) = qk;
    }
    if (!box_limits()) {  // mu = M q, in place from the last row up
      for (int i = n - 1; i >= 0; --i) mu[i] += M_.row(i).head(i).dot(mu.head(i));
    }
  }

 private:
  // The angle of a joint offset that rotates about z (and may translate along it).
  static Scalar z_rotation(const Transform& T, int j) {
    const auto R = T.linear();
    // Squares, not abs: any scalar the arm takes (an autodiff one for calibration/) has * and <.
    const Scalar cos_tilt_defect = R(2, 2) - Scalar(1), x = T.translation()[0], y = T.translation()[1];
    if (cos_tilt_defect * cos_tilt_defect + x * x + y * y > Scalar(1e-24)) {
      std::ostringstream m;
      m << "modalkin: RoutedArm: the joint offset of section " << j + 1
        << " is not a rotation about z (with a translation along z): tendons routed through it are not modelled";
      throw std::invalid_argument(m.str());
    }
    using std::atan2;
    return atan2(R(1, 0), R(0, 0));
  }

  const typename Chain::Section& section(int k) const noexcept { return arm_.sections()[static_cast<std::size_t>(k)]; }

  Chain arm_;
  RoutedLimits limits_;
  MotorMap M_;
  MotorMap M_inverse_;
};

}  // namespace modalkin
