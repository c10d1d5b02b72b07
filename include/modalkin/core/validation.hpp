#pragma once
// Checks shared by every parameter validation: finiteness for any scalar, and the one message format
// for a rejected section field.

#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace modalkin {

namespace detail {
// std::isfinite for any scalar with comparisons (float, double, an autodiff scalar).
template <class Scalar>
bool is_finite(const Scalar& x) {
  const Scalar inf(std::numeric_limits<double>::infinity());
  return x == x && x < inf && -inf < x;
}

// Sections are numbered from 1 in every message, as in the paper.
template <class Scalar>
[[noreturn]] void reject_section(int index, const char* field, const Scalar& value, const std::string& rule) {
  std::ostringstream message;
  message << "modalkin: section " << index + 1 << ": " << field << " " << rule << " (got " << field << " = " << value
          << (value == value ? "" : ": not set?") << ")";
  throw std::invalid_argument(message.str());
}

// Limits past which a parameter is not a continuum section but a unit mistake: lengths are metres and
// angles radians in every signature, and a 180 mm section given as 180 (m), or a 120 degree bend
// given as 120 (rad), is caught where the arm is built.
inline constexpr double kLongestSection = 10.0;                       // m
inline constexpr double kLargestBend = 4.0 * 3.14159265358979323846;  // rad: two whole turns

template <class Scalar>
void reject_long_section(int index, const char* field, const Scalar& length) {
  if (!(length <= Scalar(kLongestSection))) {
    reject_section(index, field, length, "is over 10 m: lengths are in metres (millimetres where metres belong?)");
  }
}

// `bend` is the largest bend the field allows; `hint` names the likely mistake.
template <class Scalar>
void reject_wide_bend(int index, const char* field, const Scalar& value, const Scalar& bend, const char* hint) {
  if (!(bend <= Scalar(kLargestBend))) {
    std::ostringstream rule;
    rule << "allows a bend of " << bend << " rad, more than two whole turns (" << hint << ")";
    reject_section(index, field, value, rule.str());
  }
}
}  // namespace detail

}  // namespace modalkin
