#pragma once
// A joint offset T^J prepared for the hot path: most arms offset adjacent sections by a rotation
// about the section axis (the prototype: Rz(pi/3)), and right-multiplying by Rz mixes two columns
// (12 products) where a general rotation costs 27. Identity offsets cost nothing.

#include <cmath>
#include <type_traits>

#include <Eigen/Geometry>

#include "modalkin/core/detail/frame_product.hpp"

namespace modalkin::detail {

template <class Scalar>
class JointOffset {
 public:
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;

  JointOffset() = default;
  explicit JointOffset(const Eigen::Transform<Scalar, 3, Eigen::Isometry>& T)
      : rotation_(T.linear()), translation_(T.translation()) {
    // A scalar with derivatives (AutoDiff, for calibration/) is not an identity or a z-rotation by its
    // value alone: its derivatives must go through the general product.
    if constexpr (!std::is_arithmetic_v<Scalar>) {
      has_translation_ = true;
      kind_ = Kind::general;
      return;
    }
    has_translation_ = !translation_.isZero(Scalar(0));
    const bool about_z = rotation_(2, 2) == Scalar(1) && rotation_(0, 2) == Scalar(0) && rotation_(1, 2) == Scalar(0) &&
        rotation_(2, 0) == Scalar(0) && rotation_(2, 1) == Scalar(0);
    kind_ = rotation_.isIdentity(Scalar(0)) ? Kind::identity : (about_z ? Kind::about_z : Kind::general);
  }

  bool is_identity() const noexcept { return kind_ == Kind::identity && !has_translation_; }
  bool has_translation() const noexcept { return has_translation_; }
  const Vector3& translation() const noexcept { return translation_; }

  // A <- A R_J
  void right_multiply(Matrix3& A) const noexcept {
    if (kind_ == Kind::identity) return;
    if (kind_ == Kind::about_z) {
      const Scalar c = rotation_(0, 0), s = rotation_(1, 0);
      for (int i = 0; i < 3; ++i) {
        const Scalar a0 = A(i, 0), a1 = A(i, 1);
        A(i, 0) = c * a0 + s * a1;
        A(i, 1) = c * a1 - s * a0;
      }
      return;
    }
    A = (A * rotation_).eval();
  }

  // L <- L T^J for a section's transform or its derivative ([dR dp; 0 0] T^J = [dR R_J, dp + dR t_J]).
  // Local: LocalTransform<Scalar>, or its lane form (batch/detail/lane_frames.hpp): anything with r[9] and p[3].
  template <class Local>
  void right_multiply(Local& L) const noexcept {
    using Value = std::decay_t<decltype(L.r[0])>;  // Scalar, or a lane type
    if (has_translation_) {
      for (int i = 0; i < 3; ++i) {
        L.p[i] += L.r[i] * translation_[0] + L.r[3 + i] * translation_[1] + L.r[6 + i] * translation_[2];
      }
    }
    if (kind_ == Kind::identity) return;
    // Row by row, in place: the scalars stay in registers (docs/implementation_notes.md).
    if (kind_ == Kind::about_z) {
      const Scalar c = rotation_(0, 0), s = rotation_(1, 0);
      for (int i = 0; i < 3; ++i) {
        const Value a0 = L.r[i], a1 = L.r[3 + i];
        L.r[i] = c * a0 + s * a1;
        L.r[3 + i] = c * a1 - s * a0;
      }
    } else {
      for (int i = 0; i < 3; ++i) {
        const Value a0 = L.r[i], a1 = L.r[3 + i], a2 = L.r[6 + i];
        for (int col = 0; col < 3; ++col) {
          L.r[3 * col + i] = a0 * rotation_(0, col) + a1 * rotation_(1, col) + a2 * rotation_(2, col);
        }
      }
    }
  }

  // (Theta, Psi) <- (Theta, Psi) T^J
  void apply(Matrix3& Theta, Vector3& Psi) const noexcept {
    if (has_translation_) Psi += Theta * translation_;
    right_multiply(Theta);
  }

 private:
  enum class Kind { identity, about_z, general };
  Matrix3 rotation_ = Matrix3::Identity();
  Vector3 translation_ = Vector3::Zero();
  bool has_translation_ = false;
  Kind kind_ = Kind::identity;
};

}  // namespace modalkin::detail
