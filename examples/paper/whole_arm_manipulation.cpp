// Figure 20 (b): whole-arm manipulation with a 4-section arm. Section 4 stays curled around the object
// (its actuators fixed); sections 1-3 carry it: the frame at xi = 3 (the grip) follows a path at a
// fixed orientation, like a bucket that must not spill. Pose IK at a point along the arm (options.xi).
#include <string>

#include "example_support.hpp"
#include "modalkin/ik/pose.hpp"
#include "modalkin/modalkin.hpp"
#include "modalkin/paper/prototype.hpp"

namespace mk = modalkin;
using Arm = mk::Arm<double, 4, mk::Modal<11>>;

int main(int argc, char** argv) {
  const auto args = example::parse(argc, argv);
  const Arm arm = mk::paper::prototype_arm<double, mk::Modal<11>, 4>();
  Arm::Joints q = Arm::Joints::Constant(0.02);
  q.tail<3>() << 0.0, 0.06, 0.06;  // the grasping section: fully bent about the object
  const Arm::Joints grasp = q;
  mk::PoseOptions options;
  options.xi = 3.0;
  q.head<9>() << 0.0, 0.03, 0.03, 0.03, 0.0, 0.03, 0.02, 0.02, 0.0;  // a reachable grip to start from
  const Eigen::Isometry3d start = mk::pose(arm, q, 3.0);
  const Eigen::Matrix3d level = start.linear();  // the object's orientation, held all along
  const int n = args.short_run ? 8 : 30;
  example::Csv path(args.out / "whole_arm.csv",
                    "point,target_x,target_y,target_z,grip_x,grip_y,grip_z,position_error,orientation_error,status");
  example::Csv arms(args.out / "whole_arm_arms.csv", example::kFrameHeader);
  Arm::Frames frames(41);
  int reached = 0;
  double worst_dp = 0, worst_dtheta = 0;
  bool ok = true;
  for (int k = 0; k < n; ++k) {
    const double t = double(k) / (n - 1);
    const Eigen::Vector3d p = start.translation() + (t - 0.5) * Eigen::Vector3d(0.08, 0.08, -0.04);
    const auto r = mk::solve_pose(arm, p, level, q, options);
    reached += r.ok() ? 1 : 0;
    worst_dp = std::max(worst_dp, double(r.position_error));
    worst_dtheta = std::max(worst_dtheta, double(r.orientation_error));
    if (r.ok()) q = r.q;
    const auto grip = mk::pose(arm, r.q, 3.0);
    ok = ok && mk::within_limits(arm, r.q) && grip.matrix().allFinite() &&
        (r.q.tail<3>() - grasp.tail<3>()).norm() < 1e-12;
    std::fprintf(path.get(), "%d,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.3e,%.3e,%s\n", k, p.x(), p.y(), p.z(),
                 grip.translation().x(), grip.translation().y(), grip.translation().z(), r.position_error,
                 r.orientation_error, mk::to_string(r.status));
    if (k % (n / 4) == 0 || k == n - 1) {
      mk::try_backbone(arm, r.q, frames.data(), 41);
      for (int m = 0; m < 41; ++m) example::write_frame(arms.get(), "carry" + std::to_string(k), m, frames[m]);
    }
  }
  ok = ok && reached == n;
  return example::verdict("whole_arm_manipulation", ok,
                          std::to_string(reached) + "/" + std::to_string(n) +
                              " path points at fixed orientation, worst " + example::sci(worst_dp) + " m " +
                              example::sci(worst_dtheta) + " rad; grasp held");
}
