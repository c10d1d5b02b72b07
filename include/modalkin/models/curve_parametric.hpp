#pragma once
// The paper's baseline: curve parameters of eq. (2) and the transform of eq. (3), as printed.
// Singular at the straight pose l1 = l2 = l3 (u = 0): lambda is infinite, phi is zero and the
// position elements are inf * 0 = NaN, exactly as section 2.3 describes. Kept for comparison only.

#include <cmath>

#include "modalkin/section_elements.hpp"
#include "modalkin/section_parameters.hpp"

namespace modalkin {

struct CurveParametric {
  static constexpr const char* name() { return "cp"; }
  static constexpr bool singularity_free = false;  // NaN at l1 = l2 = l3, by design

  // Curve parameters {lambda, phi, theta} of eq. (2); theta by quadrant (atan2).
  template <class Scalar>
  static Vector3<Scalar> curve_parameters(const SectionParameters<Scalar>& s, const Vector3<Scalar>& q) {
    using std::atan2;
    using std::sqrt;
    const Scalar u = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] - q[0] * q[1] - q[0] * q[2] - q[1] * q[2]);
    const Scalar lambda = (Scalar(3) * s.rest_length + q[0] + q[1] + q[2]) * s.radius / (Scalar(2) * u);
    const Scalar phi = Scalar(2) * u / (Scalar(3) * s.radius);
    const Scalar theta = atan2(Scalar(std::sqrt(3.0)) * (q[2] - q[1]), q[1] + q[2] - Scalar(2) * q[0]);
    return Vector3<Scalar>(lambda, phi, theta);
  }

  template <class Scalar>
  static void evaluate(const SectionParameters<Scalar>& s, const Vector3<Scalar>& q, const Scalar& xi,
                       ElementVector<Scalar>& e, ElementPartials<Scalar>* de = nullptr) noexcept {
    using std::cos;
    using std::sin;
    using std::sqrt;
    const Scalar sigma = q[0] + q[1] + q[2];
    const Scalar u = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] - q[0] * q[1] - q[0] * q[2] - q[1] * q[2]);
    const Scalar lambda = (Scalar(3) * s.rest_length + sigma) * s.radius / (Scalar(2) * u);
    const Scalar phi = Scalar(2) * u / (Scalar(3) * s.radius);
    const Scalar X = q[1] + q[2] - Scalar(2) * q[0];
    const Scalar Y = Scalar(std::sqrt(3.0)) * (q[2] - q[1]);
    using std::atan2;
    const Scalar theta = atan2(Y, X);
    const Scalar ct = cos(theta), st = sin(theta);
    const Scalar C = cos(xi * phi), Sn = sin(xi * phi);

    e[kR11] = ct * ct * C + st * st;
    e[kR12] = ct * st * (C - Scalar(1));
    e[kR13] = ct * Sn;
    e[kR22] = st * st * C + ct * ct;
    e[kR23] = st * Sn;
    e[kR33] = C;
    e[kPx] = lambda * ct * (Scalar(1) - C);
    e[kPy] = lambda * st * (Scalar(1) - C);
    e[kPz] = lambda * Sn;
    if (de == nullptr) return;

    // Chain rule through (lambda, phi, theta): every term divides by u, hence the singularity.
    const Scalar du2[3] = {Scalar(2) * q[0] - q[1] - q[2], Scalar(2) * q[1] - q[0] - q[2],
                           Scalar(2) * q[2] - q[0] - q[1]};
    const Scalar dX[3] = {Scalar(-2), Scalar(1), Scalar(1)};
    const Scalar dY[3] = {Scalar(0), -Scalar(std::sqrt(3.0)), Scalar(std::sqrt(3.0))};
    for (int m = 0; m < 3; ++m) {
      const Scalar du = du2[m] / (Scalar(2) * u);
      const Scalar dt = xi * Scalar(2) * du / (Scalar(3) * s.radius);
      const Scalar dlambda = s.radius / (Scalar(2) * u) - lambda * du / u;
      const Scalar dtheta = (X * dY[m] - Y * dX[m]) / (X * X + Y * Y);
      auto d = de->col(m);
      d[kR11] = Scalar(2) * ct * st * dtheta * (Scalar(1) - C) - ct * ct * Sn * dt;
      d[kR12] = (ct * ct - st * st) * dtheta * (C - Scalar(1)) - ct * st * Sn * dt;
      d[kR13] = -st * dtheta * Sn + ct * C * dt;
      d[kR22] = -Scalar(2) * ct * st * dtheta * (Scalar(1) - C) - st * st * Sn * dt;
      d[kR23] = ct * dtheta * Sn + st * C * dt;
      d[kR33] = -Sn * dt;
      d[kPx] = dlambda * ct * (Scalar(1) - C) - lambda * st * dtheta * (Scalar(1) - C) + lambda * ct * Sn * dt;
      d[kPy] = dlambda * st * (Scalar(1) - C) + lambda * ct * dtheta * (Scalar(1) - C) + lambda * st * Sn * dt;
      d[kPz] = dlambda * Sn + lambda * C * dt;
    }
  }
};

}  // namespace modalkin
