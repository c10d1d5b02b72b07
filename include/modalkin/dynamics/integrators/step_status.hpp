#pragma once
// What one time step reports (dynamics/integrator.hpp), shared by every integrator.

#include <cstdint>

namespace modalkin {

enum class StepStatus : std::uint8_t {
  ok,             // the state advanced
  invalid_input,  // wrong sizes, a non-finite state or force, dt not finite and > 0: state untouched
  diverged,       // the step produced a non-finite state (or a singular system): state untouched
  beyond_limits,  // the state advanced, but a joint is past its limit by more than its tolerance
  not_converged,  // an implicit step's iteration missed its tolerance (a smaller dt will do): state untouched
};

constexpr const char* to_string(StepStatus s) {
  switch (s) {
    case StepStatus::ok: return "ok";
    case StepStatus::invalid_input: return "invalid_input";
    case StepStatus::diverged: return "diverged";
    case StepStatus::beyond_limits: return "beyond_limits";
    case StepStatus::not_converged: return "not_converged";
  }
  return "?";
}

}  // namespace modalkin
