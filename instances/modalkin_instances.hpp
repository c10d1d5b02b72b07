#pragma once
// The modalkin_instances libraries (instances/CMakeLists.txt): the flattened kinematics, the dynamics'
// recursions and the IK drivers of the arm types that many units share, each compiled once in
// instances/*.cpp and declared extern here, so that a unit that links a library compiles none of them
// again. Linking sets MODALKIN_PRECOMPILED, which drops `inline` from the kinematics kernels
// (core/detail/inline.hpp): an inline function is instantiated wherever it is called, extern or not.
// A build option, not an API: the header-only library is the same without it (docs/build_times.md).

#include "modalkin/modalkin.hpp"
#ifdef MODALKIN_INSTANCES_WITH_NLOPT
#include "modalkin/ik/pose.hpp"
#endif

namespace modalkin::instances {
// The arm types, named so that none holds a comma (the macros below take them as one argument).
template <class Kind>
using ExactArm = Arm<double, Eigen::Dynamic, Exact, Kind>;
template <class Kind>
using Msf11Arm = Arm<double, Eigen::Dynamic, Modal<11>, Kind>;
template <int Sections, class Kind>
struct Fixed {
  using ExactArm = Arm<double, Sections, Exact, Kind>;
  using Msf11Arm = Arm<double, Sections, Modal<11>, Kind>;
  using FullArm = Arm<double, Sections, ModalFull, Kind>;
  using CurveParametricArm = Arm<double, Sections, CurveParametric, Kind>;
};
using Prototype = Fixed<3, Extensors>;  // the paper's arm (paper/prototype.hpp), every model the tests use
using TwoExtensors = Fixed<2, Extensors>;
using TwoTendonPairs = Fixed<2, TendonPairs>;
using ThreeTendonPairs = Fixed<3, TendonPairs>;
using TwoInextensible = Fixed<2, InextensibleBending>;
using TwoExtensible = Fixed<2, ExtensibleBending>;
}  // namespace modalkin::instances

// Kinematics and position IK of the arm type A; SPEC is `template` (a definition) or `extern template`.
#define MODALKIN_INSTANCES_KINEMATICS(SPEC, A)                                                                        \
  SPEC Status try_pose<A>(const A&, Workspace<A>&, const A::Joints&, const A::Scalar&, A::Transform&,                 \
                          JointFrame) noexcept;                                                                       \
  SPEC Status try_pose<A>(const A&, const A::Joints&, const A::Scalar&, A::Transform&, JointFrame) noexcept;          \
  SPEC Status try_backbone<A>(const A&, Workspace<A>&, const A::Joints&, A::Transform*, int) noexcept;                \
  SPEC Status try_backbone<A>(const A&, const A::Joints&, A::Transform*, int) noexcept;                               \
  SPEC Status detail::chain_jacobian<A>(const A&, A::PerJoint<detail::Frame<A::Scalar>>&, const A::Joints&,           \
                                        const A::Scalar&, A::Jacobian&, A::Transform*, JointFrame) noexcept;          \
  SPEC Status try_position_jacobian<A>(const A&, Workspace<A>&, const A::Joints&, const A::Scalar&,                   \
                                       A::PositionJacobian&, A::Transform*, JointFrame) noexcept;                     \
  SPEC Status try_position_jacobian<A>(const A&, const A::Joints&, const A::Scalar&, A::PositionJacobian&,            \
                                       A::Transform*, JointFrame) noexcept;                                           \
  SPEC Status detail::chain_pose_derivatives<A>(const A&, A::PerJoint<detail::Frame<A::Scalar>>&, const A::Joints&,   \
                                                const A::Scalar&, A::PoseDerivatives&, A::Transform*,                 \
                                                JointFrame) noexcept;                                                 \
  SPEC const SolveResult<A::Joints, A::Scalar>& solve_position<A>(const A&, PositionWorkspace<A>&,                    \
                                                                  const Eigen::Matrix<A::Scalar, 3, 1>&,              \
                                                                  const A::Joints&, const PositionOptions&) noexcept; \
  SPEC SolveResult<A::Joints, A::Scalar> solve_position<A>(const A&, const Eigen::Matrix<A::Scalar, 3, 1>&,           \
                                                           const A::Joints&, const PositionOptions&) noexcept;        \
  MODALKIN_INSTANCES_POSE_IK(SPEC, A)

// The pose and orientation solver's driver (NLopt), where the library has it.
#ifdef MODALKIN_INSTANCES_WITH_NLOPT
#define MODALKIN_INSTANCES_POSE_IK(SPEC, A)                                                                          \
  SPEC SolveResult<A::Joints, A::Scalar> detail::solve_pose_task<A>(const A&, const Eigen::Matrix<A::Scalar, 3, 1>&, \
                                                                    const Eigen::Matrix<A::Scalar, 3, 3>&, PoseTask, \
                                                                    const A::Joints&, const PoseOptions&) noexcept;
#else
#define MODALKIN_INSTANCES_POSE_IK(SPEC, A)
#endif

// The dynamics' recursions of the arm type A (dynamics/equations_of_motion.hpp), which every
// equation-of-motion, statics and time-stepping function runs through.
#define MODALKIN_INSTANCES_DYNAMICS(SPEC, A)                                                           \
  SPEC void detail::inertial_forces<A>(const ArmDynamics<A>&, DynamicsWorkspace<A>&, const A::Joints&, \
                                       const A::Joints&, const A::Joints*, bool, A::Joints&) noexcept; \
  SPEC void detail::mass_matrix_into_workspace<A>(const ArmDynamics<A>&, DynamicsWorkspace<A>&,        \
                                                  const A::Joints&) noexcept;

// A kind's runtime-sized arms on the two models that have dynamics everywhere (exact and msf11):
// modalkin_instances_runtime, which the Python module shares.
#define MODALKIN_INSTANCES_RUNTIME_KIND(SPEC, Kind)              \
  MODALKIN_INSTANCES_KINEMATICS(SPEC, instances::ExactArm<Kind>) \
  MODALKIN_INSTANCES_KINEMATICS(SPEC, instances::Msf11Arm<Kind>) \
  MODALKIN_INSTANCES_DYNAMICS(SPEC, instances::ExactArm<Kind>)   \
  MODALKIN_INSTANCES_DYNAMICS(SPEC, instances::Msf11Arm<Kind>)

// The paper's arm: every model the tests run it on, dynamics on the two that have them.
#define MODALKIN_INSTANCES_PROTOTYPE(SPEC)                                      \
  MODALKIN_INSTANCES_KINEMATICS(SPEC, instances::Prototype::Msf11Arm)           \
  MODALKIN_INSTANCES_KINEMATICS(SPEC, instances::Prototype::ExactArm)           \
  MODALKIN_INSTANCES_KINEMATICS(SPEC, instances::Prototype::FullArm)            \
  MODALKIN_INSTANCES_KINEMATICS(SPEC, instances::Prototype::CurveParametricArm) \
  MODALKIN_INSTANCES_DYNAMICS(SPEC, instances::Prototype::Msf11Arm)             \
  MODALKIN_INSTANCES_DYNAMICS(SPEC, instances::Prototype::ExactArm)

// The small fixed-size arms of the kind tests.
#define MODALKIN_INSTANCES_SMALL_ARMS(SPEC)                                  \
  MODALKIN_INSTANCES_KINEMATICS(SPEC, instances::TwoExtensors::ExactArm)     \
  MODALKIN_INSTANCES_KINEMATICS(SPEC, instances::TwoTendonPairs::ExactArm)   \
  MODALKIN_INSTANCES_KINEMATICS(SPEC, instances::TwoTendonPairs::Msf11Arm)   \
  MODALKIN_INSTANCES_KINEMATICS(SPEC, instances::ThreeTendonPairs::ExactArm) \
  MODALKIN_INSTANCES_KINEMATICS(SPEC, instances::TwoInextensible::ExactArm)  \
  MODALKIN_INSTANCES_KINEMATICS(SPEC, instances::TwoExtensible::Msf11Arm)

// Declared extern where the unit links the library that defines them (its CMake target sets the macro).
namespace modalkin {
#ifdef MODALKIN_INSTANCES_RUNTIME
MODALKIN_INSTANCES_RUNTIME_KIND(extern template, Extensors)
MODALKIN_INSTANCES_RUNTIME_KIND(extern template, ExtensibleBending)
MODALKIN_INSTANCES_RUNTIME_KIND(extern template, InextensibleBending)
MODALKIN_INSTANCES_RUNTIME_KIND(extern template, TendonPairs)
MODALKIN_INSTANCES_RUNTIME_KIND(extern template, SegmentedExtensors)
#endif
#ifdef MODALKIN_INSTANCES_FIXED
MODALKIN_INSTANCES_PROTOTYPE(extern template)
MODALKIN_INSTANCES_SMALL_ARMS(extern template)
#endif
}  // namespace modalkin
