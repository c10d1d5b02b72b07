#pragma once
// Scratch for shape sensing (sensing/shape_sensing.hpp): made once for an arm, so that reading a
// tracker's frames at its rate allocates nothing for any section count.

#include <type_traits>
#include <utility>

#include <Eigen/Cholesky>

#include "modalkin/arm/arm_traits.hpp"
#include "modalkin/kinematics/workspace.hpp"

namespace modalkin {

template <class A>
class SensingWorkspace {
 public:
  using Chain = std::decay_t<decltype(chain_of(std::declval<const A&>()))>;
  using Scalar = typename A::Scalar;
  using Joints = typename Chain::Joints;
  using Normal = Eigen::Matrix<Scalar, Chain::kJoints, Chain::kJoints>;

  SensingWorkspace() = default;  // for a compile-time section count
  explicit SensingWorkspace(const A& arm) { resize(chain_of(arm)); }

  bool fits(const A& arm) const noexcept {
    return kinematics.fits(chain_of(arm)) && q.size() == chain_of(arm).num_joints();
  }

  Workspace<Chain> kinematics;
  typename Chain::Jacobian J;                     // one observation's Jacobian
  Eigen::Matrix<Scalar, 3, Chain::kJoints> rows;  // three of its whitened residual rows
  Joints q, trial, best, gradient, trial_gradient, step;
  Eigen::Matrix<bool, Chain::kJoints, 1> unobserved;  // chain joints with a part in a direction the markers miss
  Normal normal, trial_normal, damped;
  Eigen::LDLT<Normal> solver;
  Normal eigenvectors;  // of the normal matrix at the estimate
  Joints eigenvalues;

 private:
  void resize(const Chain& chain) {
    const int n = chain.num_joints();
    // A compile-time section count's workspace is sized already: moving a fresh one in would copy its
    // unwritten scratch (GCC 12 at -O3 says so, -Werror or not, in a user's unit).
    if constexpr (Chain::kSections == Eigen::Dynamic) kinematics = Workspace<Chain>(chain);
    J.resize(6, n);
    rows.resize(3, n);
    unobserved.resize(n);
    for (Joints* v : {&q, &trial, &best, &gradient, &trial_gradient, &step, &eigenvalues}) v->resize(n);
    for (Normal* m : {&normal, &trial_normal, &damped, &eigenvectors}) m->resize(n, n);
    damped.setIdentity();  // sizes the solver's storage once (and sets its state: Eigen's LDLT(n) leaves it unset)
    solver.compute(damped);
  }
};

}  // namespace modalkin
