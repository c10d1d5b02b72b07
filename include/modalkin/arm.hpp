#pragma once
// A multisection continuum arm (section 4): N sections of one model, each followed by a constant joint
// offset T_k^J (eq. 9), with the pose and the Jacobian at any xi in [0, N] along the arm.
//
// Sections is the section count at compile time (fixed-size Eigen types, no heap allocation in any
// noexcept function) or Eigen::Dynamic for a count chosen at start-up.

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <Eigen/StdVector>

#include "modalkin/detail/inline.hpp"
#include "modalkin/detail/joint_offset.hpp"
#include "modalkin/section_elements.hpp"
#include "modalkin/section_parameters.hpp"
#include "modalkin/status.hpp"
#include "modalkin/xi.hpp"

namespace modalkin {

template <class Scalar_, int Sections, class Model_>
class Arm {
  static_assert(Sections == Eigen::Dynamic || Sections >= 1, "Arm: at least one section");

 public:
  using Scalar = Scalar_;
  using Model = Model_;
  static constexpr int kSections = Sections;
  static constexpr int kJoints = Sections == Eigen::Dynamic ? Eigen::Dynamic : 3 * Sections;

  using Section = SectionParameters<Scalar>;
  using Transform = Eigen::Transform<Scalar, 3, Eigen::Isometry>;
  using Joints = Eigen::Matrix<Scalar, kJoints, 1>;
  using Jacobian = Eigen::Matrix<Scalar, 6, kJoints>;  // linear velocity on top, angular below
  using Frames = std::vector<Transform, Eigen::aligned_allocator<Transform>>;
  using SectionList = std::conditional_t<Sections == Eigen::Dynamic, std::vector<Section>,
                                         std::array<Section, (Sections > 0 ? Sections : 1)>>;
  using OffsetList = std::conditional_t<Sections == Eigen::Dynamic, Frames,
                                        std::array<Transform, (Sections > 0 ? Sections : 1)>>;

 private:
  using RotationPartials = std::conditional_t<kJoints == Eigen::Dynamic, std::vector<Matrix3<Scalar>>,
                                              std::array<Matrix3<Scalar>, (kJoints > 0 ? kJoints : 1)>>;
  using PreparedOffsets =
      std::conditional_t<Sections == Eigen::Dynamic, std::vector<detail::JointOffset<Scalar>>,
                         std::array<detail::JointOffset<Scalar>, (Sections > 0 ? Sections : 1)>>;

 public:

  // Throws std::invalid_argument when a section's parameters are invalid (naming section and field),
  // when the counts disagree, or when an offset is not a finite rigid transform.
  Arm(const SectionList& sections, const OffsetList& joint_offsets)
      : sections_(sections), offsets_(joint_offsets) {
    if (num_sections() < 1) throw std::invalid_argument("modalkin: an arm needs at least one section");
    if (static_cast<int>(offsets_.size()) != num_sections()) {
      throw std::invalid_argument("modalkin: " + std::to_string(offsets_.size()) + " joint offsets for " +
                                  std::to_string(num_sections()) + " sections");
    }
    for (int i = 0; i < num_sections(); ++i) {
      validate(sections_[i], i);
      const auto& T = offsets_[i].matrix();
      const bool rigid = T.allFinite() &&
                         (offsets_[i].linear().transpose() * offsets_[i].linear() - Matrix3<Scalar>::Identity())
                                 .cwiseAbs()
                                 .maxCoeff() < Scalar(1e-5) &&
                         offsets_[i].linear().determinant() > Scalar(0);
      if (!rigid) {
        throw std::invalid_argument("modalkin: joint offset " + std::to_string(i) +
                                    " is not a finite rigid transform");
      }
    }
    if constexpr (Sections == Eigen::Dynamic) prepared_.resize(offsets_.size());
    for (int i = 0; i < num_sections(); ++i) prepared_[i] = detail::JointOffset<Scalar>(offsets_[i]);
  }

  // All offsets the identity.
  explicit Arm(const SectionList& sections) : Arm(sections, identity_offsets(sections)) {}

  int num_sections() const noexcept { return static_cast<int>(sections_.size()); }
  int num_joints() const noexcept { return 3 * num_sections(); }
  const Section& section(int i) const { return sections_.at(static_cast<std::size_t>(i)); }
  const Transform& joint_offset(int i) const { return offsets_.at(static_cast<std::size_t>(i)); }
  const SectionList& sections() const noexcept { return sections_; }
  const OffsetList& joint_offsets() const noexcept { return offsets_; }

  Joints lower_limits() const { return limits(true); }
  Joints upper_limits() const { return limits(false); }
  Joints zero_joints() const { return Joints::Zero(num_joints()); }

  // True when q has the arm's size, is finite and within every actuator's limits.
  bool within_limits(const Joints& q) const noexcept {
    if (q.size() != num_joints() || !q.allFinite()) return false;
    for (int j = 0; j < num_joints(); ++j) {
      const Section& s = sections_[static_cast<std::size_t>(j / 3)];
      if (q[j] < s.l_min || q[j] > s.l_max) return false;
    }
    return true;
  }

  // q projected onto the actuator limits, in place (q must have the arm's size).
  void clamp_to_limits(Joints& q) const noexcept {
    for (int j = 0; j < num_joints(); ++j) {
      const Section& s = sections_[static_cast<std::size_t>(j / 3)];
      q[j] = q[j] < s.l_min ? s.l_min : (q[j] > s.l_max ? s.l_max : q[j]);
    }
  }

  // ---- hot path: noexcept, no allocation for a compile-time section count -------------------------
  // The models are evaluated for any finite q, inside the limits or not (the model is defined there;
  // realizability is the solvers' business). A singularity-free model that still produces a non-finite
  // result has overflowed (|q| many orders beyond any actuator): that is invalid_input too. The CP model
  // returns its NaN at the straight pose with Status::ok, as the paper describes it.

  MODALKIN_FLATTEN Status try_pose(const Joints& q, const Scalar& xi, Transform& out) const noexcept {
    return pose_impl(q, xi, out);
  }

  // J (6 x 3N) at xi in the base frame: linear velocity dPsi/dq on top, angular velocity
  // vee(skew(dTheta/dq Theta^T)) below (eq. 15-16); columns of sections beyond xi are zero.
  // Optionally the pose at xi too (it comes for free).
  MODALKIN_FLATTEN Status try_jacobian(const Joints& q, const Scalar& xi, Jacobian& J,
                                        Transform* pose = nullptr) const noexcept {
    return jacobian_impl(q, xi, J, pose);
  }

  // Frames at `count` points evenly spaced in xi over [0, N] (count >= 2), written to caller storage.
  MODALKIN_FLATTEN Status try_backbone(const Joints& q, Transform* frames, int count) const noexcept {
    return backbone_impl(q, frames, count);
  }

  // ---- convenience: throwing wrappers for set-up code and tools ----------------------------------
  Transform pose(const Joints& q, const Scalar& xi) const {
    Transform T;
    require(try_pose(q, xi, T), "pose");
    return T;
  }
  Transform tip_pose(const Joints& q) const { return pose(q, Scalar(num_sections())); }
  Jacobian jacobian(const Joints& q, const Scalar& xi) const {
    Jacobian J(6, num_joints());
    require(try_jacobian(q, xi, J), "jacobian");
    return J;
  }
  Frames backbone(const Joints& q, int count) const {
    Frames frames(static_cast<std::size_t>(count < 2 ? 2 : count));
    require(try_backbone(q, frames.data(), count), "backbone");
    return frames;
  }

  // The same arm in another scalar type (float, an autodiff scalar).
  template <class Other>
  Arm<Other, Sections, Model> cast() const {
    typename Arm<Other, Sections, Model>::SectionList s{};
    typename Arm<Other, Sections, Model>::OffsetList o{};
    if constexpr (Sections == Eigen::Dynamic) {
      s.resize(sections_.size());
      o.resize(offsets_.size());
    }
    for (std::size_t i = 0; i < sections_.size(); ++i) {
      s[i] = sections_[i].template cast<Other>();
      o[i] = offsets_[i].template cast<Other>();
    }
    return Arm<Other, Sections, Model>(s, o);
  }

 private:
  Status pose_impl(const Joints& q, const Scalar& xi, Transform& out) const noexcept {
    XiLocation<Scalar> at;
    if (!valid(q) || !locate_xi(xi, num_sections(), at)) return Status::invalid_input;
    Matrix3<Scalar> Theta = Matrix3<Scalar>::Identity();
    Vector3<Scalar> Psi = Vector3<Scalar>::Zero();
    ElementVector<Scalar> e;
    for (int k = 0; k <= at.section; ++k) {
      const Scalar local = k < at.section ? Scalar(1) : at.local;
      Model::evaluate(sections_[k], joints_of(q, k), local, e);
      Psi += Theta * translation_from_elements(e);  // eq. (13)
      Theta = Theta * rotation_from_elements(e);     // eq. (11)
      if (local == Scalar(1)) apply_offset(k, Theta, Psi);
    }
    if (!finite_result(Theta, Psi)) return Status::invalid_input;
    out.linear() = Theta;
    out.translation() = Psi;
    out.makeAffine();
    return Status::ok;
  }

  // Recursive, reusing the section functions and their partials (section 4.5). Eq. (18) and (21)
  // simplify with R_i R_i^T = I, which the exact model satisfies but a truncated MSF only to its
  // truncation error, so the recursion is kept in the form before that step (eq. 20 and
  // Theta_i,q = Theta_(i-1),q R_i): J is the exact derivative of whichever model the arm uses.
  Status jacobian_impl(const Joints& q, const Scalar& xi, Jacobian& J, Transform* pose) const noexcept {
    XiLocation<Scalar> at;
    if (!valid(q) || !locate_xi(xi, num_sections(), at)) return Status::invalid_input;
    if constexpr (kJoints == Eigen::Dynamic) {
      if (J.cols() != num_joints()) J.resize(6, num_joints());  // allocates, for a runtime count only
    }
    J.setZero();
    RotationPartials dTheta{};
    if constexpr (kJoints == Eigen::Dynamic) dTheta.resize(static_cast<std::size_t>(num_joints()));
    Matrix3<Scalar> Theta = Matrix3<Scalar>::Identity();
    Vector3<Scalar> Psi = Vector3<Scalar>::Zero();
    ElementVector<Scalar> e;
    ElementPartials<Scalar> de;
    for (int k = 0; k <= at.section; ++k) {
      const Scalar local = k < at.section ? Scalar(1) : at.local;
      Model::evaluate(sections_[k], joints_of(q, k), local, e, &de);
      const detail::JointOffset<Scalar>& offset = prepared_[k];
      const bool offset_here = local == Scalar(1) && !offset.is_identity();
      // Section transform with its joint offset folded in: M = R R_J, p' = p + R t_J.
      Matrix3<Scalar> M = rotation_from_elements(e);
      Vector3<Scalar> p = translation_from_elements(e);
      if (offset_here) {
        if (offset.has_translation()) p += M * offset.translation();
        offset.right_multiply(M);
      }
      for (int j = 0; j < 3 * k; ++j) {  // earlier actuators: carried through this section
        J.template block<3, 1>(0, j) += dTheta[j] * p;
        dTheta[j] = dTheta[j] * M;
      }
      for (int m = 0; m < 3; ++m) {  // this section's actuators
        const int j = 3 * k + m;
        Matrix3<Scalar> dR = rotation_from_elements(de.col(m));
        Vector3<Scalar> dp = translation_from_elements(de.col(m));
        if (offset_here) {
          if (offset.has_translation()) dp += dR * offset.translation();
          offset.right_multiply(dR);
        }
        dTheta[j] = Theta * dR;
        J.template block<3, 1>(0, j) = Theta * dp;
      }
      Psi += Theta * p;  // eq. (13)
      Theta = Theta * M;  // eq. (11)
    }
    for (int j = 0; j < 3 * (at.section + 1); ++j) {  // (dTheta Theta^T)^vee, skew part, entry by entry
      const Matrix3<Scalar>& D = dTheta[j];
      J(3, j) = (D.row(2).dot(Theta.row(1)) - D.row(1).dot(Theta.row(2))) / Scalar(2);
      J(4, j) = (D.row(0).dot(Theta.row(2)) - D.row(2).dot(Theta.row(0))) / Scalar(2);
      J(5, j) = (D.row(1).dot(Theta.row(0)) - D.row(0).dot(Theta.row(1))) / Scalar(2);
    }
    if (!finite_result(Theta, Psi) || (Model::singularity_free && !J.allFinite())) {
      J.setZero();
      return Status::invalid_input;
    }
    if (pose != nullptr) {
      pose->linear() = Theta;
      pose->translation() = Psi;
      pose->makeAffine();
    }
    return Status::ok;
  }

  Status backbone_impl(const Joints& q, Transform* frames, int count) const noexcept {
    if (!valid(q) || frames == nullptr || count < 2) return Status::invalid_input;
    Matrix3<Scalar> Theta = Matrix3<Scalar>::Identity();
    Vector3<Scalar> Psi = Vector3<Scalar>::Zero();
    ElementVector<Scalar> e;
    int whole = 0;  // sections folded into (Theta, Psi) so far
    for (int m = 0; m < count; ++m) {
      const Scalar xi = Scalar(num_sections()) * Scalar(m) / Scalar(count - 1);
      XiLocation<Scalar> at{0, Scalar(0)};
      locate_xi(xi, num_sections(), at);  // always in range here
      for (; whole < at.section; ++whole) {
        Model::evaluate(sections_[whole], joints_of(q, whole), Scalar(1), e);
        Psi += Theta * translation_from_elements(e);
        Theta = Theta * rotation_from_elements(e);
        apply_offset(whole, Theta, Psi);
      }
      Model::evaluate(sections_[at.section], joints_of(q, at.section), at.local, e);
      Matrix3<Scalar> R = Theta * rotation_from_elements(e);
      Vector3<Scalar> p = Psi + Theta * translation_from_elements(e);
      if (at.local == Scalar(1)) apply_offset(at.section, R, p);
      if (!finite_result(R, p)) return Status::invalid_input;  // frames before m are written
      frames[m].linear() = R;
      frames[m].translation() = p;
      frames[m].makeAffine();
    }
    return Status::ok;
  }

  static OffsetList identity_offsets(const SectionList& sections) {
    OffsetList o{};
    if constexpr (Sections == Eigen::Dynamic) o.resize(sections.size());
    for (auto& T : o) T.setIdentity();
    return o;
  }

  bool valid(const Joints& q) const noexcept { return q.size() == num_joints() && q.allFinite(); }

  static bool finite_result(const Matrix3<Scalar>& R, const Vector3<Scalar>& p) noexcept {
    return !Model::singularity_free || (R.allFinite() && p.allFinite());
  }

  static Vector3<Scalar> joints_of(const Joints& q, int k) noexcept {
    return q.template segment<3>(3 * k);
  }

  void apply_offset(int k, Matrix3<Scalar>& Theta, Vector3<Scalar>& Psi) const noexcept {
    prepared_[k].apply(Theta, Psi);
  }

  Joints limits(bool lower) const {
    Joints q(num_joints());
    for (int j = 0; j < num_joints(); ++j) {
      const Section& s = sections_[static_cast<std::size_t>(j / 3)];
      q[j] = lower ? s.l_min : s.l_max;
    }
    return q;
  }

  void require(Status s, const char* what) const {
    if (s == Status::ok) return;
    throw std::invalid_argument(std::string("modalkin: Arm::") + what +
                                ": q must be finite with 3 entries per section and xi in [0, " +
                                std::to_string(num_sections()) + "]");
  }

  SectionList sections_;
  OffsetList offsets_;
  PreparedOffsets prepared_{};  // the offsets in the form the hot path multiplies by
};

}  // namespace modalkin
