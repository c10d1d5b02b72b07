#pragma once
// modalkin: modal kinematics for multisection continuum arms (Godage et al. 2015), every layer but
// two: the NLopt pose solver (ik/pose.hpp, link modalkin::nlopt) and the paper's reproduction
// (paper/). docs/architecture.md draws the layers.

#include "modalkin/analysis/model_accuracy.hpp"
#include "modalkin/analysis/order_selection.hpp"
#include "modalkin/arm/arm.hpp"
#include "modalkin/arm/feasible_set.hpp"
#include "modalkin/arm/reach.hpp"
#include "modalkin/arm/routed_arm.hpp"
#include "modalkin/core/configuration.hpp"
#include "modalkin/core/section_elements.hpp"
#include "modalkin/core/status.hpp"
#include "modalkin/core/xi.hpp"
#include "modalkin/dynamics/dynamics.hpp"
#include "modalkin/ik/position.hpp"
#include "modalkin/kinds/extensible_bending.hpp"
#include "modalkin/kinds/extensors.hpp"
#include "modalkin/kinds/inextensible_bending.hpp"
#include "modalkin/kinds/segmented_extensors.hpp"
#include "modalkin/kinds/tendon_pairs.hpp"
#include "modalkin/kinematics/kinematics.hpp"
#include "modalkin/models/curve_parametric.hpp"
#include "modalkin/models/exact.hpp"
#include "modalkin/models/modal.hpp"
#include "modalkin/shape/actuator_layout.hpp"
#include "modalkin/shape/conversions.hpp"
#include "modalkin/shape/euler_zxz.hpp"
