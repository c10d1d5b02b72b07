#pragma once
// The modal dynamics of any arm (docs/dynamics.md): physical parameters and the arm that holds them,
// the equations of motion, energies, time stepping and statics.

#include "modalkin/dynamics/arm_dynamics.hpp"
#include "modalkin/dynamics/adaptive.hpp"
#include "modalkin/dynamics/controllers.hpp"
#include "modalkin/dynamics/derivatives.hpp"
#include "modalkin/dynamics/dynamics_workspace.hpp"
#include "modalkin/dynamics/energy.hpp"
#include "modalkin/dynamics/equations_of_motion.hpp"
#include "modalkin/dynamics/integrator.hpp"
#include "modalkin/dynamics/physical_parameters.hpp"
#include "modalkin/dynamics/quadrature.hpp"
#include "modalkin/dynamics/simulate.hpp"
#include "modalkin/dynamics/statics.hpp"
#include "modalkin/dynamics/tendon_drive.hpp"
