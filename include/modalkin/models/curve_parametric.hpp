#pragma once
// The paper's baseline: curve parameters of eq. (2) and the transform of eq. (3), as printed.
// Singular at the straight pose l1 = l2 = l3 (u = 0, b = 0): lambda is infinite, phi is zero and the
// position elements are inf * 0 = NaN, exactly as section 2.3 describes. Kept for comparison only.

#include <cmath>

#include "modalkin/models/model.hpp"

namespace modalkin {

struct CurveParametric {
  static constexpr const char* name() { return "cp"; }
  static constexpr bool singularity_free = false;  // NaN at l1 = l2 = l3, by design
  static constexpr bool evaluates_on_lanes = false;

  // Curve parameters {lambda, phi, theta} of eq. (2) from an extensor section's rest_length and radius
  // (its parameters, kinds/section_parameters.hpp) and actuator lengths; theta by quadrant (atan2).
  template <class Parameters, class Scalar>
  static Vector3<Scalar> curve_parameters(const Parameters& s, const Vector3<Scalar>& q) {
    using std::atan2;
    using std::sqrt;
    const Scalar u = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] - q[0] * q[1] - q[0] * q[2] - q[1] * q[2]);
    const Scalar lambda = (Scalar(3) * s.rest_length + q[0] + q[1] + q[2]) * s.radius / (Scalar(2) * u);
    const Scalar phi = Scalar(2) * u / (Scalar(3) * s.radius);
    const Scalar theta = atan2(Scalar(std::sqrt(3.0)) * (q[2] - q[1]), q[1] + q[2] - Scalar(2) * q[0]);
    return Vector3<Scalar>(lambda, phi, theta);
  }

  // In configuration coordinates (the same transform: phi = |b|, theta = atan2(by, bx), lambda = s / phi).
  template <class Scalar>
  static void evaluate(const Configuration<Scalar>& c, const Scalar& xi, ElementVector<Scalar>& e) noexcept {
    const Curve<Scalar> p = parameters(c, xi);
    elements(p, e);
  }

  template <class Scalar, int Dof>
  static void evaluate(const Configuration<Scalar>& c, const Scalar& xi, ElementVector<Scalar>& e,
                       const ConfigurationJacobian<Scalar, Dof>& dc, ElementPartials<Scalar, Dof>& de) noexcept {
    const Curve<Scalar> p = parameters(c, xi);
    elements(p, e);
    // Chain rule through (lambda, phi, theta): every term divides by phi, hence the singularity.
    for (int m = 0; m < dc.cols(); ++m) {
      const Scalar dphi = (c.bx * dc(0, m) + c.by * dc(1, m)) / p.phi;
      const Scalar dtheta = (c.bx * dc(1, m) - c.by * dc(0, m)) / (p.phi * p.phi);
      const Scalar dlambda = (dc(2, m) + dc(3, m)) / p.phi - p.lambda * dphi / p.phi;
      const Scalar dt = xi * dphi;
      const Scalar &ct = p.ct, &st = p.st, &C = p.C, &Sn = p.Sn, &lambda = p.lambda;
      de(kR11, m) = Scalar(2) * ct * st * dtheta * (Scalar(1) - C) - ct * ct * Sn * dt;
      de(kR12, m) = (ct * ct - st * st) * dtheta * (C - Scalar(1)) - ct * st * Sn * dt;
      de(kR13, m) = -st * dtheta * Sn + ct * C * dt;
      de(kR22, m) = -Scalar(2) * ct * st * dtheta * (Scalar(1) - C) - st * st * Sn * dt;
      de(kR23, m) = ct * dtheta * Sn + st * C * dt;
      de(kR33, m) = -Sn * dt;
      de(kPx, m) = dlambda * ct * (Scalar(1) - C) - lambda * st * dtheta * (Scalar(1) - C) + lambda * ct * Sn * dt;
      de(kPy, m) = dlambda * st * (Scalar(1) - C) + lambda * ct * dtheta * (Scalar(1) - C) + lambda * st * Sn * dt;
      de(kPz, m) = dlambda * Sn + lambda * C * dt;
    }
  }

 private:
  template <class Scalar>
  struct Curve {
    Scalar lambda, phi, ct, st, C, Sn;
  };

  template <class Scalar>
  static Curve<Scalar> parameters(const Configuration<Scalar>& c, const Scalar& xi) noexcept {
    using std::atan2;
    using std::cos;
    using std::sin;
    using std::sqrt;
    const Scalar phi = sqrt(c.bx * c.bx + c.by * c.by);
    const Scalar theta = atan2(c.by, c.bx);
    return {c.arc_length() / phi, phi, cos(theta), sin(theta), cos(xi * phi), sin(xi * phi)};
  }

  template <class Scalar>
  static void elements(const Curve<Scalar>& p, ElementVector<Scalar>& e) noexcept {
    const Scalar &ct = p.ct, &st = p.st, &C = p.C, &Sn = p.Sn;
    e[kR11] = ct * ct * C + st * st;
    e[kR12] = ct * st * (C - Scalar(1));
    e[kR13] = ct * Sn;
    e[kR22] = st * st * C + ct * ct;
    e[kR23] = st * Sn;
    e[kR33] = C;
    e[kPx] = p.lambda * ct * (Scalar(1) - C);
    e[kPy] = p.lambda * st * (Scalar(1) - C);
    e[kPz] = p.lambda * Sn;
  }
};

}  // namespace modalkin
