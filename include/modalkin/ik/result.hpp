#pragma once
// One result type for every solver: the best point found, whatever the status.

#include <cstdint>

namespace modalkin {

enum class SolveStatus : std::uint8_t {
  converged,        // residuals within tolerance
  iteration_limit,  // iteration or evaluation budget spent before convergence
  time_limit,       // wall-time budget spent before convergence
  unreachable,      // every attempt stalled at a realizable local minimum above tolerance
  invalid_input,    // non-finite or wrongly sized target or start point: q is the clamped start (or 0)
};

constexpr const char* to_string(SolveStatus s) {
  switch (s) {
    case SolveStatus::converged: return "converged";
    case SolveStatus::iteration_limit: return "iteration_limit";
    case SolveStatus::time_limit: return "time_limit";
    case SolveStatus::unreachable: return "unreachable";
    case SolveStatus::invalid_input: return "invalid_input";
  }
  return "unknown";
}

template <class Joints, class Scalar>
struct SolveResult {
  Joints q;                        // always within the actuator limits
  SolveStatus status = SolveStatus::invalid_input;
  Scalar position_error = Scalar(0);     // |p(q) - p_target|, m
  Scalar orientation_error = Scalar(0);  // angle of R_target^T R(q), rad (0 when not asked for)
  int iterations = 0;              // over all attempts
  int restarts = 0;                // attempts after the first
  bool ok() const { return status == SolveStatus::converged; }
};

}  // namespace modalkin
