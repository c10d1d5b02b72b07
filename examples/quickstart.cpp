// Quickstart, the way a controller uses modalkin: build the arm once at start-up (this may throw on
// bad parameters), then run a fixed-size, allocation-free, exception-free loop of pose, Jacobian and
// IK calls that check a status instead.
#include <chrono>
#include <cmath>
#include <string>

#include "example_support.hpp"
#include "modalkin/modalkin.hpp"
#include "modalkin/paper/prototype.hpp"

namespace mk = modalkin;
using Arm = mk::Arm<double, 3, mk::Modal<11>>;

int main(int argc, char** argv) {
  const auto args = example::parse(argc, argv);
  const Arm arm = mk::paper::prototype_arm<double, mk::Modal<11>>();  // set-up: validated here

  // The loop: a target that moves on a small circle; each cycle solves IK warm-started from the last.
  Arm::Joints q = Arm::Joints::Constant(0.03);
  Arm::Jacobian J;
  Eigen::Isometry3d tip;
  const int cycles = args.short_run ? 200 : 2000;
  int converged = 0;
  double worst = 0, total_us = 0;
  example::Csv csv(args.out / "quickstart.csv", "cycle,target_x,target_y,target_z,tip_x,tip_y,tip_z,error,us");
  for (int k = 0; k < cycles; ++k) {
    const double t = 0.001 * k;
    const Eigen::Vector3d target(0.15 + 0.05 * std::cos(2 * EIGEN_PI * t), 0.05 * std::sin(2 * EIGEN_PI * t), 0.45);
    const auto started = std::chrono::steady_clock::now();
    const auto ik = mk::solve_position(arm, target, q);              // noexcept, no allocation
    const mk::Status s = mk::try_jacobian(arm, ik.q, 3.0, J, &tip);  // J and the tip pose together
    const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - started).count();
    if (s != mk::Status::ok) return example::verdict("quickstart", false, "jacobian rejected its input");
    q = ik.q;
    converged += ik.ok() ? 1 : 0;
    worst = std::max(worst, double(ik.position_error));
    total_us += us;
    std::fprintf(csv.get(), "%d,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.3e,%.3f\n", k, target.x(), target.y(), target.z(),
                 tip.translation().x(), tip.translation().y(), tip.translation().z(), ik.position_error, us);
  }
  const bool ok = converged == cycles && worst <= 1e-6 && mk::within_limits(arm, q);
  return example::verdict("quickstart", ok,
                          std::to_string(converged) + "/" + std::to_string(cycles) + " cycles converged, worst " +
                              example::sci(worst) + " m, mean " + std::to_string(total_us / cycles) + " us per cycle");
}
