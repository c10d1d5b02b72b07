#pragma once
// Figure 19's frames (section 5.4): which reading of the paper's frames makes its lines reachable.
// A reading fixes what the paper leaves ambiguous:
//  - the joint offset between sections: pi/3 (eq. 22), pi/6 (Figure 14's caption), or none (the
//    public multisection MATLAB code of the authors' lab chains sections without one);
//  - the tip frame: after the last section's offset (eq. 22 as written) or before it;
//  - the target orientation: Rz(alpha) Rx(beta) Rz(gamma) as eq. (14) states and its inverse
//    formulas confirm, or its inverse (the base seen from the tip: a frame-direction slip).
// For each reading, the line of Figure 19 (a)-(c) and the sweep (d) are tracked point by point, and
// every point the solver does not reach is checked by an independent multistart (SLSQP from seeded
// uniform starts, where the tracker uses L-BFGS warm-started): "unreachable" is claimed only where that
// search finds nothing better. Link modalkin::nlopt.

#include <random>
#include <string>
#include <vector>

#include "modalkin/shape/euler_zxz.hpp"
#include "modalkin/ik/pose.hpp"
#include "modalkin/paper/scenarios.hpp"
#include "modalkin/paper/prototype.hpp"

namespace modalkin::paper {

struct FrameReading {
  std::string name;
  double joint_offset_angle;  // rad, between adjacent sections (and after the last)
  JointFrame tip_frame;       // at xi = 3: after the last offset (eq. 22) or before it
  bool inverse_target;        // the target rotation transposed
};

// The readings of the study, eq. 22 first (the default everywhere).
inline std::vector<FrameReading> frame_readings() {
  std::vector<FrameReading> r;
  for (const auto& [label, angle] : {std::pair<const char*, double>{"pi/3", kPi / 3}, {"pi/6", kPi / 6}, {"0", 0.0}}) {
    for (JointFrame frame : {JointFrame::after_offset, JointFrame::before_offset}) {
      if (angle == 0.0 && frame == JointFrame::before_offset) continue;  // the same as after with no offset
      for (bool inverse : {false, true}) {
        std::string name = std::string("offset ") + label;
        if (angle != 0.0) name += frame == JointFrame::after_offset ? ", tip after it" : ", tip before it";
        name += inverse ? ", R^T" : "";
        r.push_back({name, angle, frame, inverse});
      }
    }
  }
  return r;
}

// Target rotation of a ZXZ triple under a reading.
inline Eigen::Matrix3d target_rotation(const FrameReading& reading, const Eigen::Vector3d& zxz) {
  const Eigen::Matrix3d R = rotation_from_zxz(zxz);
  return reading.inverse_target ? Eigen::Matrix3d(R.transpose()) : R;
}

// Figure 19 (a)-(c): the line at orientation c; (d), c = 3: the sweep at a fixed point.
inline Eigen::Vector3d figure19_position(int line, double t) { return line < 3 ? line_point(t) : sweep_position(); }
inline Eigen::Vector3d figure19_zxz(int line, double t) {
  return line < 3 ? line_orientations()[static_cast<std::size_t>(line)] : sweep_orientation(t);
}

struct LineResult {
  int points = 0;
  int reached = 0;                                   // within 1e-6 m and 1e-5 rad
  int confirmed = 0;                                 // unreached points where the multistart found nothing better
  double worst_position = 0, worst_orientation = 0;  // over the unreached points
  std::vector<double> objective_gap;  // per unreached point: (ours - multistart) / ours, <= 1e-3 to confirm
};

inline constexpr double kReachedPosition = 1e-6, kReachedOrientation = 1e-5;

template <class Arm>
double pose_objective(const Arm& arm, const typename Arm::Joints& q, const Eigen::Vector3d& p, const Eigen::Matrix3d& R,
                      JointFrame frame, double weight) {
  const auto T = modalkin::pose(arm, q, double(arm.num_sections()), frame);
  return (T.translation() - p).squaredNorm() + weight * weight * (T.linear() - R).squaredNorm() / 2;
}

// The smallest objective an independent multistart finds: SLSQP, no restarts, from `starts` seeded
// uniform points of the actuator box.
template <class Arm>
double multistart_objective(const Arm& arm, const Eigen::Vector3d& p, const Eigen::Matrix3d& R, JointFrame frame,
                            int starts, unsigned seed) {
  PoseOptions options;
  options.algorithm = PoseAlgorithm::slsqp;
  options.restarts = 0;
  options.max_evaluations = 400;
  options.frame = frame;
  std::mt19937_64 rng(seed);
  double best = INFINITY;
  for (int s = 0; s < starts; ++s) {
    typename Arm::Joints q0(arm.num_joints());
    for (int j = 0; j < arm.num_joints(); ++j) {
      const auto& sec = arm.sections()[static_cast<std::size_t>(j / 3)];
      // mt19937_64's output mapped by hand (the standard fixes it; distributions differ by library)
      q0[j] = sec.l_min + double(rng() >> 11) * 0x1p-53 * (sec.l_max - sec.l_min);
    }
    const auto r = solve_pose(arm, p, R, q0, options);
    best = std::min(best, pose_objective(arm, r.q, p, R, frame, options.orientation_weight));
  }
  return best;
}

// Tracks line `line` at `points` samples, warm-started from reached points (as a tracking controller
// would), under `reading`, on the prototype with the model of `Arm`. `on_point(t, result)` sees
// every solve (for CSV output); pass nullptr-like no-op lambdas when not needed. `max_time` bounds each
// solve's wall time (tests pass infinity: their outcome then depends on evaluation counts alone).
template <class Model, class OnPoint>
LineResult track_figure19_line(const FrameReading& reading, int line, int points, int multistart_starts,
                               OnPoint&& on_point, double max_time = 0.2) {
  const auto arm = prototype_arm<double, Model>(reading.joint_offset_angle);
  using Arm = std::decay_t<decltype(arm)>;
  PoseOptions options;
  options.frame = reading.tip_frame;
  options.max_time = max_time;
  LineResult out;
  typename Arm::Joints q = Arm::Joints::Constant(0.03);
  for (double t : samples(points)) {
    const Eigen::Vector3d p = figure19_position(line, t);
    const Eigen::Matrix3d R = target_rotation(reading, figure19_zxz(line, t));
    const auto r = solve_pose(arm, p, R, q, options);
    on_point(t, arm, r);
    ++out.points;
    if (r.position_error <= kReachedPosition && r.orientation_error <= kReachedOrientation) {
      ++out.reached;
      q = r.q;
      continue;
    }
    out.worst_position = std::max(out.worst_position, double(r.position_error));
    out.worst_orientation = std::max(out.worst_orientation, double(r.orientation_error));
    const double ours = pose_objective(arm, r.q, p, R, reading.tip_frame, options.orientation_weight);
    const double independent = multistart_objective(arm, p, R, reading.tip_frame, multistart_starts,
                                                    1000u + static_cast<unsigned>(out.points));
    const double gap = (ours - independent) / ours;
    out.objective_gap.push_back(gap);
    out.confirmed += gap <= 1e-3 ? 1 : 0;
  }
  return out;
}

}  // namespace modalkin::paper
