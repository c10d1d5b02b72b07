#pragma once
// Dual<Scalar>: a forward-mode dual number v + d eps (eps^2 = 0). Evaluating a function of q at
// q + eps q_dot gives its value and its exact time derivative along q_dot in one pass; the dynamics
// (dynamics/) evaluates the models' first derivatives this way to get their second derivatives along
// q_dot. Only what the models and kinds use is defined: + - * /, comparisons on the value, sqrt, sin,
// cos, asin.

#include <cmath>
#include <ostream>
#include <type_traits>

#include <Eigen/Core>

namespace modalkin {

template <class Scalar>
struct Dual {
  // Scalar(0), not {}: an autodiff scalar's default constructor leaves its derivatives unset.
  Scalar v = Scalar(0);  // value
  Scalar d = Scalar(0);  // derivative

  constexpr Dual() = default;
  constexpr Dual(const Scalar& value) : v(value), d(Scalar(0)) {}  // NOLINT: constants convert implicitly
  constexpr Dual(const Scalar& value, const Scalar& derivative) : v(value), d(derivative) {}
  // A constant for a Scalar that takes numbers only explicitly (SIMD lanes: the dynamics' nodes).
  template <class T, std::enable_if_t<std::is_arithmetic_v<T> && !std::is_convertible_v<T, Scalar>, int> = 0>
  constexpr explicit Dual(T constant) : v(Scalar(constant)), d(Scalar(0)) {}

  Dual& operator+=(const Dual& o) {
    v += o.v;
    d += o.d;
    return *this;
  }
  Dual& operator-=(const Dual& o) {
    v -= o.v;
    d -= o.d;
    return *this;
  }
  Dual& operator*=(const Dual& o) {
    d = d * o.v + v * o.d;
    v *= o.v;
    return *this;
  }
  Dual& operator/=(const Dual& o) {
    const Scalar inv = Scalar(1) / o.v;
    v *= inv;
    d = (d - v * o.d) * inv;
    return *this;
  }
};

// clang-format off
// The plain operand is a non-deduced S, so constants of any type that converts to S mix in (a double
// with a Dual<Dual<double>>: the nested duals of dynamics/derivatives.hpp).
template <class T> struct Plain { using type = T; };
template <class S> using PlainOf = typename Plain<S>::type;
template <class S> Dual<S> operator+(Dual<S> a, const Dual<S>& b) { return a += b; }
template <class S> Dual<S> operator-(Dual<S> a, const Dual<S>& b) { return a -= b; }
template <class S> Dual<S> operator*(Dual<S> a, const Dual<S>& b) { return a *= b; }
template <class S> Dual<S> operator/(Dual<S> a, const Dual<S>& b) { return a /= b; }
template <class S> Dual<S> operator+(Dual<S> a, const PlainOf<S>& b) { a.v += b; return a; }
template <class S> Dual<S> operator+(const PlainOf<S>& a, Dual<S> b) { b.v += a; return b; }
template <class S> Dual<S> operator-(Dual<S> a, const PlainOf<S>& b) { a.v -= b; return a; }
template <class S> Dual<S> operator-(const PlainOf<S>& a, const Dual<S>& b) { return {a - b.v, -b.d}; }
template <class S> Dual<S> operator*(const Dual<S>& a, const PlainOf<S>& b) { return {a.v * b, a.d * b}; }
template <class S> Dual<S> operator*(const PlainOf<S>& a, const Dual<S>& b) { return {a * b.v, a * b.d}; }
template <class S> Dual<S> operator/(const Dual<S>& a, const PlainOf<S>& b) { return {a.v / b, a.d / b}; }
template <class S> Dual<S> operator/(const PlainOf<S>& a, const Dual<S>& b) { return Dual<S>(a) / b; }
template <class S> Dual<S> operator-(const Dual<S>& a) { return {-a.v, -a.d}; }
template <class S> Dual<S> operator+(const Dual<S>& a) { return a; }

template <class S> bool operator<(const Dual<S>& a, const Dual<S>& b) { return a.v < b.v; }
template <class S> bool operator>(const Dual<S>& a, const Dual<S>& b) { return a.v > b.v; }
template <class S> bool operator<=(const Dual<S>& a, const Dual<S>& b) { return a.v <= b.v; }
template <class S> bool operator>=(const Dual<S>& a, const Dual<S>& b) { return a.v >= b.v; }
template <class S> bool operator==(const Dual<S>& a, const Dual<S>& b) { return a.v == b.v; }
template <class S> bool operator!=(const Dual<S>& a, const Dual<S>& b) { return a.v != b.v; }
template <class S> bool operator<(const Dual<S>& a, const PlainOf<S>& b) { return a.v < b; }
template <class S> bool operator>(const Dual<S>& a, const PlainOf<S>& b) { return a.v > b; }
template <class S> bool operator<=(const Dual<S>& a, const PlainOf<S>& b) { return a.v <= b; }
template <class S> bool operator>=(const Dual<S>& a, const PlainOf<S>& b) { return a.v >= b; }
template <class S> bool operator==(const Dual<S>& a, const PlainOf<S>& b) { return a.v == b; }
template <class S> bool operator!=(const Dual<S>& a, const PlainOf<S>& b) { return a.v != b; }
template <class S> bool operator<(const PlainOf<S>& a, const Dual<S>& b) { return a < b.v; }
template <class S> bool operator>(const PlainOf<S>& a, const Dual<S>& b) { return a > b.v; }
// clang-format on

template <class S>
Dual<S> sqrt(const Dual<S>& a) {
  using std::sqrt;
  const S r = sqrt(a.v);
  return {r, a.d / (S(2) * r)};
}
template <class S>
Dual<S> sin(const Dual<S>& a) {
  using std::cos;
  using std::sin;
  return {sin(a.v), cos(a.v) * a.d};
}
template <class S>
Dual<S> cos(const Dual<S>& a) {
  using std::cos;
  using std::sin;
  return {cos(a.v), -sin(a.v) * a.d};
}
template <class S>
Dual<S> asin(const Dual<S>& a) {
  using std::asin;
  using std::sqrt;
  return {asin(a.v), a.d / sqrt(S(1) - a.v * a.v)};
}
template <class S>
Dual<S> abs(const Dual<S>& a) {
  return a.v < S(0) ? -a : a;
}

template <class S>
std::ostream& operator<<(std::ostream& os, const Dual<S>& a) {
  return os << a.v << " + " << a.d << " eps";
}

}  // namespace modalkin

namespace Eigen {
template <class S>
struct NumTraits<modalkin::Dual<S>> : NumTraits<S> {
  using Real = modalkin::Dual<S>;
  using NonInteger = modalkin::Dual<S>;
  using Nested = modalkin::Dual<S>;
  using Literal = modalkin::Dual<S>;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 2,
    AddCost = 2,
    MulCost = 3
  };
};
}  // namespace Eigen
