#pragma once
// The section models the Python module is compiled with, by name: "cp", "exact", "msf1" ... "msf15"
// (the paper's orders) and "msf38" (full precision). with_model(name, f) calls f(Model{}) for the
// model of that name; each kind's factory (arm/kinds/<kind>.cpp) instantiates its arm for all of them.

#include <string>
#include <utility>
#include <vector>

#include "modalkin/generated/msf.hpp"
#include "modalkin/models/curve_parametric.hpp"
#include "modalkin/models/exact.hpp"
#include "modalkin/models/modal.hpp"
#include "modalkin/models/model_name.hpp"

namespace modalkin::python {

namespace detail {
template <class F, int... Orders>
bool with_modal(const std::string& name, F& f, std::integer_sequence<int, Orders...>) {
  // Order + 1: the sequence counts from 0, the generated orders from msf_lowest_order = 1.
  return ((name == model_name<Modal<Orders + 1>>() ? (f(Modal<Orders + 1>{}), true) : false) || ...);
}
}  // namespace detail

// False when no model has that name.
template <class F>
bool with_model(const std::string& name, F&& f) {
  static_assert(generated::msf_lowest_order == 1, "with_model: the orders are counted from 1");
  if (name == "cp") return f(CurveParametric{}), true;
  if (name == "exact") return f(Exact{}), true;
  if (name == model_name<ModalFull>()) return f(ModalFull{}), true;
  return detail::with_modal(name, f, std::make_integer_sequence<int, generated::msf_highest_paper_order>{});
}

}  // namespace modalkin::python
