// Figure 20 (a): object inspection. The tip carries a camera along a path at a fixed standoff from a
// sphere's surface while aiming at the sphere's centre (position plus the tip's z axis; the roll about
// it is free), solved with mk::solve_aim.
#include <cmath>
#include <string>

#include "example_support.hpp"
#include "modalkin/ik/pose.hpp"
#include "modalkin/modalkin.hpp"
#include "modalkin/paper/prototype.hpp"

namespace mk = modalkin;
using Arm = mk::Arm<double, 3, mk::Modal<11>>;

int main(int argc, char** argv) {
  const auto args = example::parse(argc, argv);
  const Arm arm = mk::paper::prototype_arm<double, mk::Modal<11>>();
  const Eigen::Vector3d centre(0.3, 0.0, 0.3);
  const double radius = 0.05, standoff = 0.05;
  const int n = args.short_run ? 8 : 30;
  example::Csv path(args.out / "inspection.csv",
                    "point,target_x,target_y,target_z,tip_x,tip_y,tip_z,position_error,aim_error,status");
  example::Csv arms(args.out / "inspection_arms.csv", example::kFrameHeader);
  {
    example::Csv sphere(args.out / "inspection_sphere.csv", "x,y,z,radius");
    std::fprintf(sphere.get(), "%.6f,%.6f,%.6f,%.6f\n", centre.x(), centre.y(), centre.z(), radius);
  }
  Arm::Joints q = Arm::Joints::Constant(0.03);
  Arm::Frames frames(31);
  int reached = 0;
  double worst_dp = 0, worst_aim = 0;
  bool ok = true;
  for (int k = 0; k < n; ++k) {
    // An arc over the side of the sphere that faces the arm, at radius + standoff from the centre.
    const double s = -0.8 + 1.6 * k / (n - 1);
    const Eigen::Vector3d dir(-std::cos(s) * std::cos(0.5), std::sin(s), -std::cos(s) * std::sin(0.5));
    const Eigen::Vector3d p = centre + (radius + standoff) * dir;
    const auto r = mk::solve_aim(arm, p, Eigen::Vector3d(centre - p), q);
    const bool hit = r.ok();
    reached += hit ? 1 : 0;
    worst_dp = std::max(worst_dp, double(r.position_error));
    worst_aim = std::max(worst_aim, double(r.orientation_error));
    if (hit) q = r.q;
    const auto tip = mk::tip_pose(arm, r.q);
    ok = ok && mk::within_limits(arm, r.q) && tip.matrix().allFinite();
    std::fprintf(path.get(), "%d,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.3e,%.3e,%s\n", k, p.x(), p.y(), p.z(),
                 tip.translation().x(), tip.translation().y(), tip.translation().z(), r.position_error,
                 r.orientation_error, mk::to_string(r.status));
    if (k % (n / 4) == 0 || k == n - 1) {
      mk::try_backbone(arm, r.q, frames.data(), 31);
      for (int m = 0; m < 31; ++m) example::write_frame(arms.get(), "inspect" + std::to_string(k), m, frames[m]);
    }
  }
  ok = ok && reached == n;
  return example::verdict("inspection", ok,
                          std::to_string(reached) + "/" + std::to_string(n) + " viewpoints reached, worst " +
                              example::sci(worst_dp) + " m and " + example::sci(worst_aim) + " rad of aim");
}
