#pragma once
// The paper's segmented section (appendix A, eq. A.12-A.13; docs/segmented_sections.md): n rigid
// segments between n + 1 discs, actuated like the paper's section by three tendons or extensors at
// 0, 120 and 240 degrees, radius r, with length changes q = (l1, l2, l3) in [l_min, l_max].
//
// Each segment is a straight link: disc i+1 = disc i * R(b / 2n) * Tz(c) * R(b / 2n), with R(beta) the
// rotation by |beta| about the axis perpendicular to the bending plane and c the link length. The
// actuators run straight between the discs, which gives (first principles, in the notes):
//
//   b_chord = ((l2 + l3 - 2 l1), sqrt(3) (l3 - l2)) / (3 r)      (the paper's map: 2 n sin(phi / 2n) along theta)
//   s_chord = L0 + (l1 + l2 + l3) / 3                              (n c, the links' total length)
//   y = |b_chord| / (2 n),  A(y) = asin(y) / y
//   b = A(y) b_chord (eq. A.13: phi = 2 n asin(u / (3 n r))),  s = A(y) s_chord
//
// and the discs lie on the constant-curvature arc (b, s): at xi = i / n the section transform is
// exactly the product of i segment transforms. Between discs the transform follows that arc (the
// paper's continuous parameterisation), not the straight link. Any model evaluates (b, s), the whole
// length as s_rest (exact): the MSFs of codegen/generate.py keep their accuracy in b. The map itself
// is exact (std::asin): as a polynomial in l it would converge only for |y| < 1, the segments
// folding flat.

#include <array>
#include <cmath>
#include <limits>
#include <sstream>

#include <Eigen/Core>

#include "modalkin/core/configuration.hpp"
#include "modalkin/kinds/extensors.hpp"
#include "modalkin/kinds/section_parameters.hpp"

namespace modalkin {

template <class Scalar>
struct SegmentedSectionParameters {
  Scalar rest_length = Scalar(std::numeric_limits<double>::quiet_NaN());  // L0, m: total link length unactuated
  Scalar radius = Scalar(std::numeric_limits<double>::quiet_NaN());       // r, m: actuators' distance from the axis
  Scalar l_min = Scalar(std::numeric_limits<double>::quiet_NaN());        // m: lower limit of every length change
  Scalar l_max = Scalar(std::numeric_limits<double>::quiet_NaN());        // m: upper limit
  int segments = 0;                                                       // n >= 1 rigid links

  SegmentedSectionParameters& with_rest_length(const Scalar& value) {
    rest_length = value;
    return *this;
  }
  SegmentedSectionParameters& with_radius(const Scalar& value) {
    radius = value;
    return *this;
  }
  SegmentedSectionParameters& with_limits(const Scalar& lower, const Scalar& upper) {
    l_min = lower;
    l_max = upper;
    return *this;
  }
  SegmentedSectionParameters& with_segments(int count) {
    segments = count;
    return *this;
  }

  SectionParameters<Scalar> as_continuum() const { return {rest_length, radius, l_min, l_max}; }

  template <class Other>
  SegmentedSectionParameters<Other> cast() const {
    return {Other(rest_length), Other(radius), Other(l_min), Other(l_max), segments};
  }
};

using SegmentedSectionParametersd = SegmentedSectionParameters<double>;

namespace detail {
// A(y) = asin(y) / y and A'(y) / y, even in y: the series below y^2 = 1e-2 (terms to y^16: tail < 1e-19).
template <class Scalar>
void arcsine_ratio(const Scalar& y2, Scalar& A, Scalar& dA_over_y) noexcept {
  using std::asin;
  using std::sqrt;
  if (y2 < Scalar(1e-2)) {
    // asin(y) / y = sum c_k y^(2k), c_k = (2k)! / (4^k (k!)^2 (2k + 1))
    constexpr double c[] = {1.0,         1.0 / 6,       3.0 / 40,      5.0 / 112,      35.0 / 1152,
                            63.0 / 2816, 231.0 / 13312, 143.0 / 10240, 6435.0 / 557056};
    constexpr int n = 9;
    A = Scalar(c[n - 1]);
    dA_over_y = Scalar(2 * (n - 1) * c[n - 1]);
    for (int k = n - 2; k >= 0; --k) {
      A = Scalar(c[k]) + y2 * A;
      if (k >= 1) dA_over_y = Scalar(2 * k * c[k]) + y2 * dA_over_y;
    }
    return;
  }
  const Scalar y = sqrt(y2);
  A = asin(y) / y;
  dA_over_y = (Scalar(1) / sqrt(Scalar(1) - y2) - A) / y2;  // A' = (1/sqrt(1-y^2) - A) / y
}
}  // namespace detail

struct SegmentedExtensors {
  static constexpr const char* name() { return "segmented_extensors"; }
  static constexpr int kDof = 3;
  // The feasible set is its box of limits (limits()): solvers need no projection beyond clamping.
  static constexpr bool kBoxLimits = true;
  template <class Scalar>
  using Parameters = SegmentedSectionParameters<Scalar>;
  template <class Scalar>
  using Joints = Eigen::Matrix<Scalar, kDof, 1>;
  // What a calibration may fit (calibration/): the total link length and the actuators' radius.
  static constexpr std::array<const char*, 2> kGeometry{"rest_length", "radius"};
  template <class Scalar>
  static Scalar& geometry(Parameters<Scalar>& p, int i) noexcept {
    return i == 0 ? p.rest_length : p.radius;
  }

  static constexpr const char* joint_name(int m) { return Extensors::joint_name(m); }

  // As the paper's section, and: at least one segment, and the segments must not fold flat anywhere in
  // the limits (|b_chord| < 2 n, i.e. each segment bends by less than 180 degrees).
  template <class Scalar>
  static void validate(const Parameters<Scalar>& p, int index) {
    modalkin::validate_values(p.as_continuum(), index);
    if (p.segments < 1) detail::reject_section(index, "segments", p.segments, "must be >= 1");
    const Scalar largest = Scalar(2) * (p.l_max - p.l_min) / (Scalar(3) * p.radius);  // l = (l_min, l_max, l_max)
    if (!(largest < Scalar(2 * p.segments))) {
      std::ostringstream rule;
      rule << "is too small for these limits: the " << p.segments << " segments would fold flat (needs "
           << "2 (l_max - l_min) / (3 r) = " << largest << " < 2 n)";
      detail::reject_section(index, "segments", p.segments, rule.str());
    }
    reject_unit_mistakes(p.as_continuum(), index);
  }

  template <class Scalar>
  static Configuration<Scalar> configuration(const Parameters<Scalar>& p, const Joints<Scalar>& q) noexcept {
    const Configuration<Scalar> chord = Extensors::configuration(p.as_continuum(), q);
    Scalar A, dA_over_y;
    detail::arcsine_ratio(y_squared(p, chord), A, dA_over_y);
    return {A * chord.bx, A * chord.by, A * chord.arc_length(), Scalar(0)};
  }

  // Chain rule through A(y): d(A v)/dq = A dv/dq + v (A'(y) / y) (y dy/dq), y dy/dq = b_chord . db_chord/dq / (2n)^2.
  template <class Scalar>
  static ConfigurationJacobian<Scalar, kDof> configuration_jacobian(const Parameters<Scalar>& p,
                                                                    const Joints<Scalar>& q) noexcept {
    const SectionParameters<Scalar> continuum = p.as_continuum();
    const Configuration<Scalar> chord = Extensors::configuration(continuum, q);
    const ConfigurationJacobian<Scalar, kDof> d_chord = Extensors::configuration_jacobian(continuum, q);
    Scalar A, dA_over_y;
    detail::arcsine_ratio(y_squared(p, chord), A, dA_over_y);
    const Scalar inv4n2 = Scalar(1) / Scalar(4 * p.segments * p.segments);
    const Scalar v[3] = {chord.bx, chord.by, chord.arc_length()};
    ConfigurationJacobian<Scalar, kDof> d;
    for (int m = 0; m < kDof; ++m) {
      const Scalar y_dy = (chord.bx * d_chord(0, m) + chord.by * d_chord(1, m)) * inv4n2;
      const Scalar dv[3] = {d_chord(0, m), d_chord(1, m), d_chord(2, m) + d_chord(3, m)};
      for (int c = 0; c < 3; ++c) d(c, m) = A * dv[c] + v[c] * dA_over_y * y_dy;
      d(3, m) = Scalar(0);
    }
    return d;
  }

  template <class Scalar>
  static Scalar step_length(const Parameters<Scalar>& p, int m) noexcept {
    return Extensors::step_length(p.as_continuum(), m);
  }

  template <class Scalar>
  static void limits(const Parameters<Scalar>& p, Joints<Scalar>& lower, Joints<Scalar>& upper) noexcept {
    Extensors::limits(p.as_continuum(), lower, upper);
  }
  template <class Scalar>
  static bool feasible(const Parameters<Scalar>& p, const Joints<Scalar>& q) noexcept {
    return Extensors::feasible(p.as_continuum(), q);
  }
  template <class Scalar>
  static void project(const Parameters<Scalar>& p, Joints<Scalar>& q,
                      Eigen::Matrix<Scalar, kDof, kDof>* jacobian = nullptr) noexcept {
    Extensors::project(p.as_continuum(), q, jacobian);
  }
  template <class Scalar>
  static Eigen::Matrix<Scalar, kDof, kDof> free_directions(const Parameters<Scalar>& p, const Joints<Scalar>& q,
                                                           const Joints<Scalar>& descent) noexcept {
    return Extensors::free_directions(p.as_continuum(), q, descent);
  }

 private:
  template <class Scalar>
  static Scalar y_squared(const Parameters<Scalar>& p, const Configuration<Scalar>& chord) noexcept {
    return (chord.bx * chord.bx + chord.by * chord.by) / Scalar(4 * p.segments * p.segments);
  }
};

}  // namespace modalkin
