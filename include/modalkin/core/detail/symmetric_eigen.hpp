#pragma once
// Eigenvalues and eigenvectors of a small symmetric matrix by cyclic Jacobi rotations, in place and
// allocation-free (Eigen's SelfAdjointEigenSolver allocates a Householder workspace on every compute).
// Jacobi is also the accurate one for the small eigenvalues a covariance is made of.

#include <cmath>

namespace modalkin::detail {

// A (symmetric) is overwritten: its diagonal ends as the eigenvalues, copied to `values`; the columns
// of `vectors` are the eigenvectors.
template <class Matrix, class Vector>
void symmetric_eigen(Matrix& A, Vector& values, Matrix& vectors) noexcept {
  using Scalar = typename Matrix::Scalar;
  using std::abs;
  using std::sqrt;
  const int n = static_cast<int>(A.rows());
  vectors.setIdentity();
  const Scalar scale = A.squaredNorm();
  for (int sweep = 0; sweep < 60; ++sweep) {
    Scalar off(0);
    for (int p = 0; p < n; ++p) {
      for (int q = p + 1; q < n; ++q) off += A(p, q) * A(p, q);
    }
    if (!(off > Scalar(1e-32) * scale)) break;
    for (int p = 0; p < n; ++p) {
      for (int q = p + 1; q < n; ++q) {
        if (A(p, q) == Scalar(0)) continue;
        const Scalar theta = (A(q, q) - A(p, p)) / (Scalar(2) * A(p, q));
        const Scalar t = (theta >= Scalar(0) ? Scalar(1) : Scalar(-1)) / (abs(theta) + sqrt(theta * theta + Scalar(1)));
        const Scalar c = Scalar(1) / sqrt(t * t + Scalar(1)), s = t * c;
        for (int k = 0; k < n; ++k) {  // A <- A P, then P^T A, and V <- V P
          const Scalar kp = A(k, p), kq = A(k, q);
          A(k, p) = c * kp - s * kq;
          A(k, q) = s * kp + c * kq;
        }
        for (int k = 0; k < n; ++k) {
          const Scalar pk = A(p, k), qk = A(q, k);
          A(p, k) = c * pk - s * qk;
          A(q, k) = s * pk + c * qk;
        }
        for (int k = 0; k < n; ++k) {
          const Scalar kp = vectors(k, p), kq = vectors(k, q);
          vectors(k, p) = c * kp - s * kq;
          vectors(k, q) = s * kp + c * kq;
        }
      }
    }
  }
  for (int i = 0; i < n; ++i) values[i] = A(i, i);
}

}  // namespace modalkin::detail
