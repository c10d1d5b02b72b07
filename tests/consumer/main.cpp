// Built against the installed package only: the headers, the config and, when asked for, modalkin::nlopt.
#include <cstdio>

#include <modalkin/modalkin.hpp>
#include <modalkin/paper/prototype.hpp>
#ifdef CONSUMER_POSE_SOLVER
#include <modalkin/ik/pose.hpp>
#endif

int main() {
  const auto arm = modalkin::paper::prototype_arm<double, modalkin::Modal<11>>();
  const auto q = decltype(arm)::Joints::Constant(0.03);
  const auto T = modalkin::tip_pose(arm, q);
  std::printf("tip z = %.6f m\n", T.translation().z());
#ifdef CONSUMER_POSE_SOLVER
  const auto fit = modalkin::solve_pose(arm, T, decltype(arm)::Joints::Zero());
#else
  const auto fit = modalkin::solve_position(arm, T.translation(), decltype(arm)::Joints::Zero());
#endif
  return (T.translation().z() > 0.5 && fit.position_error < 1e-3) ? 0 : 1;
}
