#pragma once
// The kinematics of any arm: pose, Jacobian and position Jacobian, pose derivatives, backbone.

#include "modalkin/kinematics/backbone.hpp"
#include "modalkin/kinematics/diagnose.hpp"
#include "modalkin/kinematics/jacobian.hpp"
#include "modalkin/kinematics/pose.hpp"
#include "modalkin/kinematics/pose_derivatives.hpp"
#include "modalkin/kinematics/workspace.hpp"
