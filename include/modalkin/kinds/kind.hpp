#pragma once
// The section-kind contract. A kind says what one section's joint variables q are (actuator lengths,
// tendon pulls, a bending vector and length, ...), maps them to the section's configuration (b, s)
// (core/configuration.hpp) and gives their feasible set. The arm and every algorithm read a kind only
// through these members (with S the scalar type and P = Parameters<S>):
//
//   name(), kDof, kBoxLimits            what it is called; joints per section; feasible set is a box
//   Parameters<S>                       the section's parameters, with cast<Other>()
//   Joints<S>                           Eigen::Matrix<S, kDof, 1>
//   joint_name(m)                       joint m's name, for messages
//   validate(P, index)                  throws std::invalid_argument naming section index + 1
//   configuration(P, q)                 q -> (b, s)
//   configuration_jacobian(P, q)        d(b, s)/dq, 4 x kDof
//   step_length(P, m)                   metres of motion per unit of joint m (solvers' max_step)
//   limits(P, lower, upper)             the box of joint limits that holds the feasible set
//   feasible(P, q)                      q in the feasible set
//   project(P, q, D*)                   q <- nearest feasible point; D = d project/dq when given
//   free_directions(P, q, descent)      projector onto the directions a solver may move in at q
//
// Optional, for speed: ConfigurationMap<S> (P with per-section constants computed once; configuration
// and configuration_jacobian then take it instead of P), and kLinearMap (the map is linear and takes
// SIMD lanes for q: batch/ runs it on them). For calibration (calibration/): kGeometry, the names of
// the parameters a calibration may fit (lengths and radii, not limits), and geometry(P&, i), a
// reference to the i-th of them. Everything else is derived once for every kind: the
// arm's feasible set (arm/feasible_set.hpp), its kinematics (kinematics/) and its solvers (ik/).
// `IsKind` checks the contract at compile time.

#include <type_traits>
#include <utility>

#include <Eigen/Core>

#include "modalkin/core/configuration.hpp"

namespace modalkin {

namespace detail {
template <class Kind, class = void>
struct HasKindContract : std::false_type {};
template <class Kind>
struct HasKindContract<
    Kind,
    std::void_t<decltype(Kind::name()), decltype(int{Kind::kDof}), decltype(bool{Kind::kBoxLimits}),
                typename Kind::template Parameters<double>, typename Kind::template Joints<double>,
                decltype(Kind::joint_name(0)),
                decltype(Kind::validate(std::declval<const typename Kind::template Parameters<double>&>(), 0)),
                decltype(Kind::configuration(std::declval<const typename Kind::template Parameters<double>&>(),
                                             std::declval<const typename Kind::template Joints<double>&>())),
                decltype(Kind::configuration_jacobian(std::declval<const typename Kind::template Parameters<double>&>(),
                                                      std::declval<const typename Kind::template Joints<double>&>())),
                decltype(Kind::step_length(std::declval<const typename Kind::template Parameters<double>&>(), 0)),
                decltype(Kind::limits(std::declval<const typename Kind::template Parameters<double>&>(),
                                      std::declval<typename Kind::template Joints<double>&>(),
                                      std::declval<typename Kind::template Joints<double>&>())),
                decltype(Kind::feasible(std::declval<const typename Kind::template Parameters<double>&>(),
                                        std::declval<const typename Kind::template Joints<double>&>())),
                decltype(Kind::project(std::declval<const typename Kind::template Parameters<double>&>(),
                                       std::declval<typename Kind::template Joints<double>&>())),
                decltype(Kind::free_directions(std::declval<const typename Kind::template Parameters<double>&>(),
                                               std::declval<const typename Kind::template Joints<double>&>(),
                                               std::declval<const typename Kind::template Joints<double>&>()))>>
    : std::true_type {};
}  // namespace detail

// True when Kind writes the whole contract above (for double).
template <class Kind>
inline constexpr bool IsKind = detail::HasKindContract<Kind>::value;

namespace detail {
template <class Kind, class = void>
struct HasLinearMap : std::false_type {};
template <class Kind>
struct HasLinearMap<Kind, std::void_t<decltype(Kind::kLinearMap)>> : std::bool_constant<Kind::kLinearMap> {};
}  // namespace detail

// True when Kind declares its map q -> (b, s) linear (affine): kLinearMap.
template <class Kind>
inline constexpr bool kHasLinearMap = detail::HasLinearMap<Kind>::value;

}  // namespace modalkin
