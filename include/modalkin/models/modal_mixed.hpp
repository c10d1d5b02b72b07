#pragma once
// The paper's own truncation: its "order 11" (Tables 1 and 3) keeps the rotation elements to total
// degree <= 10 and the position elements to <= 9 (docs/mathematics.md, "The mode shape functions"),
// where our Modal<N> keeps every element to degree <= N. ModalMixed<R, P> is that rule, for
// reproducing the paper's tables; it costs two MSF evaluations, so it is for analysis, not control.

#include "modalkin/models/modal.hpp"

namespace modalkin {

template <int RotationOrder, int PositionOrder>
struct ModalMixed {
  static constexpr const char* name() { return "msf_mixed"; }
  static constexpr bool singularity_free = true;

  template <class Scalar>
  static void evaluate(const SectionParameters<Scalar>& s, const Vector3<Scalar>& q, const Scalar& xi,
                       ElementVector<Scalar>& e, ElementPartials<Scalar>* de = nullptr) noexcept {
    ElementVector<Scalar> position;
    ElementPartials<Scalar> dposition;
    Modal<RotationOrder>::evaluate(s, q, xi, e, de);
    Modal<PositionOrder>::evaluate(s, q, xi, position, de != nullptr ? &dposition : nullptr);
    e.template tail<3>() = position.template tail<3>();
    if (de != nullptr) de->template bottomRows<3>() = dposition.template bottomRows<3>();
  }
};

// The paper's "order 11", as it reproduces Table 1 to the printed digits.
using PaperOrder11 = ModalMixed<10, 9>;

}  // namespace modalkin
