#pragma once
// Geometry and actuator limits of one continuum section (paper, section 2.1).
//
// Build one by name, so that no two fields can be swapped silently:
//   const auto s = modalkin::SectionParametersd{}.with_rest_length(0.20).with_radius(0.015).with_limits(0.0, 0.08);
// A field left unset stays NaN and the arm rejects it ("rest_length must be finite (got nan: not set?)").
// Aggregate initialisation {L0, r, l_min, l_max} keeps working, in that order.

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "modalkin/core/validation.hpp"

namespace modalkin {

template <class Scalar>
struct SectionParameters {
  Scalar rest_length = Scalar(std::numeric_limits<double>::quiet_NaN());  // L0, m: length unactuated, > 0
  Scalar radius = Scalar(std::numeric_limits<double>::quiet_NaN());  // r, m: actuators' distance from the axis, > 0
  Scalar l_min = Scalar(std::numeric_limits<double>::quiet_NaN());   // m: lower limit of every actuator's length change
  Scalar l_max = Scalar(std::numeric_limits<double>::quiet_NaN());   // m: upper limit, l_min <= l_max

  SectionParameters& with_rest_length(const Scalar& value) {
    rest_length = value;
    return *this;
  }
  SectionParameters& with_radius(const Scalar& value) {
    radius = value;
    return *this;
  }
  // Every actuator of the section may change its length by l in [lower, upper].
  SectionParameters& with_limits(const Scalar& lower, const Scalar& upper) {
    l_min = lower;
    l_max = upper;
    return *this;
  }

  template <class Other>
  SectionParameters<Other> cast() const {
    return {Other(rest_length), Other(radius), Other(l_min), Other(l_max)};
  }
};

using SectionParametersd = SectionParameters<double>;
using SectionParametersf = SectionParameters<float>;

// Throws std::invalid_argument naming the section (numbered from 1), the field and its value when the
// parameters cannot describe a real section. `index` is the 0-based position in the arm. The radius is
// not held below the length: the model needs no such rule, and a section split into short pieces breaks it.
template <class Scalar>
void validate_values(const SectionParameters<Scalar>& p, int index) {
  using detail::is_finite;
  const auto value = [](const Scalar& x) {
    std::ostringstream s;
    s << x;
    return s.str();
  };
  if (!is_finite(p.rest_length)) detail::reject_section(index, "rest_length", p.rest_length, "must be finite");
  if (!is_finite(p.radius)) detail::reject_section(index, "radius", p.radius, "must be finite");
  if (!is_finite(p.l_min)) detail::reject_section(index, "l_min", p.l_min, "must be finite");
  if (!is_finite(p.l_max)) detail::reject_section(index, "l_max", p.l_max, "must be finite");
  if (!(p.rest_length > 0)) detail::reject_section(index, "rest_length", p.rest_length, "must be > 0");
  if (!(p.radius > 0)) detail::reject_section(index, "radius", p.radius, "must be > 0");
  if (!(p.l_min <= p.l_max)) {
    detail::reject_section(index, "l_min", p.l_min, "must be <= l_max = " + value(p.l_max));
  }
  if (!(p.rest_length + p.l_min > 0)) {
    detail::reject_section(index, "l_min", p.l_min,
                           "must be > -rest_length = " + value(-p.rest_length) + " (actuator length stays positive)");
  }
}

// Values past which the section is not an arm but a unit mistake (core/validation.hpp).
template <class Scalar>
void reject_unit_mistakes(const SectionParameters<Scalar>& p, int index) {
  detail::reject_long_section(index, "rest_length", p.rest_length);
  // The largest bend is at l = (l_min, l_max, l_max): 2 (l_max - l_min) / (3 r) (section 3.2).
  detail::reject_wide_bend(index, "l_max", p.l_max, Scalar(Scalar(2) * (p.l_max - p.l_min) / (Scalar(3) * p.radius)),
                           "lengths and radius in metres?");
}

// Both of the above: called wherever an arm is built.
template <class Scalar>
void validate(const SectionParameters<Scalar>& p, int index) {
  validate_values(p, index);
  reject_unit_mistakes(p, index);
}

}  // namespace modalkin
