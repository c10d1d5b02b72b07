#pragma once
// run_hot: calls f with everything it calls inlined (MODALKIN_FLATTEN) for a floating-point scalar,
// as is for any other (an autodiff scalar gains nothing from it but compile time). The one place the
// kinematics' flattening is applied. `inline` is the hint that lets the compiler inline the flattened
// body into the caller, where a constant xi folds (docs/implementation_notes.md).

#include <type_traits>

#include "modalkin/core/detail/inline.hpp"

namespace modalkin::detail {

template <class F>
MODALKIN_FLATTEN inline decltype(auto) run_flattened(F&& f) noexcept {
  return f();
}

template <class Scalar, class F>
inline decltype(auto) run_hot(F&& f) noexcept {
  if constexpr (std::is_floating_point_v<Scalar>) {
    return run_flattened(f);
  } else {
    return f();
  }
}

}  // namespace modalkin::detail
