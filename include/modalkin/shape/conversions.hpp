#pragma once
// Conversions between the bending vector (configuration.hpp) and the conventional constant-curvature
// coordinates (Webster and Jones 2010): curvature kappa (1/m), bending-plane angle phi (rad, from +x
// towards +y) and arc length ell (m); or the bending angle theta = kappa * ell instead of kappa.
//
// b = kappa * ell * (cos phi, sin phi) is defined everywhere. The way back is not unique at the
// straight pose (kappa = 0, every phi): there it returns phi = 0. Angles come back with kappa >= 0
// and phi in (-pi, pi].
//
// And from a measured section transform (a tracker at each section's tip, say) to the constant-
// curvature configuration nearest it: section_configuration().

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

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

// The configuration (b, s) of a constant-curvature section whose transform, base to tip, is T:
// b from the tip's z axis (its tilt and direction), s from the chord |p| = 2 (s / theta) sin(theta / 2).
// Defined for bends below 180 degrees (the z axis alone cannot tell theta from 2 pi - theta). A T
// that no constant-curvature section has (a measurement with noise, a twisted section) still gets
// its nearest reading; `position_residual` and `rotation_residual` say how far the constant-curvature
// transform of (b, s) is from T (m, rad): 0 to rounding for a constant-curvature T.
template <class Scalar>
struct SectionFit {
  Eigen::Matrix<Scalar, 2, 1> b;  // rad
  Scalar s;                       // m
  Scalar position_residual;       // m
  Scalar rotation_residual;       // rad
};

template <class Scalar>
SectionFit<Scalar> section_configuration(const Eigen::Transform<Scalar, 3, Eigen::Isometry>& T) {
  using std::atan2;
  using std::cos;
  using std::hypot;
  using std::sin;
  const Eigen::Matrix<Scalar, 3, 1> z = T.linear().col(2), p = T.translation();
  const Scalar tilt = hypot(z[0], z[1]);                                                            // sin theta
  const Scalar theta = atan2(tilt, z[2]);                                                           // in [0, pi]
  const Scalar ratio = tilt > Scalar(1e-8) ? theta / tilt : Scalar(1) + theta * theta / Scalar(6);  // theta / sin theta
  const Eigen::Matrix<Scalar, 2, 1> b(ratio * z[0], ratio * z[1]);
  const Scalar half = theta / Scalar(2);
  const Scalar half_ratio = half > Scalar(1e-8) ? half / sin(half) : Scalar(1) + half * half / Scalar(6);
  const Scalar s = p.norm() * half_ratio;
  // The constant-curvature transform of (b, s) (docs/mathematics.md), to measure the residuals.
  const Scalar phi = theta > Scalar(0) ? atan2(b[1], b[0]) : Scalar(0);
  const Scalar c = cos(phi), sn = sin(phi), C = cos(theta), S = sin(theta);
  Eigen::Matrix<Scalar, 3, 3> R;
  R << c * c * C + sn * sn, c * sn * (C - Scalar(1)), c * S, c * sn * (C - Scalar(1)), sn * sn * C + c * c, sn * S,
      -c * S, -sn * S, C;
  const Scalar sin_half = sin(half);
  const Scalar reach = theta > Scalar(1e-8) ? s / theta : Scalar(0);  // radius of curvature, or 0 when straight
  const Eigen::Matrix<Scalar, 3, 1> p_cc = theta > Scalar(1e-8)
      ? Eigen::Matrix<Scalar, 3, 1>(reach * c * Scalar(2) * sin_half * sin_half,
                                    reach * sn * Scalar(2) * sin_half * sin_half, reach * S)
      : Eigen::Matrix<Scalar, 3, 1>(s * b[0] / Scalar(2), s * b[1] / Scalar(2), s);
  const Eigen::Matrix<Scalar, 3, 3> E = R.transpose() * T.linear();
  const Eigen::Matrix<Scalar, 3, 1> v(E(2, 1) - E(1, 2), E(0, 2) - E(2, 0), E(1, 0) - E(0, 1));
  return {b, s, (p_cc - p).norm(), atan2(v.norm() / Scalar(2), (E.trace() - Scalar(1)) / Scalar(2))};
}

}  // namespace modalkin
