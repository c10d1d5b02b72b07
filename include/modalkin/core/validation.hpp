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
}  // namespace detail

}  // namespace modalkin
