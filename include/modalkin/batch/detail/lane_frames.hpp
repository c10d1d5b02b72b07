#pragma once
// The batch kernels' frame algebra on lanes (batch/detail/kernels.hpp): a section's transform and a
// frame per lane, and their products, the same operations in the same order as the scalar ones
// (core/detail/frame_product.hpp), so that a lane's result is the scalar path's.

#include <Eigen/Core>

#include "modalkin/core/lanes.hpp"
#include "modalkin/core/section_elements.hpp"

namespace modalkin::detail {

template <int W>
struct LaneLocal {  // a section's transform (or a derivative) per lane, as detail::LocalTransform
  simd::Lanes<double, W> r[9];
  simd::Lanes<double, W> p[3];
};
template <int W>
struct LaneFrame {  // rows 0-2 of a homogeneous transform per lane: c[column][row]
  simd::Lanes<double, W> c[4][3];
};

template <int W>
void set_identity(LaneFrame<W>& T) noexcept {
  for (int c = 0; c < 4; ++c)
    for (int i = 0; i < 3; ++i) T.c[c][i] = simd::Lanes<double, W>(c == i ? 1.0 : 0.0);
}

// Per lane: is every entry of T finite?
template <int W>
void lane_frame_finite(const LaneFrame<W>& T, bool (&finite)[W]) noexcept {
  simd::Lanes<double, W> sum(0.0);
  for (int c = 0; c < 4; ++c)
    for (int i = 0; i < 3; ++i) sum += T.c[c][i] * 0.0;
  for (int l = 0; l < W; ++l) finite[l] = sum[l] == 0.0;
}

// T <- T S, as detail::right_multiply (the same operations in the same order).
template <int W>
void right_multiply(LaneFrame<W>& T, const LaneLocal<W>& S) noexcept {
  for (int i = 0; i < 3; ++i) {
    const simd::Lanes<double, W> a0 = T.c[0][i], a1 = T.c[1][i], a2 = T.c[2][i];
    T.c[3][i] += a0 * S.p[0] + a1 * S.p[1] + a2 * S.p[2];
    T.c[0][i] = a0 * S.r[0] + a1 * S.r[1] + a2 * S.r[2];
    T.c[1][i] = a0 * S.r[3] + a1 * S.r[4] + a2 * S.r[5];
    T.c[2][i] = a0 * S.r[6] + a1 * S.r[7] + a2 * S.r[8];
  }
}

// out = T [dR dp; 0 0], as detail::times_derivative.
template <int W>
void times_derivative(const LaneFrame<W>& T, const LaneLocal<W>& dS, LaneFrame<W>& out) noexcept {
  for (int i = 0; i < 3; ++i) {
    const simd::Lanes<double, W> a0 = T.c[0][i], a1 = T.c[1][i], a2 = T.c[2][i];
    out.c[0][i] = a0 * dS.r[0] + a1 * dS.r[1] + a2 * dS.r[2];
    out.c[1][i] = a0 * dS.r[3] + a1 * dS.r[4] + a2 * dS.r[5];
    out.c[2][i] = a0 * dS.r[6] + a1 * dS.r[7] + a2 * dS.r[8];
    out.c[3][i] = a0 * dS.p[0] + a1 * dS.p[1] + a2 * dS.p[2];
  }
}

// T <- B T for the base mount B (a derivative, Homogeneous false, takes no translation).
template <bool Homogeneous, int W>
void base_times(const Eigen::Matrix<double, 4, 4>& B, LaneFrame<W>& T) noexcept {
  for (int c = 0; c < 4; ++c) {
    const simd::Lanes<double, W> t0 = T.c[c][0], t1 = T.c[c][1], t2 = T.c[c][2];
    for (int i = 0; i < 3; ++i) {
      T.c[c][i] = B(i, 0) * t0 + B(i, 1) * t1 + B(i, 2) * t2;
      if (Homogeneous && c == 3) T.c[c][i] += simd::Lanes<double, W>(B(i, 3));
    }
  }
}

template <int W>
LaneLocal<W> from_elements(const simd::Lanes<double, W> (&e)[9]) noexcept {
  return {{e[kR11], e[kR12], -e[kR13], e[kR12], e[kR22], -e[kR23], e[kR13], e[kR23], e[kR33]},
          {e[kPx], e[kPy], e[kPz]}};
}

}  // namespace modalkin::detail
