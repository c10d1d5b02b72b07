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
// algorithm (pose, Jacobian dT/dmu = (dT/dq) M^-1, backbone, the solvers) works in motor space. The
// feasible set is the box of motor travel |mu| <= max_pull of the motor's section.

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
  static constexpr bool kBoxLimits = true;  // the motors' travel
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
  explicit RoutedArm(Chain arm) : arm_(std::move(arm)) {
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

  Chain arm_;
  MotorMap M_;
  MotorMap M_inverse_;
};

}  // namespace modalkin
