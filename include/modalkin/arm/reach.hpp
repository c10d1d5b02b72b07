#pragma once
// Bounds on where an arm's frames can be, from its geometry alone, so that a solver can show a target
// unreachable rather than guess it (ik/). Every frame along the arm lies within `distance` of the base
// mount's origin, and is turned from the base's frame by at most `angle`:
//
//   distance = sum_k max s_k + sum_k |t_k|     (a chord is never longer than its arc)
//   angle    = sum_k max |b_k| + sum_k angle(R_k)   (a constant-curvature section turns by its bend)
//
// over the feasible set, with s_k the arc length, b_k the bending vector (core/configuration.hpp) and
// (R_k, t_k) the joint offsets. For a kind whose map is linear (kLinearMap) both maxima over a box of
// joint (or motor) limits are at its corners; other kinds give no bound (known = false). The bound is
// the geometry's: a model meets it to its own accuracy (analysis/model_accuracy.hpp).

#include <cmath>

#include <Eigen/Geometry>

#include "modalkin/arm/arm_traits.hpp"
#include "modalkin/arm/feasible_set.hpp"
#include "modalkin/kinds/kind.hpp"

namespace modalkin {

struct ReachBound {
  bool known = false;          // false: the kind's map is not linear, or too many joints to enumerate
  double distance = INFINITY;  // m, from the base mount's origin
  double angle = INFINITY;     // rad, from the base mount's frame
};

template <class A>
ReachBound reach_bound(const A& arm) noexcept {
  using Kind = typename A::Kind;
  constexpr int kDof = A::kDof;
  ReachBound bound;
  const auto& chain = chain_of(arm);
  // Corners of the box that holds the feasible set: each section's own, or the motors' for a mapped arm.
  const int box_dims = kMapsJoints<A> ? arm.num_joints() : kDof;
  if constexpr (!kHasLinearMap<Kind>) {
    return bound;
  } else {
    if (box_dims > 16) return bound;
    double distance = 0, angle = 0;
    for (int k = 0; k < arm.num_sections(); ++k) {
      double longest = 0, widest = 0;
      typename A::SectionJoints lower, upper;  // section boxes: no allocation for any section count
      if constexpr (!kMapsJoints<A>) section_limits(arm, k, lower, upper);
      for (long corner = 0; corner < (1L << box_dims); ++corner) {
        typename A::SectionJoints qk;
        if constexpr (kMapsJoints<A>) {  // q_k = rows k of M^-1 times the corner's motors, column by column
          qk.setZero();
          for (int s = 0; s < arm.num_sections(); ++s) {
            typename A::SectionJoints low, high;
            section_limits(arm, s, low, high);
            for (int m = 0; m < kDof; ++m) {
              const int j = kDof * s + m;
              qk += arm.chain_joint_map().col(j).template segment<kDof>(kDof * k) *
                  ((corner >> j) & 1 ? high[m] : low[m]);
            }
          }
        } else {
          for (int m = 0; m < kDof; ++m) qk[m] = (corner >> m) & 1 ? upper[m] : lower[m];
        }
        const auto c = Kind::configuration(chain.configuration_map(k), qk);
        longest = std::max(longest, double(c.arc_length()));
        widest = std::max(widest, std::hypot(double(c.bx), double(c.by)));
      }
      const Eigen::Isometry3d offset = chain.joint_offset(k).template cast<double>();
      distance += longest + offset.translation().norm();
      angle += widest + Eigen::AngleAxisd(offset.linear()).angle();
    }
    bound.known = std::isfinite(distance) && std::isfinite(angle);
    bound.distance = distance;
    bound.angle = angle;
    return bound;
  }
}

}  // namespace modalkin
