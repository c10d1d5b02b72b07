#pragma once
// What the arm's hot path hands a kind's configuration() and configuration_jacobian(): the kind's
// ConfigurationMap<Scalar> when it declares one (its parameters with the reciprocals and other
// per-section constants computed once, when the arm is built: a division in the FK costs more than
// the section's whole MSF), else its parameters themselves.

#include <type_traits>

namespace modalkin::detail {

template <class Kind, class Scalar, class = void>
struct ConfigurationMapOf {
  using type = typename Kind::template Parameters<Scalar>;
};

template <class Kind, class Scalar>
struct ConfigurationMapOf<Kind, Scalar, std::void_t<typename Kind::template ConfigurationMap<Scalar>>> {
  using type = typename Kind::template ConfigurationMap<Scalar>;
};

template <class Kind, class Scalar>
using ConfigurationMapOf_t = typename ConfigurationMapOf<Kind, Scalar>::type;

}  // namespace modalkin::detail
