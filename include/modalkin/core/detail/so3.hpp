#pragma once
// The few SO(3) helpers the fits need (sensing/, calibration/): the cross-product matrix, the log of a
// rotation as a rotation vector, its exponential, and the inverse of SO(3)'s left Jacobian.

#include <cmath>

#include <Eigen/Geometry>

namespace modalkin::detail {

template <class Scalar>
Eigen::Matrix<Scalar, 3, 3> skew(const Eigen::Matrix<Scalar, 3, 1>& v) {
  Eigen::Matrix<Scalar, 3, 3> S;
  S << Scalar(0), -v[2], v[1], v[2], Scalar(0), -v[0], -v[1], v[0], Scalar(0);
  return S;
}

// Log of a rotation as a rotation vector, through the quaternion (accurate near 0 and pi alike).
template <class Scalar>
Eigen::Matrix<Scalar, 3, 1> rotation_log(const Eigen::Matrix<Scalar, 3, 3>& R) {
  using std::atan2;
  Eigen::Quaternion<Scalar> quaternion(R);
  if (quaternion.w() < Scalar(0)) quaternion.coeffs() = -quaternion.coeffs();
  const Scalar half_sine = quaternion.vec().norm();
  const Scalar angle = Scalar(2) * atan2(half_sine, quaternion.w());
  return quaternion.vec() * (half_sine > Scalar(0) ? Scalar(angle / half_sine) : Scalar(2));
}

// Exp of a rotation vector, R = I + a [v]x + c [v]x^2 (Rodrigues), with a and c from their series in
// t^2 = |v|^2 near 0: smooth there for an autodiff scalar, which sqrt(t^2) at t = 0 is not.
template <class Scalar>
Eigen::Matrix<Scalar, 3, 3> rotation_exp(const Eigen::Matrix<Scalar, 3, 1>& v) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const Scalar t2 = v.squaredNorm();
  Scalar a, c;
  if (t2 < Scalar(1e-6)) {  // the next terms, t^6 / 5040 and t^6 / 40320, are below 1e-21
    a = Scalar(1) - t2 / Scalar(6) + t2 * t2 / Scalar(120);
    c = Scalar(0.5) - t2 / Scalar(24) + t2 * t2 / Scalar(720);
  } else {
    const Scalar t = sqrt(t2);
    a = sin(t) / t;
    c = (Scalar(1) - cos(t)) / t2;
  }
  const Eigen::Matrix<Scalar, 3, 3> V = skew(v);
  return Eigen::Matrix<Scalar, 3, 3>::Identity() + a * V + c * V * V;
}

// Jl^-1(e) = I - [e]x / 2 + (1 / t^2 - (1 + cos t) / (2 t sin t)) [e]x^2, t = |e|.
template <class Scalar>
Eigen::Matrix<Scalar, 3, 3> inverse_left_jacobian(const Eigen::Matrix<Scalar, 3, 1>& e) {
  using std::cos;
  using std::sin;
  const Scalar t = e.norm();
  const Scalar c = t < Scalar(1e-4) ? Scalar(1) / Scalar(12) + t * t / Scalar(720)
                                    : Scalar(1) / (t * t) - (Scalar(1) + cos(t)) / (Scalar(2) * t * sin(t));
  const Eigen::Matrix<Scalar, 3, 3> E = skew(e);
  return Eigen::Matrix<Scalar, 3, 3>::Identity() - E / Scalar(2) + c * E * E;
}

}  // namespace modalkin::detail
