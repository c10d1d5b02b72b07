#pragma once
// A section model's name as users write it: "cp", "exact", "msf1" ... "msf15", "msf38" (an arm file's
// "model", the Python package's model= argument).

#include <string>
#include <type_traits>

#include "modalkin/models/curve_parametric.hpp"
#include "modalkin/models/exact.hpp"
#include "modalkin/models/modal.hpp"

namespace modalkin {

template <class Model>
std::string model_name() {
  if constexpr (std::is_same_v<Model, CurveParametric> || std::is_same_v<Model, Exact>) {
    return Model::name();
  } else {
    return "msf" + std::to_string(Model::order);
  }
}

}  // namespace modalkin
