// Calibration of every kind's arm (and the routed tendon arm) on the exact model
// (calibration_factory.hpp says why).
#include "calibration/calibration_factory.hpp"
#include "modalkin/arm/routed_arm.hpp"
#include "modalkin/calibration/calibrate.hpp"
#include "modalkin/models/exact.hpp"

namespace modalkin::python {

namespace {

template <class A>
CalibratedDescription calibrate_as(const io::ArmDescription& d, const CalibrationSamples<double>& samples,
                                   const CalibrationOptions& options) {
  io::ArmDescription exact = d;
  exact.model = model_name<Exact>();
  Calibration<A> c = calibrate(io::make_arm<A>(exact), samples, options);
  CalibratedDescription out{io::describe(c.arm), std::move(static_cast<CalibrationReport&>(c))};
  out.arm.name = d.name;
  out.arm.model = d.model;
  out.arm.has_physics = d.has_physics;
  out.arm.physics = d.physics;
  return out;
}

template <class Kind>
using ExactArm = Arm<double, Eigen::Dynamic, Exact, Kind>;

}  // namespace

CalibratedDescription calibrate_description(const io::ArmDescription& d, const CalibrationSamples<double>& samples,
                                            const CalibrationOptions& options) {
  switch (d.sections.index()) {
    case 0: return calibrate_as<ExactArm<Extensors>>(d, samples, options);
    case 1: return calibrate_as<ExactArm<ExtensibleBending>>(d, samples, options);
    case 2: return calibrate_as<ExactArm<InextensibleBending>>(d, samples, options);
    case 3:
      return d.routed ? calibrate_as<RoutedArm<ExactArm<TendonPairs>>>(d, samples, options)
                      : calibrate_as<ExactArm<TendonPairs>>(d, samples, options);
    default: return calibrate_as<ExactArm<SegmentedExtensors>>(d, samples, options);
  }
}

}  // namespace modalkin::python
