#pragma once
// Calibration from Python (bind_calibration.cpp) through one compiled instantiation per kind, in
// calibration/calibrate_kinds.cpp: declarations only, so that the bindings do not compile the AutoDiff.
//
// The fit runs on the exact model whatever the arm's: the parameters it fits are the physical arm's,
// which every model of the arm shares, and the MSFs approximate the exact model to their stated
// accuracy (Arm.model_accuracy). So 6 arm types are compiled for it rather than 6 x 17.

#include "modalkin/calibration/calibration_options.hpp"
#include "modalkin/calibration/calibration_result.hpp"
#include "modalkin/io/arm_description.hpp"

namespace modalkin::python {

struct CalibratedDescription {
  io::ArmDescription arm;  // the calibrated arm, in the model and with the physics it was given
  CalibrationReport report;
};

// Throws std::invalid_argument for invalid samples or options (calibration/calibrate.hpp).
CalibratedDescription calibrate_description(const io::ArmDescription& arm, const CalibrationSamples<double>& samples,
                                            const CalibrationOptions& options);

}  // namespace modalkin::python
