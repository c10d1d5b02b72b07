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
// xi. RoutedArm<Arm> has the interface of the arm with motors for joints: pose, Jacobian dT/dmu =
// (dT/dq) M^-1, backbone, and so every solver (solve_position, solve_pose, ...) works in motor space.
// The feasible set is the box of motor travel |mu| <= max_pull of the motor's section.

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "modalkin/arm.hpp"
#include "modalkin/kinds/tendon_pairs.hpp"

namespace modalkin {

template <class Arm_>
class RoutedArm {
  static_assert(std::is_same_v<typename Arm_::Kind, TendonPairs>, "RoutedArm: sections of kind TendonPairs");

 public:
  using Arm = Arm_;
  using Scalar = typename Arm::Scalar;
  using Model = typename Arm::Model;
  using Kind = typename Arm::Kind;
  static constexpr int kSections = Arm::kSections;
  static constexpr int kDof = Arm::kDof;
  static constexpr bool kBoxLimits = true;  // the motors' travel
  static constexpr int kJoints = Arm::kJoints;
  using Joints = typename Arm::Joints;  // motor pulls, m: two per section
  using SectionJoints = typename Arm::SectionJoints;
  using Transform = typename Arm::Transform;
  using Jacobian = typename Arm::Jacobian;
  using PositionJacobian = typename Arm::PositionJacobian;
  using PoseDerivatives = typename Arm::PoseDerivatives;
  using Frames = typename Arm::Frames;
  using MotorMap = Eigen::Matrix<Scalar, kJoints, kJoints>;

  // Throws std::invalid_argument when a joint offset between sections tilts the backbone (not a
  // rotation about z): a tendon routed through it is not modelled.
  explicit RoutedArm(Arm arm) : arm_(std::move(arm)) {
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
    // M is unit lower-triangular: its inverse by forward substitution, column by column (written out:
    // Eigen's general inverse goes through GEMM kernels that GCC 12 warns about under AVX-512).
    M_inverse_ = MotorMap::Identity(n, n);
    for (int c = 0; c < n; ++c) {
      for (int i = c + 1; i < n; ++i) {
        Scalar v(0);
        for (int k = c; k < i; ++k) v -= M_(i, k) * M_inverse_(k, c);
        M_inverse_(i, c) = v;
      }
    }
  }

  const Arm& arm() const noexcept { return arm_; }
  const MotorMap& motor_map() const noexcept { return M_; }  // mu = M q

  int num_sections() const noexcept { return arm_.num_sections(); }
  int num_joints() const noexcept { return arm_.num_joints(); }
  Joints zero_joints() const { return arm_.zero_joints(); }

  // Section pulls q from motor pulls mu, and back.
  Joints section_joints(const Joints& mu) const noexcept { return M_inverse_.lazyProduct(mu); }
  Joints motors(const Joints& q) const noexcept { return M_.lazyProduct(q); }

  // ---- hot path, in motor space ----------------------------------------------------------------
  Status try_pose(const Joints& mu, const Scalar& xi, Transform& out,
                  JointFrame frame = JointFrame::after_offset) const noexcept {
    if (mu.size() != num_joints()) return Status::invalid_input;
    return arm_.try_pose(section_joints(mu), xi, out, frame);
  }
  Status try_jacobian(const Joints& mu, const Scalar& xi, Jacobian& J, Transform* pose = nullptr,
                      JointFrame frame = JointFrame::after_offset) const noexcept {
    if (mu.size() != num_joints()) return Status::invalid_input;
    const Status s = arm_.try_jacobian(section_joints(mu), xi, J, pose, frame);
    if (s == Status::ok) J = J.lazyProduct(M_inverse_).eval();
    return s;
  }
  Status try_position_jacobian(const Joints& mu, const Scalar& xi, PositionJacobian& Jp, Transform* pose = nullptr,
                               JointFrame frame = JointFrame::after_offset) const noexcept {
    if (mu.size() != num_joints()) return Status::invalid_input;
    const Status s = arm_.try_position_jacobian(section_joints(mu), xi, Jp, pose, frame);
    if (s == Status::ok) Jp = Jp.lazyProduct(M_inverse_).eval();
    return s;
  }
  Status try_pose_derivatives(const Joints& mu, const Scalar& xi, PoseDerivatives& D, Transform* pose = nullptr,
                              JointFrame frame = JointFrame::after_offset) const noexcept {
    if (mu.size() != num_joints()) return Status::invalid_input;
    const Status s = arm_.try_pose_derivatives(section_joints(mu), xi, D, pose, frame);
    if (s == Status::ok) D = D.lazyProduct(M_inverse_).eval();
    return s;
  }
  Status try_backbone(const Joints& mu, Transform* frames, int count) const noexcept {
    if (mu.size() != num_joints()) return Status::invalid_input;
    return arm_.try_backbone(section_joints(mu), frames, count);
  }

  // ---- throwing wrappers ---------------------------------------------------------------------------
  Transform pose(const Joints& mu, const Scalar& xi, JointFrame frame = JointFrame::after_offset) const {
    require_size(mu, "pose");
    return arm_.pose(section_joints(mu), xi, frame);
  }
  Transform tip_pose(const Joints& mu, JointFrame frame = JointFrame::after_offset) const {
    return pose(mu, Scalar(num_sections()), frame);
  }
  Jacobian jacobian(const Joints& mu, const Scalar& xi, JointFrame frame = JointFrame::after_offset) const {
    require_size(mu, "jacobian");
    return arm_.jacobian(section_joints(mu), xi, frame).lazyProduct(M_inverse_);
  }
  Frames backbone(const Joints& mu, int count) const {
    require_size(mu, "backbone");
    return arm_.backbone(section_joints(mu), count);
  }

  // ---- the feasible set: each motor's travel, |mu_i| <= max_pull of its section ------------------
  Joints lower_limits() const { return arm_.lower_limits(); }
  Joints upper_limits() const { return arm_.upper_limits(); }
  void section_bounds(int k, SectionJoints& lower, SectionJoints& upper) const noexcept {
    arm_.section_bounds(k, lower, upper);
  }
  bool within_limits(const Joints& mu) const noexcept { return arm_.within_limits(mu); }
  void project_to_limits(Joints& mu) const noexcept { arm_.project_to_limits(mu); }
  void clamp_to_limits(Joints& mu) const noexcept { arm_.project_to_limits(mu); }
  Scalar step_size(const Joints& dmu) const noexcept { return arm_.step_size(dmu); }
  template <class Gradient>
  void pull_back_through_projection(const Joints& x, Gradient& g) const noexcept {
    arm_.pull_back_through_projection(x, g);
  }
  template <class Matrix>
  void hold_at_limits(const Joints& mu, const Joints& descent, Matrix& M) const noexcept {
    arm_.hold_at_limits(mu, descent, M);
  }

 private:
  // The angle of a joint offset that rotates about z (and may translate along it).
  static Scalar z_rotation(const Transform& T, int j) {
    const auto R = T.linear();
    const Scalar tilt = std::abs(double(R(2, 2)) - 1.0) + std::abs(double(T.translation()[0])) +
                        std::abs(double(T.translation()[1]));
    if (tilt > Scalar(1e-12)) {
      std::ostringstream m;
      m << "modalkin: RoutedArm: the joint offset of section " << j + 1
        << " is not a rotation about z (with a translation along z): tendons routed through it are not modelled";
      throw std::invalid_argument(m.str());
    }
    using std::atan2;
    return atan2(R(1, 0), R(0, 0));
  }

  void require_size(const Joints& mu, const char* what) const {
    if (mu.size() != num_joints()) {
      throw std::invalid_argument(std::string("modalkin: RoutedArm::") + what + ": mu has " +
                                  std::to_string(mu.size()) + " entries; this arm has " +
                                  std::to_string(num_joints()) + " motors (2 per section)");
    }
  }

  Arm arm_;
  MotorMap M_;
  MotorMap M_inverse_;
};

}  // namespace modalkin
