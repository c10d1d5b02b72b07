#pragma once
// One result type for every solver: the best point found, whatever the status.

#include <cmath>
#include <cstdint>

namespace modalkin {

enum class SolveStatus : std::uint8_t {
  converged,         // residuals within tolerance
  iteration_limit,   // position IK: an attempt's iteration budget spent while it still descended
  time_limit,        // options.max_time spent before convergence
  unreachable,       // shown: the target lies beyond what the arm's geometry can reach (arm/reach.hpp);
                     // `detail` says which bound
  invalid_input,     // non-finite or wrongly sized target or start point, invalid options: q is the
                     // clamped start (or 0), both errors +infinity, `detail` says which input
  search_exhausted,  // every start (q0 and options.restarts more) ended above tolerance, and the target
                     // is not shown unreachable: a local minimum or an unfinished descent (`detail`)
};

constexpr const char* to_string(SolveStatus s) {
  switch (s) {
    case SolveStatus::converged: return "converged";
    case SolveStatus::iteration_limit: return "iteration_limit";
    case SolveStatus::time_limit: return "time_limit";
    case SolveStatus::unreachable: return "unreachable";
    case SolveStatus::invalid_input: return "invalid_input";
    case SolveStatus::search_exhausted: return "search_exhausted";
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
  double seconds = 0;                           // wall time spent
  const char* detail = "";                      // unless converged: why, or the input at fault (static)
  bool ok() const { return status == SolveStatus::converged; }
};

}  // namespace modalkin
