// The C++ fragments of docs/ (batch, calibration, dynamics, kinds and models, sensing), compiled and
// run as written: CMake copies each page's first cpp block into docs_fragments/<page>.inc, its
// #include lines left to this file, and each test gives the fragment the names its page's prose
// defines (a recorded sample, a tracker's frames, the state of a dynamics step), then checks what
// the fragment computed.

#include <gtest/gtest.h>

#include <cstddef>
#include <type_traits>
#include <vector>

#include "modalkin/batch/batch.hpp"
#include "modalkin/calibration/calibrate.hpp"
#include "modalkin/dynamics/dynamics.hpp"
#include "modalkin/ik/pose.hpp"
#include "modalkin/modalkin.hpp"
#include "modalkin/paper/prototype.hpp"
#include "modalkin/paper/prototype_dynamics.hpp"
#include "modalkin/sensing/shape_sensing.hpp"

namespace mk = modalkin;

TEST(DocsFragments, Batch) {
#include "docs_fragments/batch.inc"
  EXPECT_EQ(ok, M);
  for (std::size_t r = 0; r < M; r += 9973) EXPECT_TRUE(solutions[r].status == mk::SolveStatus::converged);
}

TEST(DocsFragments, Calibration) {
  // docs/calibration.md: an arm as drawn, and one recorded pose of it (the tips seen at a command).
  using Arm = mk::Arm<double, 2, mk::Exact>;
  const Arm nominal_arm(
      Arm::SectionList{mk::paper::prototype_section<double>(), mk::paper::prototype_section<double>()});
  const Eigen::VectorXd command = Eigen::VectorXd::Constant(6, 0.02);
  mk::Observationsd observations;
  for (const double xi : {1.0, 2.0})
    observations.frames.push_back({xi, mk::pose(nominal_arm, Arm::Joints(command), xi), Eigen::Isometry3d::Identity()});
#include "docs_fragments/calibration.inc"
  EXPECT_LT(c.position_rms, 1e-9);  // the arm as drawn fits what it would be seen doing
}

TEST(DocsFragments, Dynamics) {
  // docs/dynamics.md: a state (which the step advances), the forces on it, and where the statics starts.
  using Joints = Eigen::Matrix<double, 9, 1>;
  Joints q = Joints::Constant(0.03), v = Joints::Zero(), tau = Joints::Constant(21.0), q_ddot, q_rest = q;
#include "docs_fragments/dynamics.inc"
  EXPECT_EQ(s, mk::Status::ok);
  EXPECT_TRUE(q_ddot.allFinite());
  EXPECT_NE(step, mk::StepStatus::invalid_input);
  EXPECT_NE(rest, mk::StaticsStatus::invalid_input);
}

TEST(DocsFragments, KindsAndModels) {
  // docs/kinds_and_models.md: two tendon-pair sections, an offset after each, and a pose to reach.
  using Chain = mk::Arm<double, 2, mk::Modal<11>, mk::TendonPairs>;
  const auto proximal = mk::TendonPairsParametersd{}.with_length(0.15).with_radius(0.01).with_max_pull(0.01);
  const auto distal = mk::TendonPairsParametersd{}.with_length(0.12).with_radius(0.008).with_max_pull(0.008);
  Chain::OffsetList offsets;
  offsets.fill(Eigen::Isometry3d::Identity());
  const Eigen::Isometry3d target =
      mk::tip_pose(mk::RoutedArm<Chain>(Chain({proximal, distal}, offsets)), Chain::Joints::Constant(0.004).eval());
#include "docs_fragments/kinds_and_models.inc"
  EXPECT_TRUE(result.ok()) << mk::to_string(result.status);
}

TEST(DocsFragments, Sensing) {
  // docs/sensing.md: an arm, its section tips seen by a tracker placed in the world, the last estimate.
  using Arm = mk::Arm<double, 3, mk::Modal<11>>;
  const Arm arm = mk::paper::prototype_arm<double, mk::Modal<11>>();
  Eigen::Isometry3d world_from_tracker = Eigen::Isometry3d::Identity();
  world_from_tracker.translate(Eigen::Vector3d(0.3, -0.1, 0.2))
      .rotate(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()));
  const Arm::Joints q = Arm::Joints::Constant(0.02), previous_q = Arm::Joints::Constant(0.019);
  std::vector<Eigen::Isometry3d, Eigen::aligned_allocator<Eigen::Isometry3d>> tip_frames;
  for (int k = 1; k <= 3; ++k)
    tip_frames.push_back(world_from_tracker.inverse() * mk::pose(arm, q, double(k), mk::JointFrame::before_offset));
#include "docs_fragments/sensing.inc"
  EXPECT_EQ(status, mk::SensingStatus::ok);
  EXPECT_LT((estimate.q - q).cwiseAbs().maxCoeff(), 1e-9);
}
