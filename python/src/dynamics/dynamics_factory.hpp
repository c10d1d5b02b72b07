#pragma once
// What the kinematics' arm types (typed_arm.hpp) need to know of the dynamics: which models have it,
// and the factory's declaration. Declarations only, so that a change to the dynamics does not
// recompile every kind's kinematics: each (kind, model) pair's dynamics is instantiated once, in
// dynamics/kinds/<kind>.cpp, for the models kHasDynamics names. All 17 models would multiply
// the module's build time for dynamics on truncated series that the exact model and msf11 cover.

#include <type_traits>

#include "modalkin/models/exact.hpp"
#include "modalkin/io/arm_description.hpp"
#include "modalkin/models/modal.hpp"

namespace modalkin::python {

class AnyDynamics;                            // dynamics_interface.hpp
using DynamicsSpec = io::PhysicsDescription;  // the physics, tips, gravity and nodes

template <class Model>
inline constexpr bool kHasDynamics = std::is_same_v<Model, Exact> || std::is_same_v<Model, Modal<11>>;
inline constexpr const char* kDynamicsModels = "'exact' and 'msf11'";

// The dynamics of one compiled arm type (typed_dynamics.hpp), new: the caller owns it (a raw pointer,
// as a std::unique_ptr would need AnyDynamics complete here). Throws std::invalid_argument for
// invalid parameters.
template <class Chain>
AnyDynamics* new_dynamics(const Chain& arm, const char* kind, const DynamicsSpec& spec);

}  // namespace modalkin::python
