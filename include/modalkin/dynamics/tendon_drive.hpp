#pragma once
// TendonDrive: four independent tendons per section, each its own motor (docs/dynamics.md, "Tendons").
// Section k's tendons run at 0, 90, 180 and 270 degrees and radius r_k through every section before
// it, routed as RoutedArm routes them (arm/routed_arm.hpp), so their pulls are linear in the chain's
// joints: pull = W q, W = [R; -R] row-interleaved per section, R the RoutedArm's motor map. A tendon
// pulls and never pushes:
//
//   try_joint_forces(t, tau)            tau = W^T t for tensions t >= 0 (virtual work: t . d(pull))
//   try_tensions(motors, q, t)          elastic tendons driven by position-controlled motors:
//                                       t = k max(0, motor - pull(q)), so a slack tendon carries none
//   try_least_tensions(tau, t)          inverse statics: the least tensions >= 0 with W^T t = tau (plus
//                                       a pretension), or TensionStatus::above_max_tension with them
//
// Opposite tendons have opposite rows of W, and R is invertible, so W^T t = tau fixes each opposite
// pair's difference u = R^-T tau: the least tensions put max(u, 0) on one side and max(-u, 0) on the
// other. The motor-space dynamics of a RoutedArm (q = R^-1 mu) maps with the same R:
// try_forward_dynamics_in_motor_space. All noexcept and allocation-free given a workspace.

#include <algorithm>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include <Eigen/Core>

#include "modalkin/arm/routed_arm.hpp"
#include "modalkin/core/status.hpp"
#include "modalkin/dynamics/equations_of_motion.hpp"

namespace modalkin {

enum class TensionStatus : std::uint8_t {
  ok,
  invalid_input,      // wrong sizes, non-finite or negative inputs: outputs untouched
  above_max_tension,  // the least tensions are given, but one exceeds the drive's max_tension
};

constexpr const char* to_string(TensionStatus s) {
  switch (s) {
    case TensionStatus::ok: return "ok";
    case TensionStatus::invalid_input: return "invalid_input";
    case TensionStatus::above_max_tension: return "above_max_tension";
  }
  return "?";
}

template <class Chain>
class TendonDrive {
 public:
  using Scalar = typename Chain::Scalar;
  static constexpr int kTendons = Chain::kSections == Eigen::Dynamic ? Eigen::Dynamic : 4 * Chain::kSections;
  using Tensions = Eigen::Matrix<Scalar, kTendons, 1>;  // N, tendon 4k + c: section k at c * 90 degrees
  using Joints = typename Chain::Joints;

  // stiffness: each tendon's, N/m, for try_tensions (its elastic stretch); max_tension: N, the most a
  // motor may pull. Throws std::invalid_argument for a stiffness or max_tension not > 0, or a joint
  // offset between sections that tilts the backbone (RoutedArm's rule).
  explicit TendonDrive(const Chain& arm, const Scalar& stiffness = Scalar(std::numeric_limits<double>::infinity()),
                       const Scalar& max_tension = Scalar(std::numeric_limits<double>::infinity()))
      : routed_(arm), stiffness_(stiffness), max_tension_(max_tension) {
    if (!(stiffness > Scalar(0)) || !(max_tension > Scalar(0))) {  // NaN fails too
      throw std::invalid_argument("modalkin: TendonDrive: stiffness and max_tension must be > 0");
    }
    u_.setZero(arm.num_joints());
  }

  int num_tendons() const noexcept { return 2 * routed_.num_joints(); }
  const RoutedArm<Chain>& routing() const noexcept { return routed_; }
  const Scalar& max_tension() const noexcept { return max_tension_; }

  // Each tendon's pull (shortening, m) at the chain's joints q.
  void pulls(const Joints& q, Tensions& out) const noexcept {
    for (int i = 0; i < routed_.num_joints(); ++i) {
      const Scalar p = routed_.motor_map().row(i).dot(q);
      out[opposite_first(i)] = p;
      out[opposite_first(i) + 2] = -p;
    }
  }

  Status try_joint_forces(const Tensions& t, Joints& tau) noexcept {
    if (t.size() != num_tendons() || !t.allFinite() || (t.array() < Scalar(0)).any() ||
        tau.size() != routed_.num_joints()) {
      return Status::invalid_input;
    }
    for (int i = 0; i < routed_.num_joints(); ++i) u_[i] = t[opposite_first(i)] - t[opposite_first(i) + 2];
    tau.noalias() = routed_.motor_map().transpose() * u_;
    return Status::ok;
  }

  Status try_tensions(const Tensions& motors, const Joints& q, Tensions& t) const noexcept {
    if (motors.size() != num_tendons() || q.size() != routed_.num_joints() || t.size() != num_tendons() ||
        !motors.allFinite() || !q.allFinite() || !(stiffness_ < Scalar(std::numeric_limits<double>::infinity()))) {
      return Status::invalid_input;
    }
    for (int i = 0; i < routed_.num_joints(); ++i) {
      const Scalar p = routed_.motor_map().row(i).dot(q);
      const int c = opposite_first(i);
      t[c] = stiffness_ * std::max(Scalar(0), motors[c] - p);
      t[c + 2] = stiffness_ * std::max(Scalar(0), motors[c + 2] + p);
    }
    return Status::ok;
  }

  TensionStatus try_least_tensions(const Joints& tau, Tensions& t, const Scalar& pretension = Scalar(0)) noexcept {
    if (tau.size() != routed_.num_joints() || t.size() != num_tendons() || !tau.allFinite() ||
        !(pretension >= Scalar(0)) || !(pretension < Scalar(std::numeric_limits<double>::infinity()))) {
      return TensionStatus::invalid_input;
    }
    u_.noalias() = routed_.chain_joint_map().transpose() * tau;  // u = R^-T tau, R^-1 the routing's own
    if (!u_.allFinite()) return TensionStatus::invalid_input;
    for (int i = 0; i < routed_.num_joints(); ++i) {
      t[opposite_first(i)] = std::max(u_[i], Scalar(0)) + pretension;
      t[opposite_first(i) + 2] = std::max(-u_[i], Scalar(0)) + pretension;
    }
    return t.maxCoeff() > max_tension_ ? TensionStatus::above_max_tension : TensionStatus::ok;
  }

 private:
  // Joint i = 2k + m of the chain is moved by tendons 4k + m (pulls it) and 4k + m + 2 (opposite).
  static int opposite_first(int i) noexcept { return 2 * (i - i % 2) + i % 2; }

  RoutedArm<Chain> routed_;
  Scalar stiffness_, max_tension_;
  Joints u_;  // each opposite pair's tension difference
};

// A RoutedArm's dynamics in motor space, mu = R q: with q = R^-1 mu linear, mu_ddot = R FD(q, v, R^T f)
// for motor forces f (N, conjugate to mu). dyn is the dynamics of routed.chain().
template <class Chain>
Status try_forward_dynamics_in_motor_space(const ArmDynamics<Chain>& dyn, const RoutedArm<Chain>& routed,
                                           DynamicsWorkspace<Chain>& ws, const typename Chain::Joints& mu,
                                           const typename Chain::Joints& mu_dot, const typename Chain::Joints& f,
                                           typename Chain::Joints& mu_ddot) noexcept {
  if (routed.num_joints() != dyn.num_joints() || !ws.fits(dyn) || mu.size() != dyn.num_joints() ||
      mu_dot.size() != dyn.num_joints() || f.size() != dyn.num_joints()) {
    return Status::invalid_input;
  }
  routed.chain_joints(mu, ws.q2);
  routed.chain_joints(mu_dot, ws.v2);
  ws.k3q.noalias() = routed.motor_map().transpose() * f;
  const Status s = try_forward_dynamics(dyn, ws, ws.q2, ws.v2, ws.k3q, ws.a1);
  if (s != Status::ok) return s;
  mu_ddot.noalias() = routed.motor_map() * ws.a1;
  return Status::ok;
}

}  // namespace modalkin
