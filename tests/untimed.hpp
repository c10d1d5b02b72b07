#pragma once
// Pose solver options for tests: no wall-time stop, so that the outcome depends on restarts and
// evaluation counts alone, never on how loaded the machine is (timing lives in the benchmarks).

#include <cmath>

#include "modalkin/ik/pose.hpp"

namespace modalkin::test {

inline PoseOptions untimed(PoseOptions options = {}) {
  options.max_time = INFINITY;
  return options;
}

}  // namespace modalkin::test
