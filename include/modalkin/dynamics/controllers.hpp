#pragma once
// Controllers as forces of a rollout (dynamics/simulate.hpp), each a small object called per step:
//
//   JointPD          tau = tau_hold + Kp (target - q) - Kd v, tau_hold = h(target, 0) (the force
//                    that holds the target against gravity and elasticity) or zero
//   ComputedTorque   tau = M(q) (a_d + Kp (q_d - q) + Kd (v_d - v)) + h(q, v) along a path given per
//                    step, by inverse dynamics of the controller's own model (a nominal one, which may
//                    differ from the simulated arm's)
//
// Built at set-up (they allocate and throw std::invalid_argument); the call is noexcept and
// allocation-free, and returns false (the rollout stops, invalid_input) when its model fails.

#include <stdexcept>
#include <string>

#include "modalkin/dynamics/statics.hpp"

namespace modalkin {

template <class A>
class JointPD {
 public:
  using Joints = typename A::Joints;

  JointPD(const ArmDynamics<A>& dyn, const Joints& target, const Joints& kp, const Joints& kd,
          bool hold_against_gravity = true)
      : target_(target), kp_(kp), kd_(kd), hold_(Joints::Zero(dyn.num_joints())) {
    const int n = dyn.num_joints();
    if (target.size() != n || kp.size() != n || kd.size() != n || !target.allFinite() || !kp.allFinite() ||
        !kd.allFinite()) {
      throw std::invalid_argument("modalkin: JointPD: target, kp and kd must be finite, one per joint (" +
                                  std::to_string(n) + ")");
    }
    if (hold_against_gravity) hold_ = bias_forces(dyn, target, Joints::Zero(n).eval());
  }

  bool operator()(double, const Joints& q, const Joints& v, Joints& tau) const noexcept {
    tau = hold_ + kp_.cwiseProduct(target_ - q) - kd_.cwiseProduct(v);
    return true;
  }

  const Joints& holding_force() const noexcept { return hold_; }

 private:
  Joints target_, kp_, kd_, hold_;
};

template <class A>
class ComputedTorque {
 public:
  using Joints = typename A::Joints;

  // path_q, path_v, path_a: the desired joints, their rates and accelerations, `rows` rows of n one
  // after another (C order), one per step (rows >= the rollout's steps), in caller storage that
  // outlives the controller. model: the controller's dynamics, which it keeps a reference to.
  ComputedTorque(const ArmDynamics<A>& model, const double* path_q, const double* path_v, const double* path_a,
                 std::size_t rows, const Joints& kp, const Joints& kd)
      : model_(&model),
        ws_(model),
        q_(path_q),
        v_(path_v),
        a_(path_a),
        rows_(rows),
        kp_(kp),
        kd_(kd),
        desired_(Joints::Zero(model.num_joints())) {
    const int n = model.num_joints();
    if (kp.size() != n || kd.size() != n || !kp.allFinite() || !kd.allFinite() || path_q == nullptr ||
        path_v == nullptr || path_a == nullptr) {
      throw std::invalid_argument("modalkin: ComputedTorque: kp and kd must be finite, one per joint (" +
                                  std::to_string(n) + "), and the path given");
    }
  }

  bool operator()(int step, double, const Joints& q, const Joints& v, Joints& tau) noexcept {
    if (step < 0 || static_cast<std::size_t>(step) >= rows_) return false;
    const std::ptrdiff_t row = static_cast<std::ptrdiff_t>(step) * desired_.size();
    for (int j = 0; j < desired_.size(); ++j) {
      desired_[j] = a_[row + j] + kp_[j] * (q_[row + j] - q[j]) + kd_[j] * (v_[row + j] - v[j]);
    }
    return try_inverse_dynamics(*model_, ws_, q, v, desired_, tau) == Status::ok;
  }

 private:
  const ArmDynamics<A>* model_;
  DynamicsWorkspace<A> ws_;
  const double *q_, *v_, *a_;
  std::size_t rows_;
  Joints kp_, kd_, desired_;
};

}  // namespace modalkin
