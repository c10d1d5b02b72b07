#pragma once
// An arm as data: its sections (of one kind), model, joint offsets, base mount, routing and, if given,
// its physical parameters. It is what an arm file holds (io/arm_file.hpp reads and writes the JSON,
// docs/arm_file.md) and what builds a typed arm or its dynamics here, with the kind, model and section
// count checked against the type. No JSON here: the core stays free of that dependency.
//
//   const io::ArmDescription d = io::read_arm_file("my_arm.json");
//   const auto arm = io::make_arm<Arm<double, 2, Exact, TendonPairs>>(d);  // throws on a mismatch
//   const auto dynamics = io::make_dynamics(arm, d);
//
// A routed description ("routed": true) is a RoutedArm<Chain> (motor pulls for joints); its dynamics
// are its chain's (the sections' own pulls), and describe(arm, dynamics) writes it back routed.

#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Geometry>

#include "modalkin/arm/arm.hpp"
#include "modalkin/arm/arm_traits.hpp"
#include "modalkin/arm/routed_arm.hpp"
#include "modalkin/dynamics/arm_dynamics.hpp"
#include "modalkin/dynamics/physical_parameters.hpp"
#include "modalkin/kinds/extensible_bending.hpp"
#include "modalkin/kinds/extensors.hpp"
#include "modalkin/kinds/inextensible_bending.hpp"
#include "modalkin/kinds/segmented_extensors.hpp"
#include "modalkin/io/detail/make_chain.hpp"
#include "modalkin/kinds/tendon_pairs.hpp"
#include "modalkin/models/model_name.hpp"

namespace modalkin::io {

inline constexpr int kArmFileVersion = 1;  // the arm file schema these are read from and written as

// The sections of an arm of any kind; the alternatives' order is kKindNames'.
using SectionsOfAnyKind =
    std::variant<std::vector<SectionParameters<double>>, std::vector<ExtensibleBendingParameters<double>>,
                 std::vector<InextensibleBendingParameters<double>>, std::vector<TendonPairsParameters<double>>,
                 std::vector<SegmentedSectionParameters<double>>>;
inline constexpr const char* kKindNames[] = {Extensors::name(), ExtensibleBending::name(), InextensibleBending::name(),
                                             TendonPairs::name(), SegmentedExtensors::name()};

// A section's physical parameters whatever its kind's joint count: joint_stiffness and joint_damping
// hold one value for every joint, or one each. for_kind<Dof> gives the typed SectionPhysics.
struct SectionPhysicsOfAnyKind {
  double mass = std::numeric_limits<double>::quiet_NaN();
  Eigen::Vector3d slice_inertia = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  double bending_stiffness = 0, axial_stiffness = 0;
  double rest_arc_length = std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd joint_stiffness = Eigen::VectorXd::Zero(1), joint_damping = Eigen::VectorXd::Zero(1);
  double limit_stiffness = 0, limit_tolerance = 0.05;
  double limit_restitution = std::numeric_limits<double>::quiet_NaN();  // NaN: no rigid limits

  // section: 0-based, for the error naming it.
  template <int Dof>
  SectionPhysics<double, Dof> for_kind(std::size_t section) const {
    SectionPhysics<double, Dof> out;
    out.mass = mass;
    out.slice_inertia = slice_inertia;
    out.bending_stiffness = bending_stiffness;
    out.axial_stiffness = axial_stiffness;
    out.rest_arc_length = rest_arc_length;
    out.limit_stiffness = limit_stiffness;
    out.limit_tolerance = limit_tolerance;
    out.limit_restitution = limit_restitution;
    per_joint(joint_stiffness, out.joint_stiffness, section, "joint_stiffness");
    per_joint(joint_damping, out.joint_damping, section, "joint_damping");
    return out;
  }

  template <int Dof>
  static SectionPhysicsOfAnyKind of(const SectionPhysics<double, Dof>& p) {
    SectionPhysicsOfAnyKind out;
    out.mass = p.mass;
    out.slice_inertia = p.slice_inertia;
    out.bending_stiffness = p.bending_stiffness;
    out.axial_stiffness = p.axial_stiffness;
    out.rest_arc_length = p.rest_arc_length;
    out.joint_stiffness = p.joint_stiffness;
    out.joint_damping = p.joint_damping;
    out.limit_stiffness = p.limit_stiffness;
    out.limit_tolerance = p.limit_tolerance;
    out.limit_restitution = p.limit_restitution;
    return out;
  }

 private:
  template <class Vector>
  static void per_joint(const Eigen::VectorXd& given, Vector& out, std::size_t section, const char* field) {
    if (given.size() == 1) {
      out.setConstant(given[0]);
    } else if (given.size() == out.size()) {
      out = given;
    } else {
      throw std::invalid_argument("modalkin: section " + std::to_string(section + 1) + ": " + field + " has " +
                                  std::to_string(given.size()) + " values: one for every joint, or one each (" +
                                  std::to_string(out.size()) + ")");
    }
  }
};

// What makes an arm's dynamics besides the arm: one SectionPhysics per section, the tip bodies (one
// per section, or none), gravity in the world frame, the quadrature nodes per section (0: the model's).
struct PhysicsDescription {
  std::vector<SectionPhysicsOfAnyKind> physics;
  std::vector<TipBody<double>> tips;
  Eigen::Vector3d gravity = Eigen::Vector3d(0, 0, -9.81);
  int nodes = 0;
};

struct ArmDescription {
  std::string name;  // free text, for people
  SectionsOfAnyKind sections;
  std::string model = "exact";                   // model_name<Model>()
  std::vector<Eigen::Isometry3d> joint_offsets;  // one per section, after it
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  bool routed = false;  // tendon_pairs only: tendons routed through the proximal sections (RoutedArm)
  RoutedLimits routed_limits = RoutedLimits::motor_travel;  // a routed arm's: what max_pull bounds
  bool has_physics = false;
  PhysicsDescription physics;  // when has_physics

  const char* kind() const noexcept { return kKindNames[sections.index()]; }
  std::size_t num_sections() const noexcept {
    return std::visit([](const auto& s) { return s.size(); }, sections);
  }
};

// The typed arm the description describes: an Arm, or a RoutedArm for a routed one. Throws
// std::invalid_argument when the kind, model, section count or routing differ from the type's, or for
// a parameter the arm rejects.
template <class A>
A make_arm(const ArmDescription& d) {
  if (d.routed != kMapsJoints<A>) {
    detail::mismatch(d.routed ? "is routed, the arm type a chain (use RoutedArm)" : "is not routed, the arm type is");
  }
  if constexpr (kMapsJoints<A>) {
    return A(detail::make_chain<typename A::Chain>(d), d.routed_limits);
  } else {
    return detail::make_chain<A>(d);
  }
}

// The description of an arm (no physics).
template <class A>
ArmDescription describe(const A& arm) {
  if constexpr (kMapsJoints<A>) {
    ArmDescription d = describe(arm.chain());
    d.routed = true;
    d.routed_limits = arm.limits();
    return d;
  } else {
    static_assert(std::is_same_v<typename A::Scalar, double>, "describe: an arm of doubles");
    ArmDescription d;
    d.model = model_name<typename A::Model>();
    std::vector<typename A::Section> s(arm.sections().begin(), arm.sections().end());
    d.sections = std::move(s);
    d.joint_offsets.assign(arm.joint_offsets().begin(), arm.joint_offsets().end());
    d.base = arm.base();
    return d;
  }
}

// The description of a chain's dynamics: the arm's and its physics.
template <class Chain>
ArmDescription describe(const ArmDynamics<Chain>& dynamics) {
  ArmDescription d = describe(dynamics.arm());
  d.has_physics = true;
  bool any_tip = false;
  for (int k = 0; k < dynamics.num_sections(); ++k) {
    d.physics.physics.push_back(SectionPhysicsOfAnyKind::of(dynamics.physics(k)));
    d.physics.tips.push_back(dynamics.tip_body(k));
    any_tip = any_tip || dynamics.has_tip_body(k);
  }
  if (!any_tip) d.physics.tips.clear();
  d.physics.gravity = dynamics.gravity();
  d.physics.nodes = dynamics.num_nodes();
  return d;
}

// A routed arm's dynamics (its chain's: make_dynamics) described with the routing, as the arm's file
// has it; describe(dynamics) alone describes the chain, whose joints are the sections' own pulls.
template <class Chain>
ArmDescription describe(const RoutedArm<Chain>& routed, const ArmDynamics<Chain>& dynamics) {
  ArmDescription d = describe(dynamics);
  d.routed = true;
  d.routed_limits = routed.limits();
  return d;
}

// The dynamics of an arm built from d (make_arm), with d's physics; a routed arm's is its chain's.
// Throws std::invalid_argument when d has no physics or a parameter is invalid.
template <class A>
auto make_dynamics(const A& arm, const ArmDescription& d) {
  if constexpr (kMapsJoints<A>) {
    return make_dynamics(arm.chain(), d);
  } else {
    if (!d.has_physics) detail::mismatch("has no physics");
    using Dynamics = ArmDynamics<A>;
    typename Dynamics::PhysicsList physics{};
    typename Dynamics::BodyList tips{};
    const std::size_t n = static_cast<std::size_t>(arm.num_sections());
    if (d.physics.physics.size() != n) {
      detail::mismatch("has physics for " + std::to_string(d.physics.physics.size()) + " of " + std::to_string(n) +
                       " sections");
    }
    if (!d.physics.tips.empty() && d.physics.tips.size() != n) {
      detail::mismatch("has " + std::to_string(d.physics.tips.size()) + " tip bodies for " + std::to_string(n) +
                       " sections (one per section, or none)");
    }
    if constexpr (A::kSections == Eigen::Dynamic) {
      physics.resize(n);
      tips.resize(n);
    }
    for (std::size_t k = 0; k < n; ++k) {
      physics[k] = d.physics.physics[k].template for_kind<A::kDof>(k);
      if (!d.physics.tips.empty()) tips[k] = d.physics.tips[k];
    }
    const int nodes = d.physics.nodes > 0 ? d.physics.nodes : quadrature_nodes<typename A::Model>();
    return Dynamics(arm, physics, tips, d.physics.gravity, nodes);
  }
}

}  // namespace modalkin::io
