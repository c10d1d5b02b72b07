#pragma once
// The exact section model: the CP transform rewritten in a = xi*bx = xi*phi*cos(theta),
// b = xi*by = xi*phi*sin(theta) and w = a^2 + b^2 with the entire functions S(w) = sin(sqrt w)/sqrt w and G(w) = (1 - cos sqrt w)/w
// (docs/mathematics.md; codegen/generate.py proves the identity). No division by u: finite and smooth everywhere,
// machine precision, including the straight pose.

#include <cmath>

#include "modalkin/models/model.hpp"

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
    constexpr double s_coefficient[kTerms] = {1.0,
                                              -1.0 / 6,
                                              1.0 / 120,
                                              -1.0 / 5040,
                                              1.0 / 362880,
                                              -1.0 / 39916800,
                                              1.0 / 6227020800.0,
                                              -1.0 / 1307674368000.0,
                                              1.0 / 355687428096000.0,
                                              -1.0 / 121645100408832000.0,
                                              1.0 / 51090942171709440000.0};
    constexpr double g_coefficient[kTerms] = {1.0 / 2,
                                              -1.0 / 24,
                                              1.0 / 720,
                                              -1.0 / 40320,
                                              1.0 / 3628800,
                                              -1.0 / 479001600,
                                              1.0 / 87178291200.0,
                                              -1.0 / 20922789888000.0,
                                              1.0 / 6402373705728000.0,
                                              -1.0 / 2432902008176640000.0,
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
  static constexpr bool singularity_free = true;     // finite for every finite q (short of overflow)
  static constexpr bool evaluates_on_lanes = false;  // sines and square roots: the batch functions go row by row

  template <class Scalar>
  static void evaluate(const Configuration<Scalar>& c, const Scalar& xi, ElementVector<Scalar>& e) noexcept {
    const Scalar a = xi * c.bx, b = xi * c.by, w = a * a + b * b, arc = xi * c.arc_length();
    elements(a, b, w, arc, detail::sinc_family(w), e);
  }

  template <class Scalar, int Dof>
  static void evaluate(const Configuration<Scalar>& c, const Scalar& xi, ElementVector<Scalar>& e,
                       const ConfigurationJacobian<Scalar, Dof>& dc, ElementPartials<Scalar, Dof>& de) noexcept {
    const Scalar a = xi * c.bx, b = xi * c.by, w = a * a + b * b, arc = xi * c.arc_length();
    const detail::SincFamily<Scalar> f = detail::sinc_family(w);
    elements(a, b, w, arc, f, e);
    for (int m = 0; m < dc.cols(); ++m) {
      const Scalar da = xi * dc(0, m), db = xi * dc(1, m), darc = xi * (dc(2, m) + dc(3, m));
      const Scalar dw = Scalar(2) * (a * da + b * db);
      const Scalar dG = f.dG * dw, dS = f.dS * dw;
      de(kR11, m) = -(Scalar(2) * a * da * f.G + a * a * dG);
      de(kR12, m) = -(da * b * f.G + a * db * f.G + a * b * dG);
      de(kR13, m) = da * f.S + a * dS;
      de(kR22, m) = -(Scalar(2) * b * db * f.G + b * b * dG);
      de(kR23, m) = db * f.S + b * dS;
      de(kR33, m) = -(dw * f.G + w * dG);
      de(kPx, m) = darc * a * f.G + arc * (da * f.G + a * dG);
      de(kPy, m) = darc * b * f.G + arc * (db * f.G + b * dG);
      de(kPz, m) = darc * f.S + arc * dS;
    }
  }

 private:
  template <class Scalar>
  static void elements(const Scalar& a, const Scalar& b, const Scalar& w, const Scalar& arc,
                       const detail::SincFamily<Scalar>& f, ElementVector<Scalar>& e) noexcept {
    e[kR11] = Scalar(1) - a * a * f.G;
    e[kR12] = -a * b * f.G;
    e[kR13] = a * f.S;
    e[kR22] = Scalar(1) - b * b * f.G;
    e[kR23] = b * f.S;
    e[kR33] = Scalar(1) - w * f.G;
    e[kPx] = arc * a * f.G;
    e[kPy] = arc * b * f.G;
    e[kPz] = arc * f.S;
  }
};

}  // namespace modalkin
