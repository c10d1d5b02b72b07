#pragma once
// The position solver's options (ik/position.hpp) and their validation.

#include <cmath>
#include <cstdint>

#include "modalkin/core/xi.hpp"

namespace modalkin {

enum class PositionMethod : std::uint8_t { damped_least_squares, pseudo_inverse };

struct PositionOptions {
  double tolerance = 1e-9;   // m, on |p(q) - target|
  int max_iterations = 100;  // per attempt
  double gain = 1.0;         // scales every step (the paper's solver gain)
  PositionMethod method = PositionMethod::damped_least_squares;
  double max_step = 0.01;      // m: largest actuator (or arc length) change in one damped step; a
                               // bending joint's is the bend that moves its tip about as much (kinds/*.hpp)
  int restarts = 8;            // further attempts, from Halton start points, after one stalls
  double max_time = INFINITY;  // s, for the whole solve: the clock is read every iteration, so a budget
                               // of tens of microseconds holds to about one iteration
  double xi = -1.0;            // point along the arm; negative means the tip (xi = N)
  JointFrame frame = JointFrame::after_offset;  // at an integer xi: before or after that joint's offset
};

// nullptr when the options are valid, else what is wrong with them.
inline const char* option_error(const PositionOptions& o) noexcept {
  if (!(o.tolerance > 0 && std::isfinite(o.tolerance))) return "options.tolerance must be finite and > 0";
  if (o.max_iterations < 1) return "options.max_iterations must be >= 1";
  if (!(o.gain > 0 && std::isfinite(o.gain))) return "options.gain must be finite and > 0";
  if (!(o.max_step > 0)) return "options.max_step must be > 0";
  if (o.restarts < 0) return "options.restarts must be >= 0";
  if (!(o.max_time > 0)) return "options.max_time must be > 0 (infinity for none)";
  if (!std::isfinite(o.xi)) return "options.xi must be finite (negative for the tip)";
  return nullptr;
}

}  // namespace modalkin
