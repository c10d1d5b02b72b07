#pragma once
// What the Python class modalkin.Dynamics holds: the dynamics behind AnyDynamics, and what it was
// built from (the arm object and the parameters as given), for its properties and for pickling.

#include <memory>
#include <vector>

#include <nanobind/nanobind.h>

#include "dynamics/dynamics_interface.hpp"

namespace modalkin::python {

struct PyDynamics {
  std::shared_ptr<const AnyDynamics> impl;
  nanobind::object arm;    // the modalkin.Arm as given (a routed arm's motors for joints)
  nanobind::object chain;  // a routed arm's chain: the arm of the dynamics' own joints, made when first asked
  DynamicsSpec spec;
  bool tips_given = false;
};

// The controllers a rollout may take instead of forces (modalkin.PD, modalkin.ComputedTorque).
struct PyPD {
  nanobind::object target, kp, kd;
  bool hold_against_gravity = true;
};
struct PyComputedTorque {
  nanobind::object q, v, a, kp, kd, model;  // v, a, model may be None
};

// A rollout's (or a batch's) record, as modalkin.Trajectory.
struct PyTrajectory {
  nanobind::object t, q, v, q_final, v_final, status, failed_step;
  bool batch = false;
};

// simulate_adaptive()'s record: every accepted step, and what the run did.
struct PyAdaptiveTrajectory {
  nanobind::object t, q, v, dt;
  StepStatus status = StepStatus::ok;
  int steps = 0, rejected_steps = 0;
  double shortest_step = 0, longest_step = 0;
};

}  // namespace modalkin::python
