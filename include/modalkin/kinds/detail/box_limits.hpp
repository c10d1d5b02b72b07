#pragma once
// The box of joint limits [lower, upper] (per joint): projection (clamping), its Jacobian and the
// active set. Shared by the kinds whose feasible set is a box, and by the length interval of
// kinds/extensible_bending.hpp (its active set).

#include <Eigen/Core>

namespace modalkin::detail {

// q[m] for m in [first, first + count) clamped into [lower, upper]; J's diagonal entry of a clamped
// coordinate becomes 0 (J is the identity there otherwise).
template <class Scalar, class Joints, class Square>
void project_to_box(const Scalar& lower, const Scalar& upper, Joints& q, Square* jacobian, int first,
                    int count) noexcept {
  for (int m = first; m < first + count; ++m) {
    if (!(q[m] >= lower) || !(q[m] <= upper)) {
      q[m] = q[m] < lower ? lower : upper;
      if (jacobian != nullptr) (*jacobian)(m, m) = Scalar(0);
    }
  }
}

// A coordinate on a bound whose descent points outward is held: P's diagonal entry becomes 0.
template <class Scalar, class Joints, class Square>
void hold_in_box(const Scalar& lower, const Scalar& upper, const Joints& q, const Joints& descent, Square& P, int first,
                 int count) noexcept {
  for (int m = first; m < first + count; ++m) {
    if ((q[m] <= lower && descent[m] < Scalar(0)) || (q[m] >= upper && descent[m] > Scalar(0))) P(m, m) = Scalar(0);
  }
}

}  // namespace modalkin::detail
