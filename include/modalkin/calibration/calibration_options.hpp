#pragma once
// What a calibration (calibration/calibrate.hpp) takes: recorded samples, each the command sent to the
// arm and what the tracker saw of it then, and the options that say which parameters to fit and how
// the tracker's noise and its outliers look.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/StdVector>

#include "modalkin/sensing/observations.hpp"

namespace modalkin {

// One recorded pose: the joints commanded (a routed arm's motors) and the markers seen at them.
template <class Scalar>
struct CalibrationSample {
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> command;
  Observations<Scalar> observations;
};

template <class Scalar>
using CalibrationSamples = std::vector<CalibrationSample<Scalar>, Eigen::aligned_allocator<CalibrationSample<Scalar>>>;

// The parameters a calibration can fit, in the order they are listed.
enum class ParameterGroup : std::uint8_t {
  geometry,       // each section's lengths and radii (its kind's kGeometry), m
  base_mount,     // a correction [Exp(r), t] right-multiplied onto the base mount: x y z (m), rx ry rz (rad)
  joint_offset,   // the same onto the joint offset after each section but the last
  tool_offset,    // the same onto the last joint offset: seen only by observations after it
  actuator_zero,  // q = command + zero, one per joint (a routed arm's motors), in the joints' units
};

constexpr const char* to_string(ParameterGroup g) {
  switch (g) {
    case ParameterGroup::geometry: return "geometry";
    case ParameterGroup::base_mount: return "base_mount";
    case ParameterGroup::joint_offset: return "joint_offset";
    case ParameterGroup::tool_offset: return "tool_offset";
    default: return "actuator_zero";
  }
}

enum class CalibrationStatus : std::uint8_t {
  ok,             // converged, and the inliers' residual is at the stated noise
  poor_fit,       // converged, but the inliers' whitened RMS residual is beyond options.max_residual, or
                  // more than options.max_outlier_fraction of the observations are outliers
  not_converged,  // the iteration limit came first: the estimate is the best found
};

constexpr const char* to_string(CalibrationStatus s) {
  return s == CalibrationStatus::ok ? "ok" : (s == CalibrationStatus::poor_fit ? "poor_fit" : "not_converged");
}

struct CalibrationOptions {
  // Which groups to fit; a parameter named in `fixed` (as in CalibrationParameter::name) stays nominal.
  bool geometry = true;
  bool base_mount = true;
  bool joint_offsets = true;
  bool tool_offset = false;  // observations at an integer xi are before the joint offset there
  bool actuator_zeros = true;
  std::vector<std::string> fixed;
  // The tracker's noise, one standard deviation: each residual is divided by it.
  double position_sigma = 2e-4;                                // m
  double rotation_sigma = 0.2 * 3.14159265358979323846 / 180;  // rad
  // Huber's loss on each observation's whitened residual norm d (m rows: 6 for a frame, 3 for a point):
  // quadratic up to huber * sqrt(m), linear beyond, so that an outlier pulls with a bounded force.
  // 0 is plain least squares.
  double huber = 2.0;
  // An observation with d beyond outlier * sqrt(m) at the solution is an outlier: reported, left out of
  // the residual statistics and, with reject_outliers, of the fit too (refitted without it).
  double outlier = 4.0;
  bool reject_outliers = true;
  // More outliers than this fraction of the observations are a model that does not fit, not outliers:
  // none is set aside, and the fit is poor_fit.
  double max_outlier_fraction = 0.25;
  // The inliers' whitened RMS residual beyond which the fit is poor_fit: 1 is the noise itself.
  double max_residual = 1.5;
  // A direction of the column-scaled parameter Jacobian with a singular value below rank_tolerance
  // times the largest is one the data cannot see.
  double rank_tolerance = 1e-6;
  int max_iterations = 100;
};

}  // namespace modalkin
