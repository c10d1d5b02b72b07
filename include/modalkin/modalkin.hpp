#pragma once
// modalkin: modal kinematics for multisection continuum arms (Godage et al. 2015).
// Everything but the NLopt pose solver, which needs linking: include modalkin/ik/pose.hpp and link
// modalkin::nlopt for that.

#include "modalkin/actuator_layout.hpp"
#include "modalkin/arm.hpp"
#include "modalkin/configuration.hpp"
#include "modalkin/conversions.hpp"
#include "modalkin/euler_zxz.hpp"
#include "modalkin/ik/position.hpp"
#include "modalkin/kinds/extensible_bending.hpp"
#include "modalkin/kinds/extensors.hpp"
#include "modalkin/kinds/inextensible_bending.hpp"
#include "modalkin/kinds/segmented_extensors.hpp"
#include "modalkin/kinds/tendon_pairs.hpp"
#include "modalkin/models/curve_parametric.hpp"
#include "modalkin/models/exact.hpp"
#include "modalkin/models/modal.hpp"
#include "modalkin/model_accuracy.hpp"
#include "modalkin/order_selection.hpp"
#include "modalkin/prototype.hpp"
#include "modalkin/section_elements.hpp"
#include "modalkin/section_parameters.hpp"
#include "modalkin/status.hpp"
#include "modalkin/tendon_routing.hpp"
#include "modalkin/xi.hpp"
