#pragma once
// The xi notation along the arm (Table 2): xi in [0, N]; sections before ceil(xi) are whole, section
// ceil(xi) is at xi - (ceil(xi) - 1) of its length, the rest do not contribute. xi = 3.3 on four
// sections: sections 1-3 whole and 30 % of section 4. An integer xi = k > 0 is the tip of section k
// (not the base of section k + 1): both are the same point, and the first keeps xi_k in (0, 1].

namespace modalkin {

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

}  // namespace modalkin
