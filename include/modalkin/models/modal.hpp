#pragma once
// The paper's modal model (section 3): the generated mode shape functions of order Order. In
// configuration coordinates they are polynomials in the bending vector b, and in the actuated part of
// the arc length; for the paper's extensors that is the Taylor polynomial of total degree <= Order in
// (l1, l2, l3), for a configuration-space kind the polynomial of degree <= Order in b with the length
// exact (codegen/generate.py proves both). Polynomials only: singularity-free at every order.

#include "modalkin/generated/msf.hpp"
#include "modalkin/models/model.hpp"

namespace modalkin {

template <int Order>
struct Modal {
  static_assert(Order == generated::msf_full_precision_order ||
                    (Order >= generated::msf_lowest_order && Order <= generated::msf_highest_paper_order),
                "Modal<Order>: that order is not generated (see codegen/generate.py)");
  static constexpr int order = Order;
  static constexpr const char* name() { return "msf"; }
  static constexpr bool singularity_free = true;    // polynomials: finite for every finite q (short of overflow)
  static constexpr bool evaluates_on_lanes = true;  // polynomials: the batch functions run them on SIMD lanes

  template <class Scalar>
  static void evaluate(const Configuration<Scalar>& c, const Scalar& xi, ElementVector<Scalar>& e) noexcept {
    generated::Msf<Order>::evaluate(xi, c.bx, c.by, c.s_rest, c.s_extension, e);
  }
  template <class Scalar, int Dof>
  static void evaluate(const Configuration<Scalar>& c, const Scalar& xi, ElementVector<Scalar>& e,
                       const ConfigurationJacobian<Scalar, Dof>& dc, ElementPartials<Scalar, Dof>& de) noexcept {
    generated::Msf<Order>::evaluate(xi, c.bx, c.by, c.s_rest, c.s_extension, e, dc, de);
  }
};

// The order the paper settles on (section 3.2), and the order that matches the exact model to
// double precision for bending angles up to 360 degrees.
using ModalPaper = Modal<11>;
using ModalFull = Modal<generated::msf_full_precision_order>;

}  // namespace modalkin
