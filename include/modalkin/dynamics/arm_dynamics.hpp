#pragma once
// ArmDynamics<A>: an arm with its physical parameters (Pinocchio's Model with inertias): per section
// its mass, slice inertia, elasticity, damping and limit penalty, a rigid body at each section's tip,
// and gravity. It validates everything where it is built (std::invalid_argument naming the section
// and the field) and keeps what the dynamics' hot path multiplies by: the slices' pseudo-inertias, the
// tip bodies', the joint offsets and base as 4 x 4 matrices, the joint limits, the quadrature and the
// kinds' maps in dual numbers. The algorithms are free functions over it (dynamics/*.hpp), with their
// scratch in a DynamicsWorkspace. docs/dynamics.md derives the model.

#include <array>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "modalkin/arm/arm_traits.hpp"
#include "modalkin/arm/detail/configuration_map.hpp"
#include "modalkin/core/dual.hpp"
#include "modalkin/dynamics/physical_parameters.hpp"
#include "modalkin/dynamics/quadrature.hpp"

namespace modalkin {

template <class A>
class ArmDynamics {
  static_assert(!kMapsJoints<A>, "ArmDynamics: a chain (Arm); for a RoutedArm use its chain() and map forces by A^T");

 public:
  using Arm = A;
  using Scalar = typename A::Scalar;
  using Kind = typename A::Kind;
  using Model = typename A::Model;
  static constexpr int kDof = A::kDof;
  using Physics = SectionPhysics<Scalar, kDof>;
  using Body = TipBody<Scalar>;
  using Matrix4 = Eigen::Matrix<Scalar, 4, 4>;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Vector4 = Eigen::Matrix<Scalar, 4, 1>;
  using DualMap = detail::ConfigurationMapOf_t<Kind, Dual<Scalar>>;
  template <class T>
  using PerSection = typename A::template PerSection<T>;
  using PhysicsList = PerSection<Physics>;
  using BodyList = PerSection<Body>;

  // gravity in the world frame, m/s^2. tips may be empty (no tip bodies) for a runtime section count.
  // nodes: Gauss-Legendre nodes per section, the model's exact count by default (dynamics/quadrature.hpp).
  ArmDynamics(const A& arm, const PhysicsList& physics, const BodyList& tips = BodyList{},
              const Vector3& gravity = Vector3(Scalar(0), Scalar(0), Scalar(-9.81)),
              int nodes = quadrature_nodes<Model>())
      : arm_(arm), physics_(physics), tips_(tips), gravity_(gravity), maps_(make_maps(arm)) {
    const int n = arm.num_sections();
    if (static_cast<int>(physics_.size()) != n) {
      throw std::invalid_argument("modalkin: " + std::to_string(physics_.size()) + " section physics for " +
                                  std::to_string(n) + " sections");
    }
    if constexpr (A::kSections == Eigen::Dynamic) {
      if (tips_.empty()) tips_.resize(static_cast<std::size_t>(n));
      if (static_cast<int>(tips_.size()) != n) {
        throw std::invalid_argument("modalkin: " + std::to_string(tips_.size()) + " tip bodies for " +
                                    std::to_string(n) + " sections (one per section, or none)");
      }
      slice_inertia_.resize(tips_.size());
      tip_inertia_.resize(tips_.size());
      offset_.resize(tips_.size());
      rest_arc_.resize(tips_.size());
    }
    if (!gravity_.allFinite()) throw std::invalid_argument("modalkin: gravity must be finite");
    lower_ = upper_ = arm.zero_joints();
    for (int k = 0; k < n; ++k) {
      detail::validate_physics(physics_[k], k);
      detail::validate_tip_body(tips_[k], k);
      const Physics& p = physics_[k];
      const Vector3& I = p.slice_inertia;  // second moments per unit xi: Sigma = tr(I)/2 - I
      const Scalar half_trace = (I[0] + I[1] + I[2]) / Scalar(2);
      slice_inertia_[k] = Vector4(half_trace - I[0], half_trace - I[1], half_trace - I[2], p.mass);
      const Body& b = tips_[k];
      const Eigen::Matrix<Scalar, 3, 3> sigma =
          b.inertia.trace() / Scalar(2) * Eigen::Matrix<Scalar, 3, 3>::Identity() - b.inertia;
      tip_inertia_[k].setZero();
      tip_inertia_[k].template topLeftCorner<3, 3>() = sigma + b.mass * b.center * b.center.transpose();
      tip_inertia_[k].template topRightCorner<3, 1>() = b.mass * b.center;
      tip_inertia_[k].template bottomLeftCorner<1, 3>() = b.mass * b.center.transpose();
      tip_inertia_[k](3, 3) = b.mass;
      offset_[k] = arm.joint_offset(k).matrix();
      typename A::SectionJoints lo, hi;
      Kind::limits(arm.section(k), lo, hi);
      lower_.template segment<kDof>(kDof * k) = lo;
      upper_.template segment<kDof>(kDof * k) = hi;
      // Unloaded: at the feasible joints nearest zero (q = 0 itself for the paper's extensors).
      const typename A::SectionJoints rest = A::SectionJoints::Zero().cwiseMax(lo).cwiseMin(hi);
      const auto c0 = Kind::configuration(arm.configuration_map(k), rest);
      rest_arc_[k] = p.rest_arc_length == p.rest_arc_length ? p.rest_arc_length : Scalar(c0.arc_length());
    }
    if (nodes < 1 || nodes > 128) {
      throw std::invalid_argument("modalkin: " + std::to_string(nodes) + " quadrature nodes: 1 to 128");
    }
    const GaussLegendre rule(nodes);
    for (int i = 0; i < nodes; ++i) {
      nodes_.push_back(Scalar(rule.nodes[static_cast<std::size_t>(i)]));
      weights_.push_back(Scalar(rule.weights[static_cast<std::size_t>(i)]));
    }
  }

  const A& arm() const noexcept { return arm_; }
  int num_sections() const noexcept { return arm_.num_sections(); }
  int num_joints() const noexcept { return arm_.num_joints(); }
  const Physics& physics(int k) const { return physics_.at(static_cast<std::size_t>(k)); }
  const Body& tip_body(int k) const { return tips_.at(static_cast<std::size_t>(k)); }
  const Vector3& gravity() const noexcept { return gravity_; }
  const typename A::Joints& lower_limits() const noexcept { return lower_; }
  const typename A::Joints& upper_limits() const noexcept { return upper_; }

  // What the hot path multiplies by.
  const Vector4& slice_pseudo_inertia(int k) const noexcept { return slice_inertia_[k]; }  // (Sx, Sy, Sz, m)
  const Matrix4& tip_pseudo_inertia(int k) const noexcept { return tip_inertia_[k]; }
  bool has_tip_body(int k) const noexcept { return tips_[k].mass > Scalar(0); }
  const Matrix4& offset_matrix(int k) const noexcept { return offset_[k]; }
  const DualMap& dual_map(int k) const noexcept { return maps_[k]; }
  const Scalar& rest_arc_length(int k) const noexcept { return rest_arc_[k]; }
  int num_nodes() const noexcept { return static_cast<int>(nodes_.size()); }
  const Scalar& node(int i) const noexcept { return nodes_[i]; }
  const Scalar& weight(int i) const noexcept { return weights_[i]; }

  // The same dynamics in another scalar (a dual number, an autodiff type), its rest lengths as
  // resolved here: what differentiating the algorithms through their own templates needs.
  template <class Other>
  auto cast() const {
    using OtherArm = decltype(arm_.template cast<Other>());
    typename ArmDynamics<OtherArm>::PhysicsList physics{};
    typename ArmDynamics<OtherArm>::BodyList tips{};
    if constexpr (A::kSections == Eigen::Dynamic) {
      physics.resize(physics_.size());
      tips.resize(tips_.size());
    }
    for (int k = 0; k < num_sections(); ++k) {
      physics[k] = physics_[k].template cast<Other>();
      physics[k].rest_arc_length = Other(rest_arc_[k]);
      tips[k] = tips_[k].template cast<Other>();
    }
    return ArmDynamics<OtherArm>(arm_.template cast<Other>(), physics, tips, gravity_.template cast<Other>(),
                                 num_nodes());
  }

 private:
  using DualMaps = std::conditional_t<A::kSections == Eigen::Dynamic, std::vector<DualMap>,
                                      std::array<DualMap, (A::kSections > 0 ? A::kSections : 1)>>;
  static DualMap dual_map_of(const A& arm, int k) { return DualMap(arm.section(k).template cast<Dual<Scalar>>()); }
  static DualMaps make_maps(const A& arm) {
    if constexpr (A::kSections == Eigen::Dynamic) {
      DualMaps maps;
      for (int k = 0; k < arm.num_sections(); ++k) maps.push_back(dual_map_of(arm, k));
      return maps;
    } else {
      return make_fixed_maps(arm, std::make_index_sequence<static_cast<std::size_t>(A::kSections)>{});
    }
  }
  template <std::size_t... I>
  static DualMaps make_fixed_maps(const A& arm, std::index_sequence<I...>) {
    return {dual_map_of(arm, static_cast<int>(I))...};
  }

  A arm_;
  PhysicsList physics_;
  BodyList tips_;
  Vector3 gravity_;
  DualMaps maps_;
  PerSection<Vector4> slice_inertia_{};
  PerSection<Matrix4> tip_inertia_{};
  PerSection<Matrix4> offset_{};
  PerSection<Scalar> rest_arc_{};
  typename A::Joints lower_, upper_;
  std::vector<Scalar> nodes_, weights_;
};

}  // namespace modalkin
