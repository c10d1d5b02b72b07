// Built against the installed package only: the headers, the config and modalkin::nlopt must all work.
#include <cstdio>

#include <modalkin/ik/pose.hpp>
#include <modalkin/modalkin.hpp>

int main() {
  const auto arm = modalkin::prototype_arm<double, modalkin::Modal<11>>();
  const auto q = decltype(arm)::Joints::Constant(0.03);
  const auto T = arm.tip_pose(q);
  std::printf("tip z = %.6f m\n", T.translation().z());
  const auto fit = modalkin::solve_pose(arm, T, decltype(arm)::Joints::Zero());
  return (T.translation().z() > 0.5 && fit.position_error < 1e-3) ? 0 : 1;
}
