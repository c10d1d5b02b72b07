#pragma once
// Conversions between the bending vector (configuration.hpp) and the conventional constant-curvature
// coordinates (Webster and Jones 2010): curvature kappa (1/m), bending-plane angle phi (rad, from +x
// towards +y) and arc length ell (m); or the bending angle theta = kappa * ell instead of kappa.
//
// b = kappa * ell * (cos phi, sin phi) is defined everywhere. The way back is not unique at the
// straight pose (kappa = 0, every phi): there it returns phi = 0. Angles come back with kappa >= 0
// and phi in (-pi, pi].

#include <cmath>

#include <Eigen/Core>

namespace modalkin {

template <class Scalar>
struct CurvatureCoordinates {
  Scalar kappa;  // 1/m, >= 0
  Scalar phi;    // rad
  Scalar ell;    // m
};

template <class Scalar>
struct BendCoordinates {
  Scalar theta;  // rad, the bending angle kappa * ell, >= 0
  Scalar phi;    // rad
  Scalar ell;    // m
};

template <class Scalar>
Eigen::Matrix<Scalar, 2, 1> bending_vector(const BendCoordinates<Scalar>& c) {
  using std::cos;
  using std::sin;
  return {c.theta * cos(c.phi), c.theta * sin(c.phi)};
}

template <class Scalar>
Eigen::Matrix<Scalar, 2, 1> bending_vector(const CurvatureCoordinates<Scalar>& c) {
  return bending_vector(BendCoordinates<Scalar>{c.kappa * c.ell, c.phi, c.ell});
}

template <class Scalar>
BendCoordinates<Scalar> bend_coordinates(const Eigen::Matrix<Scalar, 2, 1>& b, const Scalar& ell) {
  using std::atan2;
  using std::hypot;
  const Scalar theta = hypot(b[0], b[1]);
  return {theta, theta > Scalar(0) ? Scalar(atan2(b[1], b[0])) : Scalar(0), ell};
}

// ell must be > 0 (kappa = theta / ell).
template <class Scalar>
CurvatureCoordinates<Scalar> curvature_coordinates(const Eigen::Matrix<Scalar, 2, 1>& b, const Scalar& ell) {
  const BendCoordinates<Scalar> c = bend_coordinates(b, ell);
  return {c.theta / ell, c.phi, ell};
}

}  // namespace modalkin
