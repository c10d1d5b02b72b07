#pragma once
// Result status of the noexcept kinematics functions.

#include <cstdint>

namespace modalkin {

enum class Status : std::uint8_t {
  ok,             // outputs written
  invalid_input,  // non-finite q or xi, xi outside [0, N], wrong size or count: outputs untouched
};

constexpr const char* to_string(Status s) { return s == Status::ok ? "ok" : "invalid_input"; }

}  // namespace modalkin
