#pragma once
// The nine distinct elements of a section transform (eq. 6) and their partial derivatives: the
// small interface every section model fills, and the only thing the arm reads from a model.

#include <Eigen/Core>

namespace modalkin {

// Index of each distinct element; R21 = R12, R31 = -R13, R32 = -R23 (section 3.1).
enum Element : int { kR11, kR12, kR13, kR22, kR23, kR33, kPx, kPy, kPz };

template <class Scalar>
using ElementVector = Eigen::Matrix<Scalar, 9, 1>;
// Column m: d/dq_m, the m-th joint variable of the section (d/dl_(m+1) for the paper's extensors).
template <class Scalar, int Dof = 3>
using ElementPartials = Eigen::Matrix<Scalar, 9, Dof>;

template <class Scalar>
using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
template <class Scalar>
using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;

// Rotation from the nine elements (or from one column of their partials: the map is linear).
template <class Derived>
Matrix3<typename Derived::Scalar> rotation_from_elements(const Eigen::MatrixBase<Derived>& e) {
  Matrix3<typename Derived::Scalar> R;
  R << e[kR11], e[kR12], e[kR13], e[kR12], e[kR22], e[kR23], -e[kR13], -e[kR23], e[kR33];
  return R;
}

template <class Derived>
Vector3<typename Derived::Scalar> translation_from_elements(const Eigen::MatrixBase<Derived>& e) {
  return Vector3<typename Derived::Scalar>(e[kPx], e[kPy], e[kPz]);
}

}  // namespace modalkin
