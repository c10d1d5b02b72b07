#pragma once
// The module's parts, one file each (module.cpp calls them in order: the types before their users).

#include <nanobind/nanobind.h>
#include <nanobind/stl/string.h>  // every file that casts std::string sees the one caster (ODR)

#include "arm/arm_object.hpp"

namespace modalkin::python {

namespace nb = nanobind;

void bind_types(nb::module_& m);     // enums, section parameters (bind_types.cpp)
void bind_arm(nb::module_& m);       // Arm, prototype_arm, model_names (bind_arm.cpp)
void bind_solvers(nb::module_& m);   // solve_position, solve_pose, ... and their results (bind_solvers.cpp)
void bind_dynamics(nb::module_& m);  // Dynamics, SectionPhysics, simulate and the controllers (bind_dynamics.cpp)
void bind_geometry(
    nb::module_& m);  // configuration-space conversions, ZXZ angles, actuator layouts (bind_geometry.cpp)
void bind_arm_file(nb::module_& m);  // ArmFileError (bind_arm_file.cpp)
void bind_sensing(nb::module_& m);   // ShapeEstimate, SensingStatus, ShapeFitError (bind_sensing.cpp)

// Arm.estimate_shape (bind_sensing.cpp): the arguments as the method documents them.
nb::object arm_estimate_shape(const PyArm& self, nb::handle frames, nb::handle frame_xi, nb::handle frame_offsets,
                              nb::handle points, nb::handle point_xi, nb::handle point_offsets,
                              nb::handle world_from_tracker, nb::handle previous, double position_sigma,
                              double rotation_sigma, double max_residual, int max_iterations, const std::string& check);

// Arm files (bind_arm_file.cpp), for the methods of Arm and Dynamics: load and from_dict give an Arm,
// or a Dynamics with `dynamics`; save and to_dict take either.
nb::object load_arm_file(nb::handle path, bool dynamics);
nb::object arm_from_dict(nb::handle description, bool dynamics);
void save_arm_file(nb::handle self, nb::handle path);
nb::object arm_to_dict(nb::handle self);
// An Arm's description (its geometry), and the Arm a description builds (bind_arm_file.cpp).
io::ArmDescription description_of_arm(const PyArm& arm);
nb::object arm_object(const io::ArmDescription& d);

void bind_calibration(nb::module_& m);  // Calibration, CalibrationStatus, CalibrationError (bind_calibration.cpp)
// Arm.calibrate (bind_calibration.cpp): the arguments as the method documents them.
nb::object arm_calibrate(const PyArm& self, nb::handle commands, nb::handle frames, nb::handle frame_xi,
                         nb::handle frame_offsets, nb::handle points, nb::handle point_xi, nb::handle point_offsets,
                         nb::handle world_from_tracker, nb::handle fit, nb::handle fixed, double position_sigma,
                         double rotation_sigma, double huber, double outlier, bool reject_outliers, double max_residual,
                         int max_iterations, const std::string& check);

}  // namespace modalkin::python
