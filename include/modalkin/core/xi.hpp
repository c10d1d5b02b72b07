#pragma once
// The xi notation along the arm (Table 2): xi in [0, N]; sections before ceil(xi) are whole, section
// ceil(xi) is at xi - (ceil(xi) - 1) of its length, the rest do not contribute. xi = 3.3 on four
// sections: sections 1-3 whole and 30 % of section 4.
//
// An integer xi = k > 0 lies on section k at xi_k = 1 (not on section k + 1 at xi_(k+1) = 0), and
// there two frames meet: section k's tip, and the same frame carried through section k's joint offset
// T_k^J (eq. 9), which is where section k + 1 is mounted. They are the same point only when T_k^J
// does not translate. JointFrame says which one a call means; the default, after_offset, is eq. (9)
// and (22) as the paper writes them (for k = N it includes the last offset: a tool offset). See
// docs/mathematics.md, "The xi rule and the two frames at a joint".

#include <cstdint>

namespace modalkin {

enum class JointFrame : std::uint8_t {
  after_offset,   // at integer xi = k: section k's tip times T_k^J (the mount of section k + 1)
  before_offset,  // at integer xi = k: section k's tip itself
};

constexpr const char* to_string(JointFrame f) {
  return f == JointFrame::after_offset ? "after_offset" : "before_offset";
}

template <class Scalar>
struct XiLocation {
  int section;   // 0-based index of the section the point lies on
  Scalar local;  // xi_i of that section, in [0, 1]; exactly 1 at a section's tip
};

// False when xi is not finite or lies outside [0, sections].
template <class Scalar>
bool locate_xi(const Scalar& xi, int sections, XiLocation<Scalar>& out) noexcept {
  if (!(xi >= Scalar(0) && xi <= Scalar(sections)) || sections < 1) return false;
  int index = 0;  // ceil(xi) - 1, by comparisons so that any scalar type works
  while (index + 1 < sections && xi > Scalar(index + 1)) ++index;
  out.section = index;
  out.local = xi - Scalar(index);
  return true;
}

// Whether section k's joint offset is applied for a point at `at` (k <= at.section).
template <class Scalar>
bool offset_applies(int k, const XiLocation<Scalar>& at, JointFrame frame) noexcept {
  if (k < at.section) return true;
  return at.local == Scalar(1) && frame == JointFrame::after_offset;
}

}  // namespace modalkin
