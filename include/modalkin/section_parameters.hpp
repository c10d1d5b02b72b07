#pragma once
// Geometry and actuator limits of one continuum section (paper, section 2.1).

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace modalkin {

template <class Scalar>
struct SectionParameters {
  Scalar rest_length;  // L0: actuator and neutral-axis length when unactuated, > 0
  Scalar radius;       // r: distance of the actuators from the neutral axis, > 0
  Scalar l_min;        // lower limit of every actuator's length change l_ij
  Scalar l_max;        // upper limit, l_min <= l_max

  template <class Other>
  SectionParameters<Other> cast() const {
    return {Other(rest_length), Other(radius), Other(l_min), Other(l_max)};
  }
};

using SectionParametersd = SectionParameters<double>;
using SectionParametersf = SectionParameters<float>;

namespace detail {
// std::isfinite for any scalar with comparisons (float, double, an autodiff scalar).
template <class Scalar>
bool is_finite(const Scalar& x) {
  const Scalar inf(std::numeric_limits<double>::infinity());
  return x == x && x < inf && -inf < x;
}

template <class Scalar>
[[noreturn]] void reject_section(int index, const char* field, const Scalar& value, const char* rule) {
  std::ostringstream message;
  message << "modalkin: section " << index << ": " << field << " " << rule << " (got " << value << ")";
  throw std::invalid_argument(message.str());
}
}  // namespace detail

// Throws std::invalid_argument naming the section (0-based) and the field when the parameters
// cannot describe a real section. Called wherever an arm is built.
template <class Scalar>
void validate(const SectionParameters<Scalar>& p, int index) {
  using detail::is_finite;
  if (!is_finite(p.rest_length)) detail::reject_section(index, "rest_length", p.rest_length, "must be finite");
  if (!is_finite(p.radius)) detail::reject_section(index, "radius", p.radius, "must be finite");
  if (!is_finite(p.l_min)) detail::reject_section(index, "l_min", p.l_min, "must be finite");
  if (!is_finite(p.l_max)) detail::reject_section(index, "l_max", p.l_max, "must be finite");
  if (!(p.rest_length > 0)) detail::reject_section(index, "rest_length", p.rest_length, "must be > 0");
  if (!(p.radius > 0)) detail::reject_section(index, "radius", p.radius, "must be > 0");
  if (!(p.l_min <= p.l_max)) detail::reject_section(index, "l_min", p.l_min, "must be <= l_max");
  if (!(p.rest_length + p.l_min > 0)) {
    detail::reject_section(index, "l_min", p.l_min, "must be > -rest_length (actuator length stays positive)");
  }
}

}  // namespace modalkin
