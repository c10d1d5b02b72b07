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
// curvature configuration nearest it: section_configuration(); constant_curvature_transform() the way there.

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

// The constant-curvature transform of (b, s), base to tip (docs/mathematics.md): what the exact model
// gives at xi = 1, written out here so that reading a tracker needs no model.
template <class Scalar>
Eigen::Transform<Scalar, 3, Eigen::Isometry> constant_curvature_transform(const Eigen::Matrix<Scalar, 2, 1>& b,
                                                                          const Scalar& s) {
  using std::atan2;
  using std::cos;
  using std::hypot;
  using std::sin;
  const Scalar theta = hypot(b[0], b[1]);
  const Scalar phi = theta > Scalar(0) ? Scalar(atan2(b[1], b[0])) : Scalar(0);
  const Scalar c = cos(phi), sn = sin(phi), C = cos(theta), S = sin(theta);
  Eigen::Transform<Scalar, 3, Eigen::Isometry> T = Eigen::Transform<Scalar, 3, Eigen::Isometry>::Identity();
  T.linear() << c * c * C + sn * sn, c * sn * (C - Scalar(1)), c * S, c * sn * (C - Scalar(1)), sn * sn * C + c * c,
      sn * S, -c * S, -sn * S, C;
  const Scalar sin_half = sin(theta / Scalar(2));
  T.translation() = theta > Scalar(1e-8)
      ? Eigen::Matrix<Scalar, 3, 1>((s / theta) * c * Scalar(2) * sin_half * sin_half,
                                    (s / theta) * sn * Scalar(2) * sin_half * sin_half, (s / theta) * S)
      : Eigen::Matrix<Scalar, 3, 1>(s * b[0] / Scalar(2), s * b[1] / Scalar(2), s);
  return T;
}

// The configuration (b, s) of a constant-curvature section whose transform, base to tip, is T:
// b from the tip's z axis (its tilt) and the chord's direction, s from the chord
// |p| = 2 (s / theta) sin(theta / 2). The z axis alone cannot tell a bend theta from 2 pi - theta bent the other way (the same tip
// rotation); the tip position can (it lies below the base plane past 180 degrees), so both are read
// and the one whose tip lies nearer p is returned: bends in [0, 360) degrees. A T that no
// constant-curvature section has (a measurement with noise, a twisted section) still gets its nearest
// reading; `position_residual` and `rotation_residual` say how far the constant-curvature transform of
// (b, s) is from T (m, rad): 0 to rounding for a constant-curvature T. T is section-local: a world-frame
// tracker pose first needs the base and the earlier sections taken off (sensing/shape_sensing.hpp does).
template <class Scalar>
struct SectionFit {
  Eigen::Matrix<Scalar, 2, 1> b;  // rad
  Scalar s;                       // m
  Scalar position_residual;       // m
  Scalar rotation_residual;       // rad
};

namespace detail {
// A reading (b, s) of T with its residuals.
template <class Scalar>
SectionFit<Scalar> section_fit(const Eigen::Transform<Scalar, 3, Eigen::Isometry>& T,
                               const Eigen::Matrix<Scalar, 2, 1>& b, const Scalar& s) {
  using std::atan2;
  const Eigen::Transform<Scalar, 3, Eigen::Isometry> cc = constant_curvature_transform(b, s);
  const Eigen::Matrix<Scalar, 3, 3> E = cc.linear().transpose() * T.linear();
  const Eigen::Matrix<Scalar, 3, 1> v(E(2, 1) - E(1, 2), E(0, 2) - E(2, 0), E(1, 0) - E(0, 1));
  return {b, s, (cc.translation() - T.translation()).norm(),
          atan2(v.norm() / Scalar(2), (E.trace() - Scalar(1)) / Scalar(2))};
}

// The two readings of T: the bend theta in [0, pi] from the tip's z axis and 2 pi - theta bent the
// other way, each with s from the chord, or `length` when it is held (> 0); the one whose tip is
// nearer T's. The bending direction u is read from the z axis's tilt, sin(theta) u, and the chord's
// own, sin(theta / 2) u: their sum is well conditioned at 180 degrees too, where the tilt vanishes
// (past it, the tilt points along -u).
template <class Scalar>
SectionFit<Scalar> read_section(const Eigen::Transform<Scalar, 3, Eigen::Isometry>& T, const Scalar& length) {
  using std::atan2;
  using std::hypot;
  using std::sin;
  const Eigen::Matrix<Scalar, 3, 1> z = T.linear().col(2), p = T.translation();
  const Scalar theta = atan2(hypot(z[0], z[1]), z[2]);  // in [0, pi]
  const Scalar chord = p.norm();
  const Eigen::Matrix<Scalar, 2, 1> tilt(z[0], z[1]);
  const Eigen::Matrix<Scalar, 2, 1> lean =
      chord > Scalar(0) ? Eigen::Matrix<Scalar, 2, 1>(p[0] / chord, p[1] / chord) : Eigen::Matrix<Scalar, 2, 1>::Zero();
  const auto reading = [&](const Scalar& bend, const Eigen::Matrix<Scalar, 2, 1>& direction) {
    const Scalar norm = direction.norm();
    const Eigen::Matrix<Scalar, 2, 1> b =
        norm > Scalar(0) ? Eigen::Matrix<Scalar, 2, 1>(direction * (bend / norm)) : Eigen::Matrix<Scalar, 2, 1>::Zero();
    const Scalar half = bend / Scalar(2);  // s = chord * (bend / 2) / sin(bend / 2), unless held
    const Scalar s = length > Scalar(0)
        ? length
        : chord * (half > Scalar(1e-8) ? Scalar(half / sin(half)) : Scalar(1) + half * half / Scalar(6));
    return section_fit(T, b, s);
  };
  const SectionFit<Scalar> near = reading(theta, tilt + lean);
  if (!(theta > Scalar(1e-8))) return near;  // straight: the far reading, a full loop, has no direction
  const SectionFit<Scalar> far = reading(Scalar(2 * 3.14159265358979323846) - theta, lean - tilt);
  return far.position_residual < near.position_residual ? far : near;
}
}  // namespace detail

template <class Scalar>
SectionFit<Scalar> section_configuration(const Eigen::Transform<Scalar, 3, Eigen::Isometry>& T) {
  return detail::read_section(T, Scalar(0));
}

// The same with the arc length held at `length` (> 0; an inextensible section): only b is read.
template <class Scalar>
SectionFit<Scalar> section_configuration(const Eigen::Transform<Scalar, 3, Eigen::Isometry>& T, const Scalar& length) {
  return detail::read_section(T, length);
}

}  // namespace modalkin
