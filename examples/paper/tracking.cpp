// Figures 17 and 18: position IK along the spiral and the arc of section 5.3, 100 points each,
// warm-started from the previous point (from a seeded random pose at the first), with the solve time of
// every point. Both end in the all-l_max straight pose.
#include <chrono>
#include <random>
#include <string>

#include "example_support.hpp"
#include "modalkin/modalkin.hpp"
#include "modalkin/paper/prototype.hpp"
#include "modalkin/paper/scenarios.hpp"

namespace mk = modalkin;
using Arm = mk::Arm<double, 3, mk::Modal<11>>;

int main(int argc, char** argv) {
  const auto args = example::parse(argc, argv);
  const Arm arm = mk::paper::prototype_arm<double, mk::Modal<11>>();
  const int n = args.short_run ? 25 : 100;
  example::Csv path(args.out / "tracking.csv",
                    "trajectory,point,t,target_x,target_y,target_z,tip_x,tip_y,tip_z,error,us,iterations,status");
  example::Csv arms(args.out / "tracking_arms.csv", example::kFrameHeader);
  bool ok = true;
  std::string summary;
  Arm::Frames frames(31);
  for (const auto& [name, trajectory] :
       {std::pair{"spiral", &mk::paper::spiral_point}, std::pair{"arc", &mk::paper::arc_point}}) {
    std::mt19937_64 rng(18);
    std::uniform_real_distribution<double> u(0.0, 0.06);
    Arm::Joints q;
    for (int j = 0; j < 9; ++j) q[j] = u(rng);
    int converged = 0;
    double worst = 0;
    const auto ts = mk::paper::samples(n);
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector3d target = trajectory(ts[static_cast<std::size_t>(k)]);
      const auto started = std::chrono::steady_clock::now();
      const auto r = mk::solve_position(arm, target, q);
      const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - started).count();
      q = r.q;
      const Eigen::Vector3d tip = mk::tip_pose(arm, q).translation();
      converged += r.ok() ? 1 : 0;
      worst = std::max(worst, double(r.position_error));
      ok = ok && mk::within_limits(arm, q) && tip.allFinite();
      std::fprintf(path.get(), "%s,%d,%.4f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.3e,%.3f,%d,%s\n", name, k,
                   ts[static_cast<std::size_t>(k)], target.x(), target.y(), target.z(), tip.x(), tip.y(), tip.z(),
                   r.position_error, us, r.iterations, mk::to_string(r.status));
      if (k % (n / 5) == 0 || k == n - 1) {  // a few arm shapes along the way
        mk::try_backbone(arm, q, frames.data(), 31);
        for (int m = 0; m < 31; ++m)
          example::write_frame(arms.get(), std::string(name) + std::to_string(k), m, frames[m]);
      }
    }
    ok = ok && converged == n && worst <= 1e-6;
    summary += std::string(name) + " " + std::to_string(converged) + "/" + std::to_string(n) + " worst " +
        example::sci(worst) + " m; ";
  }
  return example::verdict("tracking", ok, summary);
}
