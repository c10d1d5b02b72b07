#pragma once
// When a solver may say `unreachable`: only where the arm's reach bound (arm/reach.hpp) shows it. A
// truncated MSF meets the geometry's bound only to its accuracy, so for a model other than the exact
// closed forms the bound is taken 2 % wider.

#include <cmath>
#include <type_traits>

#include <Eigen/Core>

#include "modalkin/arm/arm_traits.hpp"
#include "modalkin/arm/reach.hpp"
#include "modalkin/ik/pose_options.hpp"
#include "modalkin/models/curve_parametric.hpp"
#include "modalkin/models/exact.hpp"

namespace modalkin::detail {

template <class A>
ReachBound model_reach_bound(const A& arm) noexcept {
  ReachBound bound = reach_bound(arm);
  using Model = typename A::Model;
  if constexpr (!std::is_same_v<Model, Exact> && !std::is_same_v<Model, CurveParametric>) {
    bound.distance *= 1.02;
    bound.angle *= 1.02;
  }
  return bound;
}

// Why no feasible q reaches the target, or nullptr when that is not shown.
template <class A>
const char* shown_unreachable(const A& arm, const Eigen::Matrix<typename A::Scalar, 3, 1>& position,
                              const Eigen::Matrix<typename A::Scalar, 3, 3>* rotation, PoseTask task) noexcept {
  const ReachBound bound = model_reach_bound(arm);
  if (!bound.known) return nullptr;
  const auto& base = chain_of(arm).base();
  if (task != PoseTask::orientation) {
    const Eigen::Vector3d from_base = (position - base.translation()).template cast<double>();
    if (from_base.norm() > bound.distance) {
      return "unreachable: the target is farther from the base than the arm's longest reach (sum of its "
             "sections' longest arcs and its offsets)";
    }
  }
  if (rotation == nullptr) return nullptr;
  const Eigen::Matrix3d B = base.linear().template cast<double>(), R = rotation->template cast<double>();
  double turn;
  if (task == PoseTask::aim) {
    const Eigen::Vector3d z = B.col(2), d = R.col(2);
    turn = std::atan2(z.cross(d).norm(), z.dot(d));
  } else {
    turn = rotation_angle_between<double>(B, R);
  }
  if (turn > bound.angle) {
    return "unreachable: the target orientation is turned from the base by more than the arm can bend (sum "
           "of its sections' largest bends and its offsets' rotations)";
  }
  return nullptr;
}

}  // namespace modalkin::detail
