#pragma once
// Deterministic, well-spread start points for restarts: a Halton sequence in the box of joint limits,
// projected onto the feasible set (a disk of bending is not a box).

#include "modalkin/arm/feasible_set.hpp"

namespace modalkin::detail {

inline double radical_inverse(int index, int base) noexcept {
  double result = 0.0, scale = 1.0 / base;
  for (int i = index; i > 0; i /= base, scale /= base) result += (i % base) * scale;
  return result;
}

// Point `index` (>= 1) of the Halton sequence, coordinate j mapped onto [lo_j, hi_j], for the first
// `active` joints; the others (sections beyond the solved point, which cannot move it) keep their value.
template <class Arm>
void halton_start(const Arm& arm, int index, typename Arm::Joints& q, int active) noexcept {
  constexpr int primes[] = {2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53, 59, 61, 67, 71, 73, 79, 83, 89};
  for (int j = 0; j < active && j < arm.num_joints(); ++j) {
    typename Arm::SectionJoints lower, upper;
    section_limits(arm, j / Arm::kDof, lower, upper);
    const double u = radical_inverse(index, primes[j % 24]);
    q[j] = lower[j % Arm::kDof] + typename Arm::Scalar(u) * (upper[j % Arm::kDof] - lower[j % Arm::kDof]);
  }
  project_to_limits(arm, q);
}

// Joints that can move the frame at xi: those of the sections up to the one xi lies on.
template <class Arm>
int joints_up_to(const Arm& arm, double xi) noexcept {
  int section = 0;
  while (section + 1 < arm.num_sections() && xi > section + 1) ++section;
  return Arm::kDof * (section + 1);
}

}  // namespace modalkin::detail
