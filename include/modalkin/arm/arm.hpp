#pragma once
// A multisection continuum arm as data (section 4): N sections of one kind and one model, each
// followed by a constant joint offset T_k^J (eq. 9), on an optional base mount T_B, so that the pose
// at xi in [0, N] is  T(xi) = T_B * prod_k T_k(q_k, xi_k) T_k^J.
//
// The arm validates and holds its parameters and what the hot path multiplies by; the algorithms are
// free functions over any arm (kinematics/, ik/, batch/), Pinocchio's model/algorithm split. What an
// arm offers them, the arm contract, is written in arm/arm_traits.hpp.
//
// The kind (kinds/kind.hpp; the paper's extensors by default) says what a section's joint variables
// are and maps them to a configuration; the model (models/model.hpp) turns a configuration into the
// section transform. Sections is the section count at compile time (fixed-size Eigen types, nothing
// on the heap) or Eigen::Dynamic for a count chosen at start-up (kinematics/workspace.hpp).

#include <array>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <Eigen/StdVector>

#include "modalkin/arm/detail/configuration_map.hpp"
#include "modalkin/arm/detail/joint_offset.hpp"
#include "modalkin/core/section_elements.hpp"
#include "modalkin/kinds/extensors.hpp"
#include "modalkin/kinds/kind.hpp"
#include "modalkin/models/model.hpp"

namespace modalkin {

template <class Scalar_, int Sections, class Model_, class Kind_ = Extensors>
class Arm {
  static_assert(Sections == Eigen::Dynamic || Sections >= 1, "Arm: at least one section");
  static_assert(IsModel<Model_>, "Arm: the model does not meet the model contract (models/model.hpp)");
  static_assert(IsKind<Kind_>, "Arm: the kind does not meet the section-kind contract (kinds/kind.hpp)");

 public:
  using Scalar = Scalar_;
  using Model = Model_;
  using Kind = Kind_;
  static constexpr int kSections = Sections;
  static constexpr int kDof = Kind::kDof;               // joint variables per section
  static constexpr bool kBoxLimits = Kind::kBoxLimits;  // the feasible set is the box of limits
  static constexpr int kJoints = Sections == Eigen::Dynamic ? Eigen::Dynamic : kDof * Sections;

  using Section = typename Kind::template Parameters<Scalar>;
  using ConfigurationMap = detail::ConfigurationMapOf_t<Kind, Scalar>;  // Section with its constants computed
  using SectionJoints = Eigen::Matrix<Scalar, kDof, 1>;
  using Transform = Eigen::Transform<Scalar, 3, Eigen::Isometry>;
  using Joints = Eigen::Matrix<Scalar, kJoints, 1>;
  using Jacobian = Eigen::Matrix<Scalar, 6, kJoints>;          // linear velocity on top, angular below
  using PositionJacobian = Eigen::Matrix<Scalar, 3, kJoints>;  // the linear velocity rows alone
  // d/dq_j of the pose, column j: vec(dR/dq_j) column-major in rows 0-8, dp/dq_j in rows 9-11.
  using PoseDerivatives = Eigen::Matrix<Scalar, 12, kJoints>;
  using Frames = std::vector<Transform, Eigen::aligned_allocator<Transform>>;
  template <class T>  // one T per section: an array, or a vector for a runtime count
  using PerSection = std::conditional_t<Sections == Eigen::Dynamic, std::vector<T, Eigen::aligned_allocator<T>>,
                                        std::array<T, (Sections > 0 ? Sections : 1)>>;
  template <class T>  // one T per joint
  using PerJoint = std::conditional_t<kJoints == Eigen::Dynamic, std::vector<T, Eigen::aligned_allocator<T>>,
                                      std::array<T, (kJoints > 0 ? kJoints : 1)>>;
  using SectionList = std::conditional_t<Sections == Eigen::Dynamic, std::vector<Section>,
                                         std::array<Section, (Sections > 0 ? Sections : 1)>>;
  using OffsetList =
      std::conditional_t<Sections == Eigen::Dynamic, Frames, std::array<Transform, (Sections > 0 ? Sections : 1)>>;

  // Throws std::invalid_argument when a section's parameters are invalid (naming the section, from 1,
  // the field and its value), when the counts disagree, or when an offset or the base mount is not a
  // finite rigid transform. joint_offsets[k] follows section k (so the last one is a tool offset); the
  // base mount places the arm's base in the world.
  Arm(const SectionList& sections, const OffsetList& joint_offsets, const Transform& base = Transform::Identity())
      : sections_(sections), offsets_(joint_offsets), maps_(make_maps(sections)), base_(base) {
    if (num_sections() < 1) throw std::invalid_argument("modalkin: an arm needs at least one section");
    if (static_cast<int>(offsets_.size()) != num_sections()) {
      throw std::invalid_argument("modalkin: " + std::to_string(offsets_.size()) + " joint offsets for " +
                                  std::to_string(num_sections()) + " sections (one per section, after it)");
    }
    for (int i = 0; i < num_sections(); ++i) {
      Kind::validate(sections_[i], i);
      require_rigid(offsets_[i], "joint offset of section " + std::to_string(i + 1));
    }
    require_rigid(base_, "base mount");
    if constexpr (Sections == Eigen::Dynamic) prepared_.resize(offsets_.size());
    for (int i = 0; i < num_sections(); ++i) prepared_[i] = detail::JointOffset<Scalar>(offsets_[i]);
    // An autodiff base (calibration/) equal to the identity in value still carries derivatives.
    has_base_ = !std::is_arithmetic_v<Scalar> || !(base_.matrix() == Transform::Identity().matrix());
  }

  // All offsets the identity.
  explicit Arm(const SectionList& sections) : Arm(sections, identity_offsets(sections)) {}

  int num_sections() const noexcept { return static_cast<int>(sections_.size()); }
  int num_joints() const noexcept { return kDof * num_sections(); }
  const Section& section(int i) const { return sections_.at(static_cast<std::size_t>(i)); }
  const Transform& joint_offset(int i) const { return offsets_.at(static_cast<std::size_t>(i)); }
  const SectionList& sections() const noexcept { return sections_; }
  const OffsetList& joint_offsets() const noexcept { return offsets_; }
  const Transform& base() const noexcept { return base_; }
  bool has_base() const noexcept { return has_base_; }  // a base mount other than the identity

  Joints zero_joints() const { return Joints::Zero(num_joints()); }

  // What the hot path multiplies by: section k's joints-to-configuration map (its constants computed
  // once) and its joint offset in prepared form.
  const ConfigurationMap& configuration_map(int k) const noexcept { return maps_[k]; }
  const detail::JointOffset<Scalar>& prepared_offset(int k) const noexcept { return prepared_[k]; }

  // The same arm in another scalar type (float, an autodiff scalar).
  template <class Other>
  Arm<Other, Sections, Model, Kind> cast() const {
    typename Arm<Other, Sections, Model, Kind>::SectionList s{};
    typename Arm<Other, Sections, Model, Kind>::OffsetList o{};
    if constexpr (Sections == Eigen::Dynamic) {
      s.resize(sections_.size());
      o.resize(offsets_.size());
    }
    for (std::size_t i = 0; i < sections_.size(); ++i) {
      s[i] = sections_[i].template cast<Other>();
      o[i] = offsets_[i].template cast<Other>();
    }
    return Arm<Other, Sections, Model, Kind>(s, o, base_.template cast<Other>());
  }

 private:
  static PerSection<ConfigurationMap> make_maps(const SectionList& sections) {
    if constexpr (Sections == Eigen::Dynamic) {
      return PerSection<ConfigurationMap>(sections.begin(), sections.end());
    } else {
      return make_fixed_maps(sections, std::make_index_sequence<static_cast<std::size_t>(Sections)>{});
    }
  }
  template <std::size_t... I>
  static PerSection<ConfigurationMap> make_fixed_maps(const SectionList& sections, std::index_sequence<I...>) {
    return {ConfigurationMap(sections[I])...};
  }

  static OffsetList identity_offsets(const SectionList& sections) {
    OffsetList o{};
    if constexpr (Sections == Eigen::Dynamic) o.resize(sections.size());
    for (auto& T : o) T.setIdentity();
    return o;
  }

  static void require_rigid(const Transform& T, const std::string& what) {
    const Matrix3<Scalar> R = T.linear();
    const Scalar defect = T.matrix().allFinite()
        ? Scalar((R.transpose() * R - Matrix3<Scalar>::Identity()).cwiseAbs().maxCoeff())
        : Scalar(INFINITY);
    const bool bottom_row_ok = T.matrix().row(3).isApprox(Eigen::Matrix<Scalar, 1, 4>(0, 0, 0, 1));
    if (defect < Scalar(1e-5) && R.determinant() > Scalar(0) && bottom_row_ok) return;
    std::ostringstream m;
    m << "modalkin: " << what << " is not a finite rigid transform (max |R^T R - I| = " << defect
      << ", det R = " << R.determinant() << ")";
    throw std::invalid_argument(m.str());
  }

  SectionList sections_;
  OffsetList offsets_;
  PerSection<detail::JointOffset<Scalar>> prepared_{};  // the offsets in the form the hot path multiplies by
  PerSection<ConfigurationMap> maps_;                   // each section's joints-to-configuration map
  Transform base_ = Transform::Identity();
  bool has_base_ = false;  // the hot path skips the base mount otherwise
};

}  // namespace modalkin
