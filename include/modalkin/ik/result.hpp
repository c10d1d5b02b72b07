#pragma once
// One result type for every solver: the best point found, whatever the status.

#include <cmath>
#include <cstdint>

namespace modalkin {

enum class SolveStatus : std::uint8_t {
  converged,        // residuals within tolerance
  iteration_limit,  // iteration or evaluation budget spent before convergence
  time_limit,       // wall-time budget spent before convergence
  unreachable,      // the best point is a realizable local minimum above tolerance (first-order
                    // stationary within the limits), not a near miss of an unfinished descent
  invalid_input,    // non-finite or wrongly sized target or start point, invalid options: q is the
                    // clamped start (or 0), both errors +infinity, `detail` says which input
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
  Joints q;  // always within the actuator limits
  SolveStatus status = SolveStatus::invalid_input;
  Scalar position_error = Scalar(INFINITY);     // |p(q) - p_target|, m (0 when not asked for)
  Scalar orientation_error = Scalar(INFINITY);  // angle of R_target^T R(q), rad (0 when not asked for)
  int iterations = 0;                           // over all attempts
  int restarts = 0;                             // attempts after the first
  const char* detail = "";                      // for invalid_input: the input at fault (a static string)
  bool ok() const { return status == SolveStatus::converged; }
};

}  // namespace modalkin
