#pragma once
// diagnose(arm, q, xi): why q and xi are not accepted by the kinematics ("" when they are), naming the
// argument at fault and its value; and the throwing wrappers' one check. Off the hot path: strings.

#include <sstream>
#include <stdexcept>
#include <string>

#include "modalkin/arm/arm_traits.hpp"
#include "modalkin/core/status.hpp"
#include "modalkin/core/validation.hpp"

namespace modalkin {

template <class A>
std::string diagnose(const A& arm, const typename A::Joints& q, const typename A::Scalar& xi) {
  using Scalar = typename A::Scalar;
  std::ostringstream m;
  if (q.size() != arm.num_joints()) {
    m << "q has " << q.size() << " entries; this arm needs " << arm.num_joints() << " (" << A::kDof << " per section, "
      << arm.num_sections() << " sections)";
  } else if (!q.allFinite()) {
    int j = 0;
    while (detail::is_finite(q[j])) ++j;
    m << "q[" << j << "] (section " << j / A::kDof + 1 << ", " << A::Kind::joint_name(j % A::kDof) << ") = " << q[j]
      << ": q must be finite";
  } else if (!detail::is_finite(xi)) {
    m << "xi = " << xi << ": xi must be finite";
  } else if (!(xi >= Scalar(0) && xi <= Scalar(arm.num_sections()))) {
    m << "xi = " << xi << " is outside [0, " << arm.num_sections() << "]";
  }
  return m.str();
}

namespace detail {
// Throws std::invalid_argument from a status that is not ok: the argument at fault, or the overflow.
template <class A>
void require_ok(Status s, const A& arm, const char* what, const typename A::Joints& q, const typename A::Scalar& xi) {
  if (s == Status::ok) return;
  std::string why = diagnose(arm, q, xi);
  if (why.empty()) {  // the arguments were fine: the model overflowed
    std::ostringstream m;
    m << "the " << A::Model::name() << " model overflowed at max |q| = " << q.cwiseAbs().maxCoeff()
      << " (far outside any actuator's range)";
    why = m.str();
  }
  throw std::invalid_argument(std::string("modalkin: ") + what + ": " + why);
}
}  // namespace detail

}  // namespace modalkin
