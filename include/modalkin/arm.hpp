#pragma once
// A multisection continuum arm (section 4): N sections of one kind and one model, each followed by a
// constant joint offset T_k^J (eq. 9), optionally on a base mount T_B, with the pose, its derivatives
// and the Jacobian at any xi in [0, N] along the arm:  T(xi) = T_B * prod_k T_k(q_k, xi_k) T_k^J.
//
// The kind (kinds/*.hpp; the paper's extensors by default) says what a section's joint variables q_k
// are, maps them to the section's configuration (b, s) and gives their feasible set; the model
// (models/*.hpp) turns a configuration into the section transform. Every algorithm here and in ik/
// reads the kind only through that interface.
//
// Frames: every result is in the base frame {B} (the world, when the arm has a base mount). At an
// integer xi = k, `JointFrame` chooses section k's tip before or after its joint offset (xi.hpp).
//
// Sections is the section count at compile time (fixed-size Eigen types, no heap allocation in any
// noexcept function) or Eigen::Dynamic for a count chosen at start-up.

#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <Eigen/StdVector>

#include "modalkin/configuration.hpp"
#include "modalkin/detail/configuration_map.hpp"
#include "modalkin/detail/frame_product.hpp"
#include "modalkin/detail/inline.hpp"
#include "modalkin/detail/joint_offset.hpp"
#include "modalkin/kinds/extensors.hpp"
#include "modalkin/section_elements.hpp"
#include "modalkin/section_parameters.hpp"
#include "modalkin/status.hpp"
#include "modalkin/xi.hpp"

namespace modalkin {

template <class Scalar_, int Sections, class Model_, class Kind_ = Extensors>
class Arm {
  static_assert(Sections == Eigen::Dynamic || Sections >= 1, "Arm: at least one section");

 public:
  using Scalar = Scalar_;
  using Model = Model_;
  using Kind = Kind_;
  static constexpr int kSections = Sections;
  static constexpr int kDof = Kind::kDof;  // joint variables per section
  static constexpr bool kBoxLimits = Kind::kBoxLimits;  // the feasible set is the box of limits
  static constexpr int kJoints = Sections == Eigen::Dynamic ? Eigen::Dynamic : kDof * Sections;

  using Section = typename Kind::template Parameters<Scalar>;
  using ConfigurationMap = detail::ConfigurationMapOf_t<Kind, Scalar>;  // Section with its constants computed
  using SectionJoints = Eigen::Matrix<Scalar, kDof, 1>;
  using Transform = Eigen::Transform<Scalar, 3, Eigen::Isometry>;
  using Joints = Eigen::Matrix<Scalar, kJoints, 1>;
  using Jacobian = Eigen::Matrix<Scalar, 6, kJoints>;  // linear velocity on top, angular below
  using PositionJacobian = Eigen::Matrix<Scalar, 3, kJoints>;  // the linear velocity rows alone
  // d/dq_j of the pose, column j: vec(dR/dq_j) column-major in rows 0-8, dp/dq_j in rows 9-11.
  using PoseDerivatives = Eigen::Matrix<Scalar, 12, kJoints>;
  using Frames = std::vector<Transform, Eigen::aligned_allocator<Transform>>;
  using SectionList = std::conditional_t<Sections == Eigen::Dynamic, std::vector<Section>,
                                         std::array<Section, (Sections > 0 ? Sections : 1)>>;
  using OffsetList = std::conditional_t<Sections == Eigen::Dynamic, Frames,
                                        std::array<Transform, (Sections > 0 ? Sections : 1)>>;

 private:
  using Frame = detail::Frame<Scalar>;
  template <class T>
  using PerSection = std::conditional_t<Sections == Eigen::Dynamic, std::vector<T, Eigen::aligned_allocator<T>>,
                                        std::array<T, (Sections > 0 ? Sections : 1)>>;
  template <class T>
  using PerJoint = std::conditional_t<kJoints == Eigen::Dynamic, std::vector<T, Eigen::aligned_allocator<T>>,
                                      std::array<T, (kJoints > 0 ? kJoints : 1)>>;
  using ConfigurationMaps = PerSection<ConfigurationMap>;
  using PreparedOffsets = PerSection<detail::JointOffset<Scalar>>;

 public:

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
    has_base_ = !(base_.matrix() == Transform::Identity().matrix());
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

  Joints zero_joints() const { return Joints::Zero(num_joints()); }

  // What the hot path multiplies by, for algorithms outside the class (batch.hpp): section k's
  // joints-to-configuration map and its prepared joint offset, and whether there is a base mount.
  const ConfigurationMap& configuration_map(int k) const noexcept { return maps_[k]; }
  const detail::JointOffset<Scalar>& prepared_offset(int k) const noexcept { return prepared_[k]; }
  bool has_base() const noexcept { return has_base_; }

  // ---- the feasible set: each section's, by its kind (a box of actuator limits, a disk of bending) --
  // lower_limits() and upper_limits() bound it by a box (the set itself when it is one).
  Joints lower_limits() const { return limits(true); }
  Joints upper_limits() const { return limits(false); }
  // Section k's box, without allocating.
  void section_bounds(int k, SectionJoints& lower, SectionJoints& upper) const noexcept {
    Kind::bounds(sections_[k], lower, upper);
  }

  // True when q has the arm's size, is finite and within every section's feasible set.
  bool within_limits(const Joints& q) const noexcept {
    if (q.size() != num_joints() || !q.allFinite()) return false;
    for (int k = 0; k < num_sections(); ++k) {
      if (!Kind::feasible(sections_[k], joints_of(q, k))) return false;
    }
    return true;
  }

  // q moved to the nearest feasible point of each section, in place (q must have the arm's size).
  void project_to_limits(Joints& q) const noexcept {
    for (int k = 0; k < num_sections(); ++k) {
      SectionJoints qk = joints_of(q, k);
      Kind::project(sections_[k], qk);
      q.template segment<kDof>(kDof * k) = qk;
    }
  }
  // The same: for a box of actuator limits, projecting is clamping.
  void clamp_to_limits(Joints& q) const noexcept { project_to_limits(q); }

  // The size of a solver step dq in metres, max_j |dq_j| * (joint j's metres per unit, kinds/*.hpp):
  // what options.max_step limits.
  Scalar step_size(const Joints& dq) const noexcept {
    using std::abs;
    Scalar largest(0);
    for (int j = 0; j < num_joints(); ++j) {
      const Scalar size = abs(dq[j]) * Kind::step_length(sections_[j / kDof], j % kDof);
      if (size > largest) largest = size;
    }
    return largest;
  }

  // g <- (d project / dq at x)^T g: the gradient of f(project(x)) from the gradient of f at project(x).
  template <class Gradient>
  void pull_back_through_projection(const Joints& x, Gradient& g) const noexcept {
    for (int k = 0; k < num_sections(); ++k) {
      SectionJoints xk = joints_of(x, k);
      Eigen::Matrix<Scalar, kDof, kDof> D;
      Kind::project(sections_[k], xk, &D);
      const SectionJoints gk = D.transpose().lazyProduct(g.template segment<kDof>(kDof * k));
      g.template segment<kDof>(kDof * k) = gk;
    }
  }

  // The active set of a solver at a feasible q moving along `descent`: each section's columns of M
  // (rows x joints, a Jacobian) are multiplied by the projector onto the directions its kind leaves
  // free (an actuator held on its bound, the tangent of the bending disk).
  template <class Matrix>
  void hold_at_limits(const Joints& q, const Joints& descent, Matrix& M) const noexcept {
    for (int k = 0; k < num_sections(); ++k) {
      const Eigen::Matrix<Scalar, kDof, kDof> P =
          Kind::free_directions(sections_[k], joints_of(q, k), SectionJoints(joints_of(descent, k)));
      if (P.isIdentity(Scalar(0))) continue;
      auto block = M.template middleCols<kDof>(kDof * k);
      const Eigen::Matrix<Scalar, Matrix::RowsAtCompileTime, kDof> held = block.lazyProduct(P);
      block = held;
    }
  }

  // ---- hot path: noexcept, no allocation for a compile-time section count -------------------------
  // The models are evaluated for any finite q, inside the limits or not (the model is defined there;
  // realizability is the solvers' business). A singularity-free model that still produces a non-finite
  // result has overflowed (|q| many orders beyond any actuator): that is invalid_input too. The CP model
  // returns its NaN at the straight pose with Status::ok, as the paper describes it.

  Status try_pose(const Joints& q, const Scalar& xi, Transform& out,
                  JointFrame frame = JointFrame::after_offset) const noexcept {
    if constexpr (kFlattened) {
      return flattened_pose(q, xi, frame, out);
    } else {
      return pose_impl(q, xi, frame, out);
    }
  }

  // J (6 x joints) at xi in the base frame: linear velocity dPsi/dq on top, angular velocity
  // vee(skew(dTheta/dq Theta^T)) below (eq. 15-16); columns of sections beyond xi are zero.
  // Optionally the pose at xi too (it comes for free).
  Status try_jacobian(const Joints& q, const Scalar& xi, Jacobian& J, Transform* pose = nullptr,
                      JointFrame frame = JointFrame::after_offset) const noexcept {
    if constexpr (kFlattened) {
      return flattened_jacobian(q, xi, J, pose, frame);
    } else {
      return jacobian_impl(q, xi, J, pose, frame);
    }
  }

  // dPsi/dq (3 x joints) at xi, the Jacobian's top rows, and optionally the pose: what position IK
  // needs. One pass out and one back, dPsi/dq_j = Theta_(k-1) (dR_k s_k + dp_k) with s_k the tip seen
  // from section k's end, carries no rotation derivative through the later sections: a fraction of
  // try_jacobian's work (equal to its top rows up to rounding, tested).
  Status try_position_jacobian(const Joints& q, const Scalar& xi, PositionJacobian& Jp, Transform* pose = nullptr,
                               JointFrame frame = JointFrame::after_offset) const noexcept {
    if constexpr (kFlattened) {
      return flattened_position_jacobian(q, xi, Jp, pose, frame);
    } else {
      return position_jacobian_impl(q, xi, Jp, pose, frame);
    }
  }

  // The exact derivatives of the pose at xi, dR/dq_j and dp/dq_j (PoseDerivatives), and optionally the
  // pose. For an orthonormal model (exact, ModalFull) dR/dq_j = [w_j]x R with w_j the Jacobian's angular
  // column; a truncated MSF's R is orthonormal only to its truncation error, and gradients that must be
  // exact (the pose solver's objective) use these instead.
  Status try_pose_derivatives(const Joints& q, const Scalar& xi, PoseDerivatives& D, Transform* pose = nullptr,
                              JointFrame frame = JointFrame::after_offset) const noexcept {
    if constexpr (kFlattened) {
      return flattened_pose_derivatives(q, xi, D, pose, frame);
    } else {
      return pose_derivatives_impl(q, xi, D, pose, frame);
    }
  }

  // Frames at `count` points evenly spaced in xi over [0, N] (count >= 2), written to caller storage;
  // at integer xi, after the joint offset.
  Status try_backbone(const Joints& q, Transform* frames, int count) const noexcept {
    if constexpr (kFlattened) {
      return flattened_backbone(q, frames, count);
    } else {
      return backbone_impl(q, frames, count);
    }
  }

  // ---- convenience: throwing wrappers for set-up code and tools ----------------------------------
  // Their std::invalid_argument names the argument at fault and its value.
  Transform pose(const Joints& q, const Scalar& xi, JointFrame frame = JointFrame::after_offset) const {
    Transform T;
    require(try_pose(q, xi, T, frame), "pose", q, xi);
    return T;
  }
  Transform tip_pose(const Joints& q, JointFrame frame = JointFrame::after_offset) const {
    return pose(q, Scalar(num_sections()), frame);
  }
  Jacobian jacobian(const Joints& q, const Scalar& xi, JointFrame frame = JointFrame::after_offset) const {
    Jacobian J(6, num_joints());
    require(try_jacobian(q, xi, J, nullptr, frame), "jacobian", q, xi);
    return J;
  }
  PoseDerivatives pose_derivatives(const Joints& q, const Scalar& xi,
                                   JointFrame frame = JointFrame::after_offset) const {
    PoseDerivatives D(12, num_joints());
    require(try_pose_derivatives(q, xi, D, nullptr, frame), "pose_derivatives", q, xi);
    return D;
  }
  Frames backbone(const Joints& q, int count) const {
    if (count < 2) {
      throw std::invalid_argument("modalkin: Arm::backbone: count = " + std::to_string(count) +
                                  ": at least 2 points (base and tip)");
    }
    Frames frames(static_cast<std::size_t>(count));
    require(try_backbone(q, frames.data(), count), "backbone", q, Scalar(0));
    return frames;
  }

  // Why q and xi are not accepted by try_pose and the others ("" when they are): the argument at
  // fault and its value. Off the hot path: it builds a string.
  std::string diagnose(const Joints& q, const Scalar& xi) const {
    std::ostringstream m;
    if (q.size() != num_joints()) {
      m << "q has " << q.size() << " entries; this arm needs " << num_joints() << " (" << kDof << " per section, "
        << num_sections() << " sections)";
    } else if (!q.allFinite()) {
      int j = 0;
      while (detail::is_finite(q[j])) ++j;
      m << "q[" << j << "] (section " << j / kDof + 1 << ", " << Kind::joint_name(j % kDof) << ") = " << q[j]
        << ": q must be finite";
    } else if (!detail::is_finite(xi)) {
      m << "xi = " << xi << ": xi must be finite";
    } else if (!(xi >= Scalar(0) && xi <= Scalar(num_sections()))) {
      m << "xi = " << xi << " is outside [0, " << num_sections() << "]";
    }
    return m.str();
  }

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
  // The hot path is flattened (detail/inline.hpp) for floating-point scalars only: for an autodiff
  // scalar, inlining whole arms is compile time for no gain (test_jacobian compiled in 119 s with it).
  static constexpr bool kFlattened = std::is_floating_point_v<Scalar>;
  MODALKIN_FLATTEN Status flattened_pose(const Joints& q, const Scalar& xi, JointFrame frame, Transform& out) const noexcept {
    return pose_impl(q, xi, frame, out);
  }
  MODALKIN_FLATTEN Status flattened_jacobian(const Joints& q, const Scalar& xi, Jacobian& J, Transform* pose,
                                             JointFrame frame) const noexcept {
    return jacobian_impl(q, xi, J, pose, frame);
  }
  MODALKIN_FLATTEN Status flattened_position_jacobian(const Joints& q, const Scalar& xi, PositionJacobian& Jp,
                                                      Transform* pose, JointFrame frame) const noexcept {
    return position_jacobian_impl(q, xi, Jp, pose, frame);
  }
  MODALKIN_FLATTEN Status flattened_pose_derivatives(const Joints& q, const Scalar& xi, PoseDerivatives& D,
                                                     Transform* pose, JointFrame frame) const noexcept {
    return pose_derivatives_impl(q, xi, D, pose, frame);
  }
  MODALKIN_FLATTEN Status flattened_backbone(const Joints& q, Transform* frames, int count) const noexcept {
    return backbone_impl(q, frames, count);
  }

  Status jacobian_impl(const Joints& q, const Scalar& xi, Jacobian& J, Transform* pose, JointFrame frame) const noexcept {
    return differentiate<0>(q, xi, frame, J, pose, [&J](int j, const Frame& D, const Frame& Theta) {
      // (dTheta Theta^T)^vee, skew part, entry by entry: (D Theta^T)(a, b) = sum_c D(a, c) Theta(b, c)
      const auto product = [&](int a, int b) { return D(a, 0) * Theta(b, 0) + D(a, 1) * Theta(b, 1) + D(a, 2) * Theta(b, 2); };
      J(3, j) = (product(2, 1) - product(1, 2)) / Scalar(2);
      J(4, j) = (product(0, 2) - product(2, 0)) / Scalar(2);
      J(5, j) = (product(1, 0) - product(0, 1)) / Scalar(2);
    });
  }

  Status pose_derivatives_impl(const Joints& q, const Scalar& xi, PoseDerivatives& D, Transform* pose,
                               JointFrame frame) const noexcept {
    return differentiate<9>(q, xi, frame, D, pose, [&D](int j, const Frame& dT, const Frame&) {
      for (int c = 0; c < 3; ++c) D.template block<3, 1>(3 * c, j) = dT.template block<3, 1>(0, c);
    });
  }

  Status pose_impl(const Joints& q, const Scalar& xi, JointFrame frame, Transform& out) const noexcept {
    XiLocation<Scalar> at;
    if (!valid(q) || !locate_xi(xi, num_sections(), at)) return Status::invalid_input;
    // Every section first, then their product: the sections are independent, and evaluating them in
    // one pass lets the CPU overlap their polynomial chains instead of waiting on each product.
    // (A runtime section count interleaves them: it must not allocate the elements.)
    Frame T = Frame::Identity();
    if constexpr (Sections == Eigen::Dynamic) {
      ElementVector<Scalar> e;
      for (int k = 0; k <= at.section; ++k) {
        Model::evaluate(configuration_of(q, k), k < at.section ? Scalar(1) : at.local, e);
        detail::right_multiply(T, section_transform(k, e, offset_applies(k, at, frame)));
      }
    } else {
      std::array<ElementVector<Scalar>, Sections> e;
      for (int k = 0; k < at.section; ++k) Model::evaluate(configuration_of(q, k), Scalar(1), e[k]);
      Model::evaluate(configuration_of(q, at.section), at.local, e[at.section]);
      for (int k = 0; k <= at.section; ++k) {
        detail::right_multiply(T, section_transform(k, e[k], offset_applies(k, at, frame)));  // eq. (11), (13)
      }
    }
    apply_base(T);
    if (!finite_result(T)) return Status::invalid_input;
    out.matrix() = T;
    return Status::ok;
  }

  // Recursive, reusing the section functions and their partials (section 4.5). Eq. (18) and (21)
  // simplify with R_i R_i^T = I, which the exact model satisfies but a truncated MSF only to its
  // truncation error, so the recursion is kept in the form before that step (eq. 20 and
  // Theta_i,q = Theta_(i-1),q R_i): the derivatives are exact for whichever model the arm uses.
  // Out holds dPsi/dq_j in rows LinearRow..LinearRow+2; finish(j, dT/dq_j, T) fills the rest of
  // column j (the Jacobian's angular velocity, or vec(dTheta_j)).
  template <int LinearRow, class Out, class FinishColumn>
  Status differentiate(const Joints& q, const Scalar& xi, JointFrame frame, Out& out, Transform* pose,
                       FinishColumn&& finish) const noexcept {
    XiLocation<Scalar> at;
    if (!valid(q) || !locate_xi(xi, num_sections(), at)) return Status::invalid_input;
    if constexpr (kJoints == Eigen::Dynamic) {
      if (out.cols() != num_joints()) out.resize(Out::RowsAtCompileTime, num_joints());  // a runtime count only
    }
    out.setZero();
    PerJoint<Frame> dT{};  // dT/dq_j for the joints so far, [dTheta dPsi; 0 0]
    if constexpr (kJoints == Eigen::Dynamic) dT.resize(static_cast<std::size_t>(num_joints()));
    Frame T = Frame::Identity();
    ElementVector<Scalar> e;
    ElementPartials<Scalar, kDof> de;
    for (int k = 0; k <= at.section; ++k) {
      const SectionJoints qk = joints_of(q, k);
      Model::evaluate(Kind::configuration(maps_[k], qk), k < at.section ? Scalar(1) : at.local, e,
                      Kind::configuration_jacobian(maps_[k], qk), de);
      const bool offset_here = offset_applies(k, at, frame);
      const detail::LocalTransform<Scalar> L = section_transform(k, e, offset_here);
      for (int j = 0; j < kDof * k; ++j) detail::right_multiply(dT[j], L);  // earlier joints: carried through
      for (int m = 0; m < kDof; ++m) {  // this section's joints: d(T L)/dq = T dL
        detail::times_derivative(T, section_transform(k, de.col(m), offset_here), dT[kDof * k + m]);
      }
      detail::right_multiply(T, L);  // eq. (11), (13)
    }
    const int active = kDof * (at.section + 1);
    if (has_base_) {  // everything into the world frame: d(T_B T)/dq = T_B dT/dq
      for (int j = 0; j < active; ++j) dT[j] = (base_.matrix() * dT[j]).eval();
      apply_base(T);
    }
    for (int j = 0; j < active; ++j) {
      out.template block<3, 1>(LinearRow, j) = dT[j].template block<3, 1>(0, 3);
      finish(j, dT[j], T);
    }
    if (!finite_result(T) || (Model::singularity_free && !out.allFinite())) {
      out.setZero();
      return Status::invalid_input;
    }
    if (pose != nullptr) pose->matrix() = T;
    return Status::ok;
  }

  Status position_jacobian_impl(const Joints& q, const Scalar& xi, PositionJacobian& Jp, Transform* pose,
                                JointFrame frame) const noexcept {
    XiLocation<Scalar> at;
    if (!valid(q) || !locate_xi(xi, num_sections(), at)) return Status::invalid_input;
    if constexpr (kJoints == Eigen::Dynamic) {
      if (Jp.cols() != num_joints()) Jp.resize(3, num_joints());  // a runtime count only
    }
    Jp.setZero();
    PerSection<detail::LocalTransform<Scalar>> L{};  // each section's transform, its offset folded in
    PerJoint<detail::LocalTransform<Scalar>> dL{};   // and its partials
    PerSection<Frame> before{};                      // the product of the sections before it
    if constexpr (Sections == Eigen::Dynamic) {
      L.resize(static_cast<std::size_t>(num_sections()));
      dL.resize(static_cast<std::size_t>(num_joints()));
      before.resize(static_cast<std::size_t>(num_sections()));
    }
    Frame T = Frame::Identity();
    ElementVector<Scalar> e;
    ElementPartials<Scalar, kDof> de;
    for (int k = 0; k <= at.section; ++k) {  // out: the sections and their partials, and the prefixes
      const SectionJoints qk = joints_of(q, k);
      Model::evaluate(Kind::configuration(maps_[k], qk), k < at.section ? Scalar(1) : at.local, e,
                      Kind::configuration_jacobian(maps_[k], qk), de);
      const bool offset_here = offset_applies(k, at, frame);
      L[k] = section_transform(k, e, offset_here);
      for (int m = 0; m < kDof; ++m) dL[kDof * k + m] = section_transform(k, de.col(m), offset_here);
      before[k] = T;
      detail::right_multiply(T, L[k]);
    }
    if (has_base_) {
      for (int k = 0; k <= at.section; ++k) apply_base(before[k]);
      apply_base(T);
    }
    Vector3<Scalar> s = Vector3<Scalar>::Zero();  // back: the tip in the frame after section k
    for (int k = at.section; k >= 0; --k) {
      const Matrix3<Scalar> A = before[k].template topLeftCorner<3, 3>();
      for (int m = 0; m < kDof; ++m) {
        const detail::LocalTransform<Scalar>& d = dL[kDof * k + m];
        Vector3<Scalar> v;
        for (int i = 0; i < 3; ++i) v[i] = d.r[i] * s[0] + d.r[3 + i] * s[1] + d.r[6 + i] * s[2] + d.p[i];
        Jp.col(kDof * k + m) = A.lazyProduct(v);
      }
      Vector3<Scalar> carried;
      for (int i = 0; i < 3; ++i) carried[i] = L[k].r[i] * s[0] + L[k].r[3 + i] * s[1] + L[k].r[6 + i] * s[2] + L[k].p[i];
      s = carried;
    }
    if (!finite_result(T) || (Model::singularity_free && !Jp.allFinite())) {
      Jp.setZero();
      return Status::invalid_input;
    }
    if (pose != nullptr) pose->matrix() = T;
    return Status::ok;
  }

  Status backbone_impl(const Joints& q, Transform* frames, int count) const noexcept {
    if (!valid(q) || frames == nullptr || count < 2) return Status::invalid_input;
    Frame T = Frame::Identity();
    ElementVector<Scalar> e;
    int whole = 0;  // sections folded into T so far
    for (int m = 0; m < count; ++m) {
      const Scalar xi = Scalar(num_sections()) * Scalar(m) / Scalar(count - 1);
      XiLocation<Scalar> at{0, Scalar(0)};
      locate_xi(xi, num_sections(), at);  // always in range here
      for (; whole < at.section; ++whole) {
        Model::evaluate(configuration_of(q, whole), Scalar(1), e);
        detail::right_multiply(T, section_transform(whole, e, true));
      }
      Model::evaluate(configuration_of(q, at.section), at.local, e);
      Frame point = T;
      detail::right_multiply(point, section_transform(at.section, e, at.local == Scalar(1)));
      apply_base(point);
      if (!finite_result(point)) return Status::invalid_input;  // frames before m are written
      frames[m].matrix() = point;
    }
    return Status::ok;
  }

  static ConfigurationMaps make_maps(const SectionList& sections) {
    if constexpr (Sections == Eigen::Dynamic) {
      return ConfigurationMaps(sections.begin(), sections.end());
    } else {
      return make_fixed_maps(sections, std::make_index_sequence<static_cast<std::size_t>(Sections)>{});
    }
  }
  template <std::size_t... I>
  static ConfigurationMaps make_fixed_maps(const SectionList& sections, std::index_sequence<I...>) {
    return {ConfigurationMap(sections[I])...};
  }

  static OffsetList identity_offsets(const SectionList& sections) {
    OffsetList o{};
    if constexpr (Sections == Eigen::Dynamic) o.resize(sections.size());
    for (auto& T : o) T.setIdentity();
    return o;
  }

  bool valid(const Joints& q) const noexcept { return q.size() == num_joints() && q.allFinite(); }

  static bool finite_result(const Frame& T) noexcept { return !Model::singularity_free || T.allFinite(); }

  static SectionJoints joints_of(const Joints& q, int k) noexcept {
    return q.template segment<kDof>(kDof * k);
  }

  Configuration<Scalar> configuration_of(const Joints& q, int k) const noexcept {
    return Kind::configuration(maps_[k], joints_of(q, k));
  }

  // Section k's transform from its elements (or a derivative of it from their partials), times its
  // joint offset when that applies here.
  template <class Elements>
  detail::LocalTransform<Scalar> section_transform(int k, const Elements& e, bool with_offset) const noexcept {
    detail::LocalTransform<Scalar> L = detail::LocalTransform<Scalar>::from_elements(e);
    if (with_offset) prepared_[k].right_multiply(L);
    return L;
  }

  // T <- T_B T; nothing for an arm without a base mount.
  void apply_base(Frame& T) const noexcept {
    if (has_base_) T = (base_.matrix() * T).eval();
  }

  static void require_rigid(const Transform& T, const std::string& what) {
    const Matrix3<Scalar> R = T.linear();
    const Scalar defect = T.matrix().allFinite() ? Scalar((R.transpose() * R - Matrix3<Scalar>::Identity()).cwiseAbs().maxCoeff())
                                                 : Scalar(INFINITY);
    const bool bottom_row_ok = T.matrix().row(3).isApprox(Eigen::Matrix<Scalar, 1, 4>(0, 0, 0, 1));
    if (defect < Scalar(1e-5) && R.determinant() > Scalar(0) && bottom_row_ok) return;
    std::ostringstream m;
    m << "modalkin: " << what << " is not a finite rigid transform (max |R^T R - I| = " << defect
      << ", det R = " << R.determinant() << ")";
    throw std::invalid_argument(m.str());
  }

  Joints limits(bool lower) const {
    Joints q(num_joints());
    for (int k = 0; k < num_sections(); ++k) {
      SectionJoints lo, hi;
      Kind::bounds(sections_[k], lo, hi);
      q.template segment<kDof>(kDof * k) = lower ? lo : hi;
    }
    return q;
  }

  void require(Status s, const char* what, const Joints& q, const Scalar& xi) const {
    if (s == Status::ok) return;
    std::string why = diagnose(q, xi);
    if (why.empty()) {  // the arguments were fine: the model overflowed
      std::ostringstream m;
      m << "the " << Model::name() << " model overflowed at max |q| = " << q.cwiseAbs().maxCoeff()
        << " (far outside any actuator's range)";
      why = m.str();
    }
    throw std::invalid_argument(std::string("modalkin: Arm::") + what + ": " + why);
  }

  SectionList sections_;
  OffsetList offsets_;
  PreparedOffsets prepared_{};  // the offsets in the form the hot path multiplies by
  ConfigurationMaps maps_;      // each section's joints-to-configuration map, constants computed once
  Transform base_ = Transform::Identity();
  bool has_base_ = false;  // a base mount other than the identity: the hot path skips it otherwise
};

}  // namespace modalkin
