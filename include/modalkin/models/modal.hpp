#pragma once
// The paper's modal model: the generated mode shape functions of total degree <= Order in
// (l1, l2, l3) (section 3). Polynomials only: singularity-free at every order.

#include "modalkin/generated/msf.hpp"
#include "modalkin/section_elements.hpp"
#include "modalkin/section_parameters.hpp"

namespace modalkin {

template <int Order>
struct Modal {
  static_assert(Order == generated::msf_full_precision_order ||
                    (Order >= generated::msf_lowest_order && Order <= generated::msf_highest_paper_order),
                "Modal<Order>: that order is not generated (see codegen/generate.py)");
  static constexpr int order = Order;
  static constexpr const char* name() { return "msf"; }
  static constexpr bool singularity_free = true;  // polynomials: finite for every finite q (short of overflow)

  template <class Scalar>
  static void evaluate(const SectionParameters<Scalar>& s, const Vector3<Scalar>& q, const Scalar& xi,
                       ElementVector<Scalar>& e, ElementPartials<Scalar>* de = nullptr) noexcept {
    generated::Msf<Order>::evaluate(s.rest_length, s.radius, xi, q[0], q[1], q[2], e, de);
  }
};

// The order the paper settles on (section 3.2), and the order that matches the exact model to
// double precision for bending angles up to 360 degrees.
using ModalPaper = Modal<11>;
using ModalFull = Modal<generated::msf_full_precision_order>;

}  // namespace modalkin
