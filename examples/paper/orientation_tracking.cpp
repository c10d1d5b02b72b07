// Figure 19: kinematic decoupling (section 5.4). (a)-(c) the tip tracks the line
// p(t) = [0.3 - 0.2t, 0.1, 0.2 + 0.25t] at three fixed ZXZ orientations; (d) the tip holds the point
// [0, -0.2, 0.3] while its orientation sweeps phi(t) = [pi/2 (2 - t), 0, 0].
// Frames as we read the paper by default: base {O}, tip = Theta_3 of eq. (22) with its three Rz(pi/3)
// offsets. With them (a) and (c) lie outside the realizable workspace: those points report the closest
// realizable pose (figure19_frames confirms each with an independent multistart). `--reading N` runs
// another reading of the frames (examples/paper/figure19_study.hpp; N = 8: no joint offsets, where (a) is
// reachable throughout).
#include <string>

#include "example_support.hpp"
#include "modalkin/ik/pose.hpp"
#include "modalkin/modalkin.hpp"
#include "modalkin/paper/prototype.hpp"
#include "figure19_study.hpp"
#include "modalkin/paper/scenarios.hpp"

namespace mk = modalkin;
using Arm = mk::Arm<double, 3, mk::Modal<11>>;

int main(int argc, char** argv) {
  const auto args = example::parse(argc, argv);
  const auto readings = mk::paper::frame_readings();
  if (args.reading >= static_cast<int>(readings.size())) {
    return example::verdict("orientation_tracking", false,
                            "--reading takes 0 to " + std::to_string(readings.size() - 1));
  }
  const auto& reading = readings[static_cast<std::size_t>(args.reading < 0 ? 0 : args.reading)];
  const Arm arm = mk::paper::prototype_arm<double, mk::Modal<11>>(reading.joint_offset_angle);
  mk::PoseOptions options;
  options.frame = reading.tip_frame;
  const int n = args.short_run ? 8 : 25;
  example::Csv path(
      args.out / "orientation_tracking.csv",
      "case,point,t,target_x,target_y,target_z,tip_x,tip_y,tip_z,position_error,orientation_error,status");
  example::Csv arms(args.out / "orientation_tracking_arms.csv", example::kFrameHeader);
  const auto orientations = mk::paper::line_orientations();
  bool ok = true;
  std::string summary;
  Arm::Frames frames(31);
  for (int c = 0; c < 4; ++c) {
    const std::string name = std::string(1, char('a' + c));
    Arm::Joints q = Arm::Joints::Constant(0.03);
    int reached = 0;
    double worst_dp = 0, worst_dtheta = 0;
    const auto ts = mk::paper::samples(n);
    for (int k = 0; k < n; ++k) {
      const double t = ts[static_cast<std::size_t>(k)];
      const Eigen::Vector3d p = c < 3 ? mk::paper::line_point(t) : mk::paper::sweep_position();
      const Eigen::Vector3d zxz = c < 3 ? orientations[static_cast<std::size_t>(c)] : mk::paper::sweep_orientation(t);
      const auto r = mk::solve_pose(arm, p, mk::paper::target_rotation(reading, zxz), q, options);
      const bool hit = r.ok() && r.position_error <= 1e-6 && r.orientation_error <= 1e-5;
      reached += hit ? 1 : 0;
      worst_dp = std::max(worst_dp, double(r.position_error));
      worst_dtheta = std::max(worst_dtheta, double(r.orientation_error));
      if (hit) q = r.q;  // warm start along the path from reached points only
      const auto tip = mk::tip_pose(arm, r.q, reading.tip_frame);
      ok = ok && mk::within_limits(arm, r.q) && tip.matrix().allFinite() && r.status != mk::SolveStatus::invalid_input;
      std::fprintf(path.get(), "%s,%d,%.4f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.3e,%.3e,%s\n", name.c_str(), k, t, p.x(),
                   p.y(), p.z(), tip.translation().x(), tip.translation().y(), tip.translation().z(), r.position_error,
                   r.orientation_error, mk::to_string(r.status));
      if (k % (n / 4) == 0 || k == n - 1) {
        mk::try_backbone(arm, r.q, frames.data(), 31);
        for (int m = 0; m < 31; ++m) example::write_frame(arms.get(), name + std::to_string(k), m, frames[m]);
      }
    }
    if (c == 3 && args.reading < 0) ok = ok && reached == n;  // under eq. 22 the sweep is realizable all the way
    summary += "(" + name + ") " + std::to_string(reached) + "/" + std::to_string(n) + " reached, worst " +
        example::sci(worst_dp) + " m " + example::sci(worst_dtheta) + " rad; ";
  }
  return example::verdict("orientation_tracking", ok, "frames: " + reading.name + "; " + summary);
}
