#pragma once
// Where a section's actuators (tendons or extensors) sit, and the maps both ways between their
// displacements and the section's configuration (configuration.hpp). Actuator m runs parallel to the
// backbone at angle a_m (from +x towards +y) and radius r_m; for a constant-curvature shape with
// bending vector b and arc length s its length is
//
//   l_m = s - r_m (bx cos a_m + by sin a_m),
//
// and its displacement from the straight section of rest length L is d_m = (s - L) - r_m (...):
// d = A (bx, by, s - L) with row m of A = (-r_m cos a_m, -r_m sin a_m, 1). A pulled tendon (d_m < 0)
// bends the section towards itself; an extended extensor (d_m > 0) away from itself.
//
// n actuators give n equations for 3 unknowns (2 for an inextensible section, s = L): 3 extensors
// are a square map; 4 tendons are over-determined, and an actuator vector no constant-curvature shape
// realises has no exact configuration: `fit` returns the least-squares one and the residual, and
// `configuration_of` throws naming the residual.

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Cholesky>

namespace modalkin {

template <class Scalar>
class ActuatorLayout {
 public:
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using Map = Eigen::Matrix<Scalar, Eigen::Dynamic, 3>;
  using Bending = Eigen::Matrix<Scalar, 2, 1>;

  // Throws std::invalid_argument for fewer than 3 actuators, sizes that differ, non-finite values, a
  // radius <= 0, or angles that do not determine the bending (all on one line through the axis).
  ActuatorLayout(std::vector<Scalar> angles, std::vector<Scalar> radii)
      : angles_(std::move(angles)), radii_(std::move(radii)) {
    if (angles_.size() != radii_.size()) {
      throw std::invalid_argument("modalkin: ActuatorLayout: " + std::to_string(angles_.size()) + " angles but " +
                                  std::to_string(radii_.size()) + " radii");
    }
    if (angles_.size() < 3) {
      throw std::invalid_argument("modalkin: ActuatorLayout: " + std::to_string(angles_.size()) +
                                  " actuators; a section needs at least 3");
    }
    for (std::size_t m = 0; m < angles_.size(); ++m) {
      if (!std::isfinite(double(angles_[m])) || !std::isfinite(double(radii_[m])) || !(radii_[m] > Scalar(0))) {
        std::ostringstream message;
        message << "modalkin: ActuatorLayout: actuator " << m + 1 << ": angle = " << angles_[m]
                << ", radius = " << radii_[m] << " (angle finite, radius finite and > 0)";
        throw std::invalid_argument(message.str());
      }
    }
    // The bending is determined when the (cos a_m, sin a_m) r_m span the plane.
    Eigen::Matrix<Scalar, 2, 2> N = Eigen::Matrix<Scalar, 2, 2>::Zero();
    const Map A = map();
    for (int m = 0; m < size(); ++m) {
      for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j) N(i, j) += A(m, i) * A(m, j);
    }
    if (!(N.determinant() > Scalar(1e-12) * N.trace() * N.trace())) {
      throw std::invalid_argument(
          "modalkin: ActuatorLayout: the actuators lie on one line through the axis; "
          "they cannot tell the bending direction");
    }
  }

  // count actuators at first_angle + 2 pi m / count, all at one radius (3 at 120 degrees is the paper's
  // extensor layout; 4 at 90 degrees the common tendon layout).
  static ActuatorLayout evenly_spaced(int count, const Scalar& radius, const Scalar& first_angle = Scalar(0)) {
    std::vector<Scalar> angles, radii;
    for (int m = 0; m < count; ++m) {
      angles.push_back(first_angle + Scalar(2 * EIGEN_PI * m / count));
      radii.push_back(radius);
    }
    return ActuatorLayout(angles, radii);
  }

  int size() const noexcept { return static_cast<int>(angles_.size()); }
  const std::vector<Scalar>& angles() const noexcept { return angles_; }
  const std::vector<Scalar>& radii() const noexcept { return radii_; }

  // A: d = A (bx, by, s - L).
  Map map() const {
    using std::cos;
    using std::sin;
    Map A(size(), 3);
    for (int m = 0; m < size(); ++m) {
      A(m, 0) = -radii_[m] * cos(angles_[m]);
      A(m, 1) = -radii_[m] * sin(angles_[m]);
      A(m, 2) = Scalar(1);
    }
    return A;
  }

  // Displacements of every actuator for bending b and extension s - L (0 for an inextensible section).
  Vector displacements(const Bending& b, const Scalar& extension = Scalar(0)) const {
    using std::cos;
    using std::sin;
    Vector d(size());
    for (int m = 0; m < size(); ++m) d[m] = extension - radii_[m] * (b[0] * cos(angles_[m]) + b[1] * sin(angles_[m]));
    return d;
  }

  struct Fit {
    Bending b;         // rad
    Scalar extension;  // m: s - L (0 when fitted inextensible)
    Scalar residual;   // m: max_m |d_m - (A x)_m|, 0 for a realisable d (to rounding)
  };

  // The constant-curvature configuration nearest d in the least-squares sense, and how far d is from
  // realisable. extensible = false fixes s = L (tendons on an inextensible backbone).
  Fit fit(const Vector& d, bool extensible) const {
    if (d.size() != size()) {
      throw std::invalid_argument("modalkin: ActuatorLayout::fit: " + std::to_string(d.size()) + " displacements for " +
                                  std::to_string(size()) + " actuators");
    }
    if (!d.allFinite()) throw std::invalid_argument("modalkin: ActuatorLayout::fit: displacements must be finite");
    // The normal equations, 3 x 3 (2 x 2 inextensible), summed by hand: Eigen's dynamic-size products
    // trip GCC 12's AVX-512 -Wmaybe-uninitialized false positive at -march=native.
    const Map A = map();
    Eigen::Matrix<Scalar, 3, 3> N = Eigen::Matrix<Scalar, 3, 3>::Zero();
    Eigen::Matrix<Scalar, 3, 1> rhs = Eigen::Matrix<Scalar, 3, 1>::Zero();
    for (int m = 0; m < size(); ++m) {
      for (int i = 0; i < 3; ++i) {
        rhs[i] += A(m, i) * d[m];
        for (int j = 0; j < 3; ++j) N(i, j) += A(m, i) * A(m, j);
      }
    }
    Eigen::Matrix<Scalar, 3, 1> x = Eigen::Matrix<Scalar, 3, 1>::Zero();
    if (extensible) {
      x = N.ldlt().solve(rhs);
    } else {
      x.template head<2>() = N.template topLeftCorner<2, 2>().ldlt().solve(rhs.template head<2>());
    }
    Scalar residual(0);
    for (int m = 0; m < size(); ++m) {
      using std::abs;
      const Scalar misfit = abs(A(m, 0) * x[0] + A(m, 1) * x[1] + A(m, 2) * x[2] - d[m]);
      if (misfit > residual) residual = misfit;
    }
    return {x.template head<2>(), x[2], residual};
  }

  // The same, but throws std::invalid_argument when no constant-curvature shape realises d within
  // `tolerance` metres (an over-determined layout: 4 tendons must satisfy d1 + d3 = d2 + d4).
  Fit configuration_of(const Vector& d, bool extensible, const Scalar& tolerance = Scalar(1e-9)) const {
    const Fit f = fit(d, extensible);
    if (!(f.residual <= tolerance)) {
      std::ostringstream message;
      message << "modalkin: ActuatorLayout: these " << size() << " displacements are not realised by any "
              << (extensible ? "" : "inextensible ") << "constant-curvature shape (residual " << f.residual
              << " m > tolerance " << tolerance << " m)";
      throw std::invalid_argument(message.str());
    }
    return f;
  }

 private:
  std::vector<Scalar> angles_;
  std::vector<Scalar> radii_;
};

}  // namespace modalkin
