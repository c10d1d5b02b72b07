#pragma once
// A configuration-space section of fixed length that bends (2 joint variables): q = (bx, by), the
// bending vector in radians (configuration.hpp), most tendon-driven sections. The feasible set is the
// disk |b| <= max_bend (solvers project onto it).
//
//   mk::InextensibleBendingParametersd{}.with_length(0.12).with_max_bend(M_PI / 2)

#include <array>
#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "modalkin/core/configuration.hpp"
#include "modalkin/kinds/detail/bending_disk.hpp"
#include "modalkin/kinds/section_parameters.hpp"

namespace modalkin {

template <class Scalar>
struct InextensibleBendingParameters {
  Scalar length = Scalar(std::numeric_limits<double>::quiet_NaN());    // m: arc length, > 0
  Scalar max_bend = Scalar(std::numeric_limits<double>::quiet_NaN());  // rad: largest |b|, > 0

  InextensibleBendingParameters& with_length(const Scalar& value) {
    length = value;
    return *this;
  }
  InextensibleBendingParameters& with_max_bend(const Scalar& value) {
    max_bend = value;
    return *this;
  }

  template <class Other>
  InextensibleBendingParameters<Other> cast() const {
    return {Other(length), Other(max_bend)};
  }
};

using InextensibleBendingParametersd = InextensibleBendingParameters<double>;

struct InextensibleBending {
  static constexpr const char* name() { return "inextensible_bending"; }
  static constexpr int kDof = 2;
  // The feasible set is smaller than its box of limits (a disk of bending): solvers project.
  static constexpr bool kBoxLimits = false;
  // The map is linear (configuration_jacobian is constant) and configuration() takes SIMD lanes for q:
  // the batch functions run it on them (batch/detail/kernels.hpp), the same arithmetic as here.
  static constexpr bool kLinearMap = true;
  template <class Scalar>
  using Parameters = InextensibleBendingParameters<Scalar>;
  template <class Scalar>
  using Joints = Eigen::Matrix<Scalar, kDof, 1>;
  // What a calibration may fit (calibration/): the arc length (max_bend is a limit).
  static constexpr std::array<const char*, 1> kGeometry{"length"};
  template <class Scalar>
  static Scalar& geometry(Parameters<Scalar>& p, int) noexcept {
    return p.length;
  }

  static constexpr const char* joint_name(int m) { return m == 0 ? "bx" : "by"; }

  template <class Scalar>
  static void validate(const Parameters<Scalar>& p, int index) {
    using detail::is_finite;
    if (!is_finite(p.length)) detail::reject_section(index, "length", p.length, "must be finite");
    if (!is_finite(p.max_bend)) detail::reject_section(index, "max_bend", p.max_bend, "must be finite");
    if (!(p.length > 0)) detail::reject_section(index, "length", p.length, "must be > 0");
    if (!(p.max_bend > 0)) detail::reject_section(index, "max_bend", p.max_bend, "must be > 0");
    detail::reject_long_section(index, "length", p.length);
    detail::reject_wide_bend(index, "max_bend", p.max_bend, p.max_bend, "angles are in radians: degrees?");
  }

  // Q: Joints<Scalar>, or two SIMD lanes (kLinearMap).
  template <class Scalar, class Q>
  static Configuration<detail::JointValue<Q>> configuration(const Parameters<Scalar>& p, const Q& q) noexcept {
    using Value = detail::JointValue<Q>;
    return {q[0], q[1], Value(p.length), Value(0)};
  }

  template <class Scalar>
  static ConfigurationJacobian<Scalar, kDof> configuration_jacobian(const Parameters<Scalar>&,
                                                                    const Joints<Scalar>&) noexcept {
    ConfigurationJacobian<Scalar, kDof> d = ConfigurationJacobian<Scalar, kDof>::Zero();
    d(0, 0) = d(1, 1) = Scalar(1);
    return d;
  }

  // Metres of motion per unit of joint m, for the solvers' step limit: a bend of |delta b| moves the
  // tip by about |delta b| * length / 2.
  template <class Scalar>
  static Scalar step_length(const Parameters<Scalar>& p, int) noexcept {
    return p.length / Scalar(2);
  }

  template <class Scalar>
  static void limits(const Parameters<Scalar>& p, Joints<Scalar>& lower, Joints<Scalar>& upper) noexcept {
    lower.setConstant(-p.max_bend);
    upper.setConstant(p.max_bend);
  }

  template <class Scalar>
  static bool feasible(const Parameters<Scalar>& p, const Joints<Scalar>& q) noexcept {
    return q[0] * q[0] + q[1] * q[1] <= p.max_bend * p.max_bend;
  }

  template <class Scalar>
  static void project(const Parameters<Scalar>& p, Joints<Scalar>& q,
                      Eigen::Matrix<Scalar, kDof, kDof>* jacobian = nullptr) noexcept {
    if (jacobian != nullptr) jacobian->setIdentity();
    detail::project_to_disk(p.max_bend, q, jacobian);
  }

  template <class Scalar>
  static Eigen::Matrix<Scalar, kDof, kDof> free_directions(const Parameters<Scalar>& p, const Joints<Scalar>& q,
                                                           const Joints<Scalar>& descent) noexcept {
    Eigen::Matrix<Scalar, kDof, kDof> P = Eigen::Matrix<Scalar, kDof, kDof>::Identity();
    detail::hold_on_circle(p.max_bend, q, descent, P);
    return P;
  }
};

}  // namespace modalkin
