// A 1 kHz resolved-rate loop, the way the library runs inside a controller: every millisecond the
// Jacobian maps the tracking error and the target's velocity to actuator rates,
//   dq = J_v^T (J_v J_v^T + mu I)^-1 (v_target + gain * e),  q <- clamp(q + dq dt),
// with fixed-size types, no allocation and no exception in the loop. Reports the tracking error and the
// time per cycle (the loop runs as fast as it can; the time axis is simulated at 1 kHz).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/LU>

#include "example_support.hpp"
#include "modalkin/modalkin.hpp"
#include "modalkin/paper/prototype.hpp"

namespace mk = modalkin;
using Arm = mk::Arm<double, 3, mk::Modal<11>>;

int main(int argc, char** argv) {
  const auto args = example::parse(argc, argv);
  const Arm arm = mk::paper::prototype_arm<double, mk::Modal<11>>();
  const double dt = 1e-3, gain = 50.0, mu = 1e-6;
  const int cycles = args.short_run ? 2000 : 10000;  // seconds / 1000
  const Eigen::Vector3d centre(0.1, 0.0, 0.45);
  const auto target_at = [&](double t) {  // a 0.08 m circle, once every 4 s
    const double w = 2 * EIGEN_PI / 4;
    return std::pair{Eigen::Vector3d(centre + 0.08 * Eigen::Vector3d(std::cos(w * t), std::sin(w * t), 0)),
                     Eigen::Vector3d(0.08 * w * Eigen::Vector3d(-std::sin(w * t), std::cos(w * t), 0))};
  };
  // Start on the path: solve once at set-up (allowed to take its time).
  Arm::Joints q = mk::solve_position(arm, target_at(0).first, Arm::Joints::Constant(0.03)).q;
  Arm::Jacobian J;
  Eigen::Isometry3d tip;
  std::vector<double> cycle_us(static_cast<std::size_t>(cycles));  // allocated before the loop
  double worst_error = 0;
  example::Csv csv(args.out / "resolved_rate.csv", "cycle,t,target_x,target_y,target_z,tip_x,tip_y,tip_z,error,us");
  for (int k = 0; k < cycles; ++k) {
    const double t = k * dt;
    const auto [target, velocity] = target_at(t);
    const auto started = std::chrono::steady_clock::now();
    mk::try_jacobian(arm, q, 3.0, J, &tip);
    const Eigen::Vector3d e = target - tip.translation();
    const Eigen::Matrix<double, 3, 9> Jv = J.topRows<3>();
    Eigen::Matrix3d A = Jv * Jv.transpose();
    A.diagonal().array() += mu;
    const Eigen::Matrix<double, 9, 1> dq = Jv.transpose() * (A.inverse() * (velocity + gain * e));
    q += dq * dt;
    mk::project_to_limits(arm, q);
    cycle_us[static_cast<std::size_t>(k)] =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - started).count();
    if (t > 0.5) worst_error = std::max(worst_error, e.norm());  // after the start transient
    if (k % 10 == 0) {
      std::fprintf(csv.get(), "%d,%.3f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.3e,%.3f\n", k, t, target.x(), target.y(),
                   target.z(), tip.translation().x(), tip.translation().y(), tip.translation().z(), e.norm(),
                   cycle_us[static_cast<std::size_t>(k)]);
    }
  }
  std::sort(cycle_us.begin(), cycle_us.end());
  const double median = cycle_us[cycle_us.size() / 2], worst = cycle_us.back();
  const bool ok = worst_error < 1e-3 && mk::within_limits(arm, q) && median < 1000.0;
  return example::verdict("resolved_rate", ok,
                          "tracking error after 0.5 s at most " + example::sci(worst_error) + " m; cycle median " +
                              std::to_string(median) + " us, worst " + std::to_string(worst) + " us (budget 1000 us)");
}
