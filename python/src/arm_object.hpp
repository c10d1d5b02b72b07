#pragma once
// What the Python class modalkin.Arm holds: the arm behind AnyArm, and its sections as given (for
// the `sections` property and repr), and the shared thread pools of the batch calls.

#include <memory>
#include <variant>
#include <vector>

#include "arm_interface.hpp"

namespace modalkin::python {

using SectionsOfAnyKind =
    std::variant<std::vector<SectionParameters<double>>, std::vector<ExtensibleBendingParameters<double>>,
                 std::vector<InextensibleBendingParameters<double>>, std::vector<TendonPairsParameters<double>>,
                 std::vector<SegmentedSectionParameters<double>>>;

struct PyArm {
  std::shared_ptr<const AnyArm> impl;
  SectionsOfAnyKind sections;
  bool routed = false;
};

// The Workers for a batch call with `threads` threads: null for 1 (the calling thread alone); 0 means
// one per hardware thread. Pools are made once per thread count and shared by every call (Workers
// serves concurrent callers one at a time). Throws std::invalid_argument for a count < 0 or > 1024.
Workers* thread_pool(int threads);

}  // namespace modalkin::python
