#pragma once
// What a calibration (calibration/calibrate.hpp) returns: the calibrated arm and actuator zeros, each
// fitted parameter with its standard error, what the data could not see, and how well it fits.

#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "modalkin/calibration/calibration_options.hpp"

namespace modalkin {

struct CalibrationParameter {
  std::string name;  // "section1.rest_length", "base.x", "offset1.rz", "zero.q3", ...
  ParameterGroup group;
  double nominal;  // a geometry parameter's nominal value; 0 for a correction or a zero
  double estimate;
  // One standard deviation, from the stated noise scaled by the fit's residual; infinite when the data
  // cannot see the parameter on its own.
  double standard_error = std::numeric_limits<double>::infinity();
  bool identifiable = false;
};

// A combination of parameters the data cannot see: moving along it changes no residual (to rank
// tolerance). `terms` are (parameter index, coefficient) in the parameters' own units, its pivot first
// with coefficient 1, the rest in parameter order.
struct UnidentifiableDirection {
  std::vector<std::pair<int, double>> terms;
  std::string description;  // "section1.rest_length - zero.q1 - zero.q2 - zero.q3"
};

// An observation beyond options.outlier at the solution: sample index, observation index (the
// sample's frames first, then its points), and its whitened residual norm.
struct CalibrationOutlier {
  int sample;
  int observation;
  double residual;
};

// Everything a calibration returns but the arm itself.
struct CalibrationReport {
  // Command the arm with q = command + zeros (a routed arm's motors); zero where not fitted.
  Eigen::VectorXd zeros;
  std::vector<CalibrationParameter> parameters;  // every parameter fitted, in ParameterGroup order
  std::vector<UnidentifiableDirection> unidentifiable;
  Eigen::MatrixXd covariance;  // of the parameters' estimates; infinite for those not identifiable
  std::vector<CalibrationOutlier> outliers;
  // The inliers' residuals before (at the nominal arm) and after: whitened RMS per row (about 1 at
  // the noise), and RMS position (m) and rotation (rad) errors.
  double residual_rms_before = std::numeric_limits<double>::quiet_NaN();
  double residual_rms = std::numeric_limits<double>::quiet_NaN();
  double position_rms_before = std::numeric_limits<double>::quiet_NaN();
  double position_rms = std::numeric_limits<double>::quiet_NaN();
  double rotation_rms_before = std::numeric_limits<double>::quiet_NaN();
  double rotation_rms = std::numeric_limits<double>::quiet_NaN();
  int iterations = 0;
  int rank = 0;  // how many parameter directions the data determines
  CalibrationStatus status = CalibrationStatus::not_converged;

  bool usable() const noexcept { return status == CalibrationStatus::ok; }
  // The parameter of that name, or nullptr.
  const CalibrationParameter* find(const std::string& name) const noexcept {
    for (const auto& p : parameters)
      if (p.name == name) return &p;
    return nullptr;
  }
};

template <class A>
struct Calibration : CalibrationReport {
  Calibration(A calibrated, CalibrationReport report)
      : CalibrationReport(std::move(report)), arm(std::move(calibrated)) {}

  A arm;  // the calibrated arm: its sections' geometry, base mount and joint offsets
};

}  // namespace modalkin
