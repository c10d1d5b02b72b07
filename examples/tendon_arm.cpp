// A two-section tendon-driven arm: per section four tendons at 90 degrees (two antagonistic pairs,
// TendonPairs), the distal section's tendons routed through the proximal one (RoutedArm), so that a
// motor's pull is its tendon's shortening over every section it crosses. A pose path, traced by the
// arm itself along a smooth motor trajectory (so every pose is reachable), is followed from tendon
// commands: pose IK in motor space, warm-started from the previous point. Commanding those motors
// reproduces the path; the program checks that it does, to 1e-6 m and 1e-5 rad, within the motors' travel.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "example_support.hpp"
#include "modalkin/ik/pose.hpp"
#include "modalkin/modalkin.hpp"

namespace mk = modalkin;
using Sections = mk::Arm<double, 2, mk::Modal<11>, mk::TendonPairs>;
using Routed = mk::RoutedArm<Sections>;

int main(int argc, char** argv) {
  const auto args = example::parse(argc, argv);
  Sections::OffsetList offsets{Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity()};
  // The distal section's tendons sit between the proximal ones: its frame turned 45 degrees, 5 mm up.
  offsets[0].linear() = Eigen::AngleAxisd(EIGEN_PI / 4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  offsets[0].translation() = Eigen::Vector3d(0, 0, 0.005);
  const Routed arm(Sections({mk::TendonPairsParametersd{}.with_length(0.12).with_radius(0.008).with_max_pull(0.012),
                             mk::TendonPairsParametersd{}.with_length(0.10).with_radius(0.006).with_max_pull(0.009)},
                            offsets));
  const int points = args.short_run ? 40 : 200;
  const auto motors_at = [](double t) {  // m: a smooth loop inside the travel
    const double w = 2 * EIGEN_PI * t;
    Routed::Joints mu;
    mu << 0.009 * std::sin(w), 0.007 * (1 - std::cos(w)) - 0.004, 0.006 * std::sin(2 * w), 0.005 * std::cos(w);
    return mu;
  };

  example::Csv csv(args.out / "tendon_arm.csv",
                   "t,target_x,target_y,target_z,tip_x,tip_y,tip_z,position_error,orientation_error,"
                   "mu1,mu2,mu3,mu4,true_mu1,true_mu2,true_mu3,true_mu4,q1,q2,q3,q4,status,us");
  example::Csv arms(args.out / "tendon_arm_frames.csv", example::kFrameHeader);
  Routed::Joints command = arm.zero_joints();
  double worst_position = 0, worst_orientation = 0, total_us = 0;
  int converged = 0;
  bool within = true;
  for (int k = 0; k < points; ++k) {
    const double t = double(k) / (points - 1);
    const Eigen::Isometry3d target = mk::tip_pose(arm, motors_at(t));
    const auto started = std::chrono::steady_clock::now();
    const auto result = mk::solve_pose(arm, target, command);  // motor space, warm start
    const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - started).count();
    total_us += us;
    command = result.q;
    converged += result.status == mk::SolveStatus::converged;
    within = within && mk::within_limits(arm, command);
    // What the commanded motors do.
    const Eigen::Isometry3d tip = mk::tip_pose(arm, command);
    const double dp = (tip.translation() - target.translation()).norm();
    const double dtheta = mk::rotation_angle_between<double>(target.linear(), tip.linear());
    worst_position = std::max(worst_position, dp);
    worst_orientation = std::max(worst_orientation, dtheta);
    const Routed::Joints truth = motors_at(t), q = arm.section_joints(command);
    std::fprintf(csv.get(),
                 "%.4f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.3e,%.3e,%.7f,%.7f,%.7f,%.7f,%.7f,%.7f,%.7f,%.7f,"
                 "%.7f,%.7f,%.7f,%.7f,%d,%.1f\n",
                 t, target.translation().x(), target.translation().y(), target.translation().z(), tip.translation().x(),
                 tip.translation().y(), tip.translation().z(), dp, dtheta, command[0], command[1], command[2],
                 command[3], truth[0], truth[1], truth[2], truth[3], q[0], q[1], q[2], q[3], int(result.status), us);
    if (k % (points / 5) == 0) {
      const auto backbone = mk::backbone(arm, command, 41);
      for (int i = 0; i < 41; ++i) example::write_frame(arms.get(), "t" + std::to_string(k), i, backbone[i]);
    }
  }
  const bool ok = converged == points && within && worst_position <= 1e-6 && worst_orientation <= 1e-5;
  return example::verdict("tendon_arm", ok,
                          std::to_string(converged) + "/" + std::to_string(points) +
                              " poses from tendon commands, "
                              "worst " +
                              example::sci(worst_position) + " m and " + example::sci(worst_orientation) +
                              " rad, mean " + std::to_string(total_us / points) +
                              " us per pose; motors within travel: " + (within ? "yes" : "no"));
}
