#pragma once
// Lanes<Scalar, W>: W values of one scalar with the arithmetic the generated MSFs
// (generated/msf_order_NN.hpp) and the arm's products use, so that one pass over W of them runs in
// SIMD registers: the batch functions' lanes are configurations (batch/), the dynamics' are a
// section's quadrature nodes (dynamics/detail/section_nodes.hpp).
//
// With GCC or Clang the values are one of their vector types (vector_size): every operation is a
// whole-register instruction for what the build targets (SSE2: 2 doubles, AVX2: 4, AVX-512: 8; a
// wider W takes several registers), no intrinsics. Elsewhere they are an array and each operation a
// loop over it, the same arithmetic lane by lane. Not plain loops: the compiler vectorises those
// across a product's rows instead of across the lanes (docs/implementation_notes.md).

#include <cstddef>
#include <cstring>

namespace modalkin::simd {

// The lane count the batch functions use by default (docs/batch.md: measured).
#if defined(MODALKIN_BATCH_LANES)
inline constexpr int kDefaultLanes = MODALKIN_BATCH_LANES;
#elif defined(__AVX512F__)
inline constexpr int kDefaultLanes = 8;
#elif defined(__AVX__)
inline constexpr int kDefaultLanes = 4;
#else
inline constexpr int kDefaultLanes = 2;
#endif

#if defined(__GNUC__) && !defined(MODALKIN_SCALAR_LANES)
#define MODALKIN_VECTOR_LANES 1
#endif

template <class Scalar, int W>
struct Lanes {
  static_assert(W >= 1 && (W & (W - 1)) == 0, "Lanes: a power-of-two lane count");
  static constexpr int size = W;
#if defined(MODALKIN_VECTOR_LANES)
  typedef Scalar Vector __attribute__((vector_size(W * sizeof(Scalar))));
  Vector v;

  Lanes() = default;
  explicit Lanes(const Scalar& s) noexcept : v(Vector{} + s) {}
  Scalar operator[](int l) const noexcept { return v[l]; }
  void set(int l, const Scalar& s) noexcept { v[l] = s; }

  Lanes& operator+=(const Lanes& o) noexcept {
    v += o.v;
    return *this;
  }
  Lanes& operator-=(const Lanes& o) noexcept {
    v -= o.v;
    return *this;
  }
  Lanes& operator*=(const Lanes& o) noexcept {
    v *= o.v;
    return *this;
  }
  Lanes& operator*=(const Scalar& s) noexcept {
    v *= s;
    return *this;
  }
  Lanes& operator/=(const Scalar& s) noexcept {
    v /= s;
    return *this;
  }
  friend Lanes operator-(Lanes a) noexcept {
    a.v = -a.v;
    return a;
  }
  friend Lanes operator*(const Scalar& s, Lanes a) noexcept {
    a.v = s * a.v;
    return a;
  }
#else
  Scalar v[W];

  Lanes() = default;
  explicit Lanes(const Scalar& s) noexcept {
    for (int l = 0; l < W; ++l) v[l] = s;
  }
  Scalar operator[](int l) const noexcept { return v[l]; }
  void set(int l, const Scalar& s) noexcept { v[l] = s; }

  Lanes& operator+=(const Lanes& o) noexcept {
    for (int l = 0; l < W; ++l) v[l] += o.v[l];
    return *this;
  }
  Lanes& operator-=(const Lanes& o) noexcept {
    for (int l = 0; l < W; ++l) v[l] -= o.v[l];
    return *this;
  }
  Lanes& operator*=(const Lanes& o) noexcept {
    for (int l = 0; l < W; ++l) v[l] *= o.v[l];
    return *this;
  }
  Lanes& operator*=(const Scalar& s) noexcept {
    for (int l = 0; l < W; ++l) v[l] *= s;
    return *this;
  }
  Lanes& operator/=(const Scalar& s) noexcept {
    for (int l = 0; l < W; ++l) v[l] /= s;
    return *this;
  }
  friend Lanes operator-(Lanes a) noexcept {
    for (int l = 0; l < W; ++l) a.v[l] = -a.v[l];
    return a;
  }
  friend Lanes operator*(const Scalar& s, Lanes a) noexcept {
    for (int l = 0; l < W; ++l) a.v[l] = s * a.v[l];
    return a;
  }
#endif
  friend Lanes operator+(Lanes a, const Lanes& b) noexcept { return a += b; }
  friend Lanes operator-(Lanes a, const Lanes& b) noexcept { return a -= b; }
  friend Lanes operator*(Lanes a, const Lanes& b) noexcept { return a *= b; }
  friend Lanes operator*(Lanes a, const Scalar& s) noexcept { return a *= s; }
  friend Lanes operator/(Lanes a, const Scalar& s) noexcept { return a /= s; }

  // W values from / to memory, any alignment.
  static Lanes load(const Scalar* p) noexcept {
    Lanes r;
    std::memcpy(&r.v, p, sizeof r.v);
    return r;
  }
  void store(Scalar* p) const noexcept { std::memcpy(p, &v, sizeof v); }
};

// Lane by lane: mask[l] ? a[l] : b[l].
template <class Scalar, int W>
Lanes<Scalar, W> select(const bool (&mask)[W], const Lanes<Scalar, W>& a, const Lanes<Scalar, W>& b) noexcept {
  Lanes<Scalar, W> r = b;
  for (int l = 0; l < W; ++l) {
    if (mask[l]) r.set(l, a[l]);
  }
  return r;
}

}  // namespace modalkin::simd
