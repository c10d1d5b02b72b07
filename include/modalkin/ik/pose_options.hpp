#pragma once
// The pose solvers' options, their tasks and their validation (ik/pose.hpp). No NLopt here: the
// options are usable without linking it.

#include <cmath>
#include <cstdint>

#include <Eigen/Core>

#include "modalkin/core/xi.hpp"

namespace modalkin {

// NLopt's gradient algorithms; L-BFGS is the default because it converges most often in the least time
// (docs/ik.md has the measurements).
enum class PoseAlgorithm : std::uint8_t {
  lbfgs,  // NLOPT_LD_LBFGS: limited-memory BFGS with bound constraints (default)
  slsqp,  // NLOPT_LD_SLSQP: sequential quadratic programming
  mma,    // NLOPT_LD_MMA: method of moving asymptotes
};

struct PoseOptions {
  double position_tolerance = 1e-7;     // m
  double orientation_tolerance = 1e-6;  // rad
  double orientation_weight = 0.1;      // m per rad: how much one radian of error weighs against a metre
  PoseAlgorithm algorithm = PoseAlgorithm::lbfgs;
  int lm_iterations = 50;                       // per attempt, Levenberg-Marquardt before NLopt (0: none)
  int max_evaluations = 300;                    // per attempt, NLopt's
  double max_time = 0.05;                       // s, for the whole solve including restarts
  int restarts = 20;                            // further attempts from Halton start points
  double xi = -1.0;                             // point along the arm; negative means the tip
  JointFrame frame = JointFrame::after_offset;  // at an integer xi: before or after that joint's offset
};

// Angle of R_a^T R_b, accurate at 0 and at pi.
template <class Scalar>
Scalar rotation_angle_between(const Eigen::Matrix<Scalar, 3, 3>& Ra, const Eigen::Matrix<Scalar, 3, 3>& Rb) {
  using std::atan2;
  const Eigen::Matrix<Scalar, 3, 3> M = Ra.transpose() * Rb;
  const Eigen::Matrix<Scalar, 3, 1> v(M(2, 1) - M(1, 2), M(0, 2) - M(2, 0), M(1, 0) - M(0, 1));
  return atan2(v.norm() / Scalar(2), (M.trace() - Scalar(1)) / Scalar(2));
}

// What a pose solve asks of the frame at xi.
enum class PoseTask : std::uint8_t {
  pose,         // position and rotation
  orientation,  // rotation only
  aim,          // position, and the tip's z axis along a direction (rotation about it free)
};

// nullptr when the options are valid, else what is wrong with them.
inline const char* option_error(const PoseOptions& o) noexcept {
  if (!(o.position_tolerance > 0)) return "options.position_tolerance must be > 0";
  if (!(o.orientation_tolerance > 0)) return "options.orientation_tolerance must be > 0";
  if (!(o.orientation_weight > 0 && std::isfinite(o.orientation_weight))) {
    return "options.orientation_weight must be finite and > 0";
  }
  if (o.max_evaluations < 1) return "options.max_evaluations must be >= 1";
  if (o.lm_iterations < 0) return "options.lm_iterations must be >= 0";
  if (!(o.max_time > 0)) return "options.max_time must be > 0";
  if (o.restarts < 0) return "options.restarts must be >= 0";
  if (!std::isfinite(o.xi)) return "options.xi must be finite (negative for the tip)";
  return nullptr;
}

}  // namespace modalkin
