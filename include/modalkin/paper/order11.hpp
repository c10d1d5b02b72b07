#pragma once
// The paper's own truncation: its "order 11" (Tables 1 and 3) keeps the rotation elements to total
// degree <= 10 and the position elements to <= 9 (docs/mathematics.md, "The mode shape functions"),
// where our Modal<N> keeps every element to degree <= N. ModalMixed<R, P> is that rule, for
// reproducing the paper's tables; it costs two MSF evaluations, so it is for analysis, not control.

#include "modalkin/models/modal.hpp"

namespace modalkin::paper {

template <int RotationOrder, int PositionOrder>
struct ModalMixed {
  static constexpr const char* name() { return "msf_mixed"; }
  static constexpr bool singularity_free = true;
  static constexpr bool evaluates_on_lanes = false;

  template <class Scalar>
  static void evaluate(const Configuration<Scalar>& c, const Scalar& xi, ElementVector<Scalar>& e) noexcept {
    ElementVector<Scalar> position;
    Modal<RotationOrder>::evaluate(c, xi, e);
    Modal<PositionOrder>::evaluate(c, xi, position);
    e.template tail<3>() = position.template tail<3>();
  }
  template <class Scalar, int Dof>
  static void evaluate(const Configuration<Scalar>& c, const Scalar& xi, ElementVector<Scalar>& e,
                       const ConfigurationJacobian<Scalar, Dof>& dc, ElementPartials<Scalar, Dof>& de) noexcept {
    ElementVector<Scalar> position;
    ElementPartials<Scalar, Dof> dposition;
    Modal<RotationOrder>::evaluate(c, xi, e, dc, de);
    Modal<PositionOrder>::evaluate(c, xi, position, dc, dposition);
    e.template tail<3>() = position.template tail<3>();
    de.template bottomRows<3>() = dposition.template bottomRows<3>();
  }
};

// The paper's "order 11", as it reproduces Table 1 to the printed digits.
using PaperOrder11 = ModalMixed<10, 9>;

}  // namespace modalkin::paper
