#pragma once
// The arm's products of frames, written for the machine: a frame is four columns of four (Eigen's
// Isometry layout), so right-multiplying by a section's transform is twelve whole-column multiply-adds;
// the section's transform stays twelve scalars in registers (docs/implementation_notes.md).

#include <type_traits>

#include <Eigen/Core>

#include "modalkin/core/section_elements.hpp"

namespace modalkin::detail {

template <class Scalar>
using Frame = Eigen::Matrix<Scalar, 4, 4>;  // column-major: rotation columns 0-2, translation column 3

// A section's transform [R p; 0 1], or the derivative of one [dR dp; 0 0]: R column-major in r.
template <class Scalar>
struct LocalTransform {
  Scalar r[9];
  Scalar p[3];

  // From the nine distinct elements (eq. 6, section_elements.hpp), or one column of their partials.
  template <class Elements>
  static LocalTransform from_elements(const Elements& e) noexcept {
    return {{e[kR11], e[kR12], -e[kR13], e[kR12], e[kR22], -e[kR23], e[kR13], e[kR23], e[kR33]},
            {e[kPx], e[kPy], e[kPz]}};
  }
};

// T <- T [R p; 0 1]
template <class Scalar>
inline void right_multiply(Frame<Scalar>& T, const LocalTransform<Scalar>& L) noexcept {
  using Column = Eigen::Matrix<Scalar, 4, 1>;
  const Column a0 = T.col(0), a1 = T.col(1), a2 = T.col(2);
  T.col(3) += a0 * L.p[0] + a1 * L.p[1] + a2 * L.p[2];
  T.col(0) = a0 * L.r[0] + a1 * L.r[1] + a2 * L.r[2];
  T.col(1) = a0 * L.r[3] + a1 * L.r[4] + a2 * L.r[5];
  T.col(2) = a0 * L.r[6] + a1 * L.r[7] + a2 * L.r[8];
}

// out = T [dR dp; 0 0]: the derivative of T L through a derivative of L alone.
template <class Scalar>
inline void times_derivative(const Frame<Scalar>& T, const LocalTransform<Scalar>& dL, Frame<Scalar>& out) noexcept {
  using Column = Eigen::Matrix<Scalar, 4, 1>;
  const Column a0 = T.col(0), a1 = T.col(1), a2 = T.col(2);
  out.col(0) = a0 * dL.r[0] + a1 * dL.r[1] + a2 * dL.r[2];
  out.col(1) = a0 * dL.r[3] + a1 * dL.r[4] + a2 * dL.r[5];
  out.col(2) = a0 * dL.r[6] + a1 * dL.r[7] + a2 * dL.r[8];
  out.col(3) = a0 * dL.p[0] + a1 * dL.p[1] + a2 * dL.p[2];
}

// The angular velocity of a rotation Theta moving by D = dTheta/dq (eq. 16): the vee of the skew part
// of D Theta^T, (D Theta^T)(a, b) = sum_c D(a, c) Theta(b, c). d(a, c) and t(a, c) read the entries of
// D and Theta (a scalar or a lane type): the scalar Jacobian and the batch kernels share this formula.
template <class DEntry, class ThetaEntry>
auto angular_velocity(const DEntry& d, const ThetaEntry& t) noexcept {
  using Value = std::decay_t<decltype(d(0, 0))>;  // a plain scalar or lane type, never an expression
  const auto product = [&](int a, int b) -> Value { return d(a, 0) * t(b, 0) + d(a, 1) * t(b, 1) + d(a, 2) * t(b, 2); };
  const Value half(0.5);
  struct Omega {
    Value x, y, z;
  };
  return Omega{(product(2, 1) - product(1, 2)) * half, (product(0, 2) - product(2, 0)) * half,
               (product(1, 0) - product(0, 1)) * half};
}

}  // namespace modalkin::detail
