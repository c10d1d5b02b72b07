#pragma once
// The disk |b| <= max_bend of the configuration-space kinds: projection (radial), its Jacobian and
// the active set on the circle. Shared by kinds/extensible_bending.hpp and kinds/inextensible_bending.hpp.

#include <cmath>
#include <limits>

#include <Eigen/Core>

namespace modalkin::detail {

// b (the first two entries of q) onto the disk; J's top-left 2x2 block receives d project / db.
template <class Scalar, class Joints, class Square>
void project_to_disk(const Scalar& max_bend, Joints& q, Square* jacobian) noexcept {
  using std::sqrt;
  const Scalar norm2 = q[0] * q[0] + q[1] * q[1];
  if (!(norm2 > max_bend * max_bend)) return;
  const Scalar norm = sqrt(norm2), scale = max_bend / norm;
  if (jacobian != nullptr) {  // d(max_bend b / |b|)/db = (max_bend / |b|) (I - n n^T)
    const Scalar nx = q[0] / norm, ny = q[1] / norm;
    (*jacobian)(0, 0) = scale * (Scalar(1) - nx * nx);
    (*jacobian)(0, 1) = -scale * nx * ny;
    (*jacobian)(1, 0) = -scale * nx * ny;
    (*jacobian)(1, 1) = scale * (Scalar(1) - ny * ny);
  }
  q[0] *= scale;
  q[1] *= scale;
  // Rounding may leave |q| an ulp outside; the result must satisfy the kinds' feasible() exactly.
  for (int i = 0; i < 4 && q[0] * q[0] + q[1] * q[1] > max_bend * max_bend; ++i) {
    q[0] *= Scalar(1 - 4 * std::numeric_limits<double>::epsilon());
    q[1] *= Scalar(1 - 4 * std::numeric_limits<double>::epsilon());
  }
}

// On the circle (to 1e-12) with the descent pointing out of the disk: only the tangent is free.
template <class Scalar, class Joints, class Square>
void hold_on_circle(const Scalar& max_bend, const Joints& q, const Joints& descent, Square& P) noexcept {
  using std::sqrt;
  const Scalar norm2 = q[0] * q[0] + q[1] * q[1];
  if (!(norm2 >= max_bend * max_bend * Scalar(1 - 2e-12)) || !(norm2 > Scalar(0))) return;
  const Scalar norm = sqrt(norm2), nx = q[0] / norm, ny = q[1] / norm;
  if (!(nx * descent[0] + ny * descent[1] > Scalar(0))) return;
  P(0, 0) = Scalar(1) - nx * nx;
  P(0, 1) = -nx * ny;
  P(1, 0) = -nx * ny;
  P(1, 1) = Scalar(1) - ny * ny;
}

}  // namespace modalkin::detail
