#pragma once
// ZXZ Euler angles phi = [alpha, beta, gamma] of eq. (14): R = Rz(alpha) Rx(beta) Rz(gamma).
// The chart is singular at beta = 0 (the straight arm) and beta = pi, where only alpha + gamma
// (or alpha - gamma) is defined: there alpha = 0 and gamma carries the whole rotation, never NaN.
// Use it to state and report orientations; the IK measures orientation error without it.

#include <cmath>

#include <Eigen/Geometry>

namespace modalkin {

template <class Scalar>
Eigen::Matrix<Scalar, 3, 3> rotation_from_zxz(const Eigen::Matrix<Scalar, 3, 1>& angles) {
  using Axis = Eigen::AngleAxis<Scalar>;
  using V = Eigen::Matrix<Scalar, 3, 1>;
  return (Axis(angles[0], V::UnitZ()) * Axis(angles[1], V::UnitX()) * Axis(angles[2], V::UnitZ())).toRotationMatrix();
}

// beta in [0, pi]. Away from the singularity this is eq. (14) as printed.
// A truncated MSF's own rotations are off SO(3) by their truncation error (3e-2 for Modal<11> at 200
// degrees of bend), and the solvers meet them exactly; anything further off is not a rotation.
inline constexpr double kRotationDefect = 0.1;

// True for a finite R with det R > 0 and max |R^T R - I| < kRotationDefect: what the solvers take as a
// target rotation (and the Python zxz_from_rotation as its argument).
template <class Derived>
bool is_rotation(const Eigen::MatrixBase<Derived>& R) {
  using Scalar = typename Derived::Scalar;
  const Eigen::Matrix<Scalar, 3, 3> M = R;
  return M.allFinite() && M.determinant() > Scalar(0) &&
      (M.transpose() * M - Eigen::Matrix<Scalar, 3, 3>::Identity()).cwiseAbs().maxCoeff() < Scalar(kRotationDefect);
}

template <class Derived>
Eigen::Matrix<typename Derived::Scalar, 3, 1> zxz_from_rotation(const Eigen::MatrixBase<Derived>& R) {
  using Scalar = typename Derived::Scalar;
  using std::atan2;
  using std::cos;
  using std::sin;
  using std::sqrt;
  const Scalar sin_beta = sqrt(R(0, 2) * R(0, 2) + R(1, 2) * R(1, 2));
  if (sin_beta <= Scalar(16) * Eigen::NumTraits<Scalar>::epsilon()) {
    if (R(2, 2) > Scalar(0)) return {Scalar(0), atan2(sin_beta, R(2, 2)), atan2(R(1, 0), R(0, 0))};
    return {Scalar(0), atan2(sin_beta, R(2, 2)), atan2(-R(0, 1), R(0, 0))};
  }
  const Scalar alpha = atan2(R(0, 2), -R(1, 2));
  const Scalar beta = atan2(-R(1, 2) * cos(alpha) + R(0, 2) * sin(alpha), R(2, 2));
  const Scalar gamma = atan2(R(2, 0), R(2, 1));
  return {alpha, beta, gamma};
}

}  // namespace modalkin
