#pragma once
// The exact section model: the CP transform rewritten in a = xi*phi*cos(theta), b = xi*phi*sin(theta)
// and w = a^2 + b^2 with the entire functions S(w) = sin(sqrt w)/sqrt w and G(w) = (1 - cos sqrt w)/w
// (docs/mathematics.md; codegen/generate.py proves the identity). No division by u: finite and smooth everywhere,
// machine precision, including the straight pose.

#include <cmath>

#include "modalkin/section_elements.hpp"
#include "modalkin/section_parameters.hpp"

namespace modalkin {
namespace detail {

// S, G and their derivatives in w. Below w = 1 the Taylor series (j <= 10: tail < 1e-20), above it the
// trigonometric form, which there loses nothing to cancellation.
template <class Scalar>
struct SincFamily {
  Scalar S, G, dS, dG;
};

template <class Scalar>
SincFamily<Scalar> sinc_family(const Scalar& w) noexcept {
  using std::cos;
  using std::sin;
  using std::sqrt;
  if (w < Scalar(1)) {
    // Coefficients (-1)^j / (2j+1)! and (-1)^j / (2j+2)!, Horner in w.
    constexpr int kTerms = 11;
    constexpr double s_coefficient[kTerms] = {
        1.0, -1.0 / 6, 1.0 / 120, -1.0 / 5040, 1.0 / 362880, -1.0 / 39916800, 1.0 / 6227020800.0,
        -1.0 / 1307674368000.0, 1.0 / 355687428096000.0, -1.0 / 121645100408832000.0,
        1.0 / 51090942171709440000.0};
    constexpr double g_coefficient[kTerms] = {
        1.0 / 2, -1.0 / 24, 1.0 / 720, -1.0 / 40320, 1.0 / 3628800, -1.0 / 479001600, 1.0 / 87178291200.0,
        -1.0 / 20922789888000.0, 1.0 / 6402373705728000.0, -1.0 / 2432902008176640000.0,
        1.0 / 1124000727777607680000.0};
    Scalar S(s_coefficient[kTerms - 1]), G(g_coefficient[kTerms - 1]);
    Scalar dS(Scalar(kTerms - 1) * s_coefficient[kTerms - 1]), dG(Scalar(kTerms - 1) * g_coefficient[kTerms - 1]);
    for (int j = kTerms - 2; j >= 0; --j) {
      S = Scalar(s_coefficient[j]) + w * S;
      G = Scalar(g_coefficient[j]) + w * G;
      if (j >= 1) {
        dS = Scalar(j * s_coefficient[j]) + w * dS;
        dG = Scalar(j * g_coefficient[j]) + w * dG;
      }
    }
    return {S, G, dS, dG};
  }
  const Scalar t = sqrt(w);
  const Scalar sin_t = sin(t), cos_t = cos(t);
  const Scalar S = sin_t / t;
  const Scalar G = (Scalar(1) - cos_t) / w;
  return {S, G, (cos_t - S) / (Scalar(2) * w), (S - Scalar(2) * G) / (Scalar(2) * w)};
}

}  // namespace detail

struct Exact {
  static constexpr const char* name() { return "exact"; }
  static constexpr bool singularity_free = true;  // finite for every finite q (short of overflow)

  template <class Scalar>
  static void evaluate(const SectionParameters<Scalar>& s, const Vector3<Scalar>& q, const Scalar& xi,
                       ElementVector<Scalar>& e, ElementPartials<Scalar>* de = nullptr) noexcept {
    const Scalar sqrt3(1.7320508075688772);
    const Scalar k = xi / (Scalar(3) * s.radius);
    const Scalar a = k * (q[1] + q[2] - Scalar(2) * q[0]);
    const Scalar b = sqrt3 * k * (q[2] - q[1]);
    const Scalar w = a * a + b * b;
    const Scalar arc = xi * (Scalar(3) * s.rest_length + q[0] + q[1] + q[2]) / Scalar(3);
    const detail::SincFamily<Scalar> f = detail::sinc_family(w);

    e[kR11] = Scalar(1) - a * a * f.G;
    e[kR12] = -a * b * f.G;
    e[kR13] = a * f.S;
    e[kR22] = Scalar(1) - b * b * f.G;
    e[kR23] = b * f.S;
    e[kR33] = Scalar(1) - w * f.G;
    e[kPx] = arc * a * f.G;
    e[kPy] = arc * b * f.G;
    e[kPz] = arc * f.S;
    if (de == nullptr) return;

    const Scalar da[3] = {Scalar(-2) * k, k, k};
    const Scalar db[3] = {Scalar(0), -sqrt3 * k, sqrt3 * k};
    const Scalar darc = xi / Scalar(3);
    for (int m = 0; m < 3; ++m) {
      const Scalar dw = Scalar(2) * (a * da[m] + b * db[m]);
      const Scalar dG = f.dG * dw, dS = f.dS * dw;
      auto d = de->col(m);
      d[kR11] = -(Scalar(2) * a * da[m] * f.G + a * a * dG);
      d[kR12] = -(da[m] * b * f.G + a * db[m] * f.G + a * b * dG);
      d[kR13] = da[m] * f.S + a * dS;
      d[kR22] = -(Scalar(2) * b * db[m] * f.G + b * b * dG);
      d[kR23] = db[m] * f.S + b * dS;
      d[kR33] = -(dw * f.G + w * dG);
      d[kPx] = darc * a * f.G + arc * (da[m] * f.G + a * dG);
      d[kPy] = darc * b * f.G + arc * (db[m] * f.G + b * dG);
      d[kPz] = darc * f.S + arc * dS;
    }
  }
};

}  // namespace modalkin
