#pragma once
// The feasible set of any arm: the product of its sections' sets, each by its kind (a box of actuator
// limits, a disk of bending, ...); for a joint-mapped arm its own (a RoutedArm's RoutedLimits: the box
// of motor travel, or the sections' pulls in their boxes). lower_limits and upper_limits bound it by a
// box (the set itself when box_limits(arm)).

#include "modalkin/arm/arm_traits.hpp"

namespace modalkin {

// Section k's box (of its joints, a mapped arm's motors), without allocating.
template <class A>
void section_limits(const A& arm, int k, typename A::SectionJoints& lower, typename A::SectionJoints& upper) noexcept {
  if constexpr (kMapsJoints<A>) {
    arm.motor_limits(k, lower, upper);
  } else {
    A::Kind::limits(arm.sections()[static_cast<std::size_t>(k)], lower, upper);
  }
}

// Whether the feasible set is the box [lower_limits, upper_limits].
template <class A>
bool box_limits(const A& arm) noexcept {
  if constexpr (kMapsJoints<A>) {
    return arm.box_limits();
  } else {
    return A::kBoxLimits;
  }
}

namespace detail {
// The lower (or upper) corners of every section's box of limits, stacked.
template <class A>
typename A::Joints stacked_limits(const A& arm, bool lower) {
  typename A::Joints q(arm.num_joints());
  typename A::SectionJoints lo, hi;
  for (int k = 0; k < arm.num_sections(); ++k) {
    section_limits(arm, k, lo, hi);
    q.template segment<A::kDof>(A::kDof * k) = lower ? lo : hi;
  }
  return q;
}
}  // namespace detail

template <class A>
typename A::Joints lower_limits(const A& arm) {
  return detail::stacked_limits(arm, true);
}

template <class A>
typename A::Joints upper_limits(const A& arm) {
  return detail::stacked_limits(arm, false);
}

// True when q has the arm's size, is finite and within every section's feasible set.
template <class A>
bool within_limits(const A& arm, const typename A::Joints& q) noexcept {
  if (q.size() != arm.num_joints() || !q.allFinite()) return false;
  if constexpr (kMapsJoints<A>) return arm.feasible(q);
  const auto& sections = chain_of(arm).sections();
  for (int k = 0; k < arm.num_sections(); ++k) {
    const typename A::SectionJoints qk = q.template segment<A::kDof>(A::kDof * k);
    if (!A::Kind::feasible(sections[static_cast<std::size_t>(k)], qk)) return false;
  }
  return true;
}

// q moved to the nearest feasible point of each section, in place (q must have the arm's size); for a
// box of limits, projecting is clamping. A mapped arm's own projection (RoutedArm::project).
template <class A>
void project_to_limits(const A& arm, typename A::Joints& q) noexcept {
  if constexpr (kMapsJoints<A>) {
    arm.project(q);
    return;
  }
  const auto& sections = chain_of(arm).sections();
  for (int k = 0; k < arm.num_sections(); ++k) {
    typename A::SectionJoints qk = q.template segment<A::kDof>(A::kDof * k);
    A::Kind::project(sections[static_cast<std::size_t>(k)], qk);
    q.template segment<A::kDof>(A::kDof * k) = qk;
  }
}

}  // namespace modalkin
