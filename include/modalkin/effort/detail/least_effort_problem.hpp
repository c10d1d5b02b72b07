#pragma once
// The least-effort IK's problem (effort/least_effort.hpp) as NLopt's SLSQP sees it: the effort
// E = |f|^2 / 2 and the reach p(x) - p*, over the box of the solvers' coordinates (ik/detail/
// active_set.hpp) scaled onto [0, 1], with their gradients.

#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "modalkin/arm/arm_traits.hpp"
#include "modalkin/arm/feasible_set.hpp"
#include "modalkin/dynamics/statics.hpp"
#include "modalkin/ik/detail/active_set.hpp"
#include "modalkin/kinematics/jacobian.hpp"

namespace modalkin::detail {

template <class Arm, class Chain>
class LeastEffortProblem {
 public:
  using Joints = typename Arm::Joints;
  LeastEffortProblem(const ArmDynamics<Chain>& dyn, const Arm& arm, const Eigen::Vector3d& target, double xi,
                     JointFrame frame)
      : dyn_(dyn), arm_(arm), dws_(dyn), kws_(arm), target_(target), xi_(xi), frame_(frame) {
    const int n = arm.num_joints();
    for (Joints* v : {&q_, &h_, &f_, &x_, &plus_, &minus_}) v->setZero(n);
    Jf_.setZero(n, n);
    Jp_.setZero(3, n);
    if (detail::solves_in_chain_joints(arm)) {  // SLSQP's box is the chain's (active_set.hpp)
      lower_ = lower_limits(chain_of(arm));
      range_ = upper_limits(chain_of(arm)) - lower_;
    } else {
      lower_ = lower_limits(arm);
      range_ = upper_limits(arm) - lower_;
    }
    step_ = 1e-7 * (upper_limits(arm) - lower_limits(arm));
  }

  // SLSQP's first step is the gradient itself: its variables are the joints scaled onto [0, 1], and
  // the objective is E over `scale` (its value at the start), so that step is of the box's size.
  void set_scale(double scale) noexcept { scale_ = scale; }
  // z is the box of the solvers' coordinates scaled onto [0, 1]: the joints', or the chain's.
  void to_joints(const double* z, Joints& x) const noexcept {
    for (int j = 0; j < x.size(); ++j) x[j] = lower_[j] + range_[j] * z[j];
    detail::to_arm_step(arm_, x);
  }
  void to_unit(const Joints& x, double* z) const noexcept {
    constexpr int kDof = Arm::kDof;
    for (int k = 0; k < arm_.num_sections(); ++k) {
      const typename Arm::SectionJoints qk = detail::solver_section_joints(arm_, x, k);
      for (int m = 0; m < kDof; ++m) z[kDof * k + m] = (qk[m] - lower_[kDof * k + m]) / range_[kDof * k + m];
    }
  }

  // f(x): false where the model gives none.
  bool forces(const Joints& x, Joints& f) {
    if constexpr (kMapsJoints<Arm>) {
      arm_.chain_joints(x, q_);
    } else {
      q_ = x;
    }
    if (try_holding_forces(dyn_, dws_, q_, h_) != Status::ok) return false;
    if constexpr (kMapsJoints<Arm>) {
      f.noalias() = arm_.chain_joint_map().transpose() * h_;
    } else {
      f = h_;
    }
    return f.allFinite();
  }

  // E / scale at the scaled joints z, and its gradient in z.
  static double objective(unsigned n, const double* z, double* grad, void* data) noexcept {
    auto& p = *static_cast<LeastEffortProblem*>(data);
    p.to_joints(z, p.x_);
    if (!p.forces(p.x_, p.f_)) return std::numeric_limits<double>::infinity();
    if (grad != nullptr) {
      for (unsigned j = 0; j < n; ++j) {
        const double centre = p.x_[j], step = p.step_[j];
        p.x_[j] = centre + step;
        const bool up = p.forces(p.x_, p.plus_);
        p.x_[j] = centre - step;
        const bool down = p.forces(p.x_, p.minus_);
        p.x_[j] = centre;
        if (!up || !down) return std::numeric_limits<double>::infinity();
        p.Jf_.col(j) = (p.plus_ - p.minus_) / (2 * step);
      }
      p.forces(p.x_, p.f_);
      Joints g = p.Jf_.transpose() * p.f_;
      detail::to_solver_gradient(p.arm_, g);
      for (unsigned j = 0; j < n; ++j) grad[j] = g[j] * p.range_[j] / p.scale_;
    }
    return 0.5 * p.f_.squaredNorm() / p.scale_;
  }

  // p(x) - p* (m) at the scaled joints z, and its Jacobian in z row by row.
  static void reach(unsigned, double* result, unsigned n, const double* z, double* grad, void* data) noexcept {
    auto& p = *static_cast<LeastEffortProblem*>(data);
    p.to_joints(z, p.x_);
    typename Arm::Transform T;
    if (try_position_jacobian(p.arm_, p.kws_, p.x_, p.xi_, p.Jp_, &T, p.frame_) != Status::ok) {
      for (int i = 0; i < 3; ++i) result[i] = std::numeric_limits<double>::infinity();
      return;
    }
    detail::to_solver_columns(p.arm_, p.Jp_);
    for (int i = 0; i < 3; ++i) {
      result[i] = T.translation()[i] - p.target_[i];
      if (grad != nullptr) {
        for (unsigned j = 0; j < n; ++j) grad[i * n + j] = p.Jp_(i, j) * p.range_[j];
      }
    }
  }

  double effort(const Joints& x) { return forces(x, f_) ? f_.norm() : std::numeric_limits<double>::infinity(); }

 private:
  const ArmDynamics<Chain>& dyn_;
  const Arm& arm_;
  DynamicsWorkspace<Chain> dws_;
  Workspace<Arm> kws_;
  Eigen::Vector3d target_;
  double xi_;
  JointFrame frame_;
  Joints q_, h_, f_, x_, plus_, minus_, lower_, range_, step_;
  double scale_ = 1;
  Eigen::Matrix<double, Arm::kJoints, Arm::kJoints> Jf_;
  typename Arm::PositionJacobian Jp_;
};

}  // namespace modalkin::detail
