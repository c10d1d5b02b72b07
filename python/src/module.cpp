// modalkin._modalkin: the compiled part of the Python package (python/modalkin/__init__.py re-exports it).
#include "core/arrays.hpp"
#include "bindings.hpp"

NB_MODULE(_modalkin, m) {
  m.doc() = "modalkin: modal kinematics for multisection continuum arms (Godage et al. 2015), from C++.";
  modalkin::python::import_numpy();
  modalkin::python::bind_arm_file(m);
  modalkin::python::bind_types(m);
  modalkin::python::bind_sensing(m);
  modalkin::python::bind_calibration(m);
  modalkin::python::bind_arm(m);
  modalkin::python::bind_solvers(m);
  modalkin::python::bind_geometry(m);
  modalkin::python::bind_dynamics(m);
}
