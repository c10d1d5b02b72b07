#pragma once
// What the Python class modalkin.Arm holds: the arm behind AnyArm, and its sections as given (for
// the `sections` property and repr), and the shared thread pools of the batch calls.

#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "arm/arm_interface.hpp"
#include "modalkin/io/arm_description.hpp"

namespace modalkin::python {

using io::SectionsOfAnyKind;

struct PyArm {
  std::shared_ptr<const AnyArm> impl;
  SectionsOfAnyKind sections;
  bool routed = false;
  RoutedLimits routed_limits = RoutedLimits::motor_travel;  // a routed arm's
  std::string name;  // an arm file's "name" ("" for none): what save, to_dict and pickling keep
  // A truncated model's worst element error over the feasible set (analysis/model_accuracy.hpp), in
  // percent, and the section where it is; negative for the exact closed forms, which need none.
  double worst_element_error_percent = -1;
  int worst_section = -1;
};

// Whether a model name is a truncated series (msf1 ... msf15): the ones that can be used beyond their
// accuracy. The exact model, cp and the full-precision msf are not.
bool is_truncated_model(const std::string& model);

// Fills the accuracy fields and warns (UserWarning) when the model misses the library's bar over the
// arm's feasible set; raises when warnings are errors.
void check_model_accuracy(PyArm& arm);

// The arm of these sections (their kind is the variant's), as modalkin.Arm(...) builds it: checked,
// and warning when its model is used beyond its accuracy. Throws std::invalid_argument.
PyArm make_arm_object(SectionsOfAnyKind sections, const ArmSpec& spec, const std::string& model, bool routed);

// The Workers for a batch call with `threads` threads: null for 1 (the calling thread alone); 0 means
// one per hardware thread. Pools are made once per thread count and shared by every call (Workers
// serves concurrent callers one at a time). Throws std::invalid_argument for a count < 0 or > 1024.
Workers* thread_pool(int threads);

}  // namespace modalkin::python
