#pragma once
// A configuration-space section that bends and extends (3 joint variables): q = (bx, by, s), the
// bending vector b in radians (configuration.hpp) and the arc length s in metres. The feasible set is
// the disk |b| <= max_bend times the interval [min_length, max_length] (not a box: solvers project).
// Any actuation that realises a constant-curvature shape maps to it (actuator_layout.hpp).
//
//   mk::ExtensibleBendingParametersd{}.with_max_bend(M_PI / 2).with_length_range(0.10, 0.14)
//
// The MSFs are truncated in b alone (the length is exact): the whole length enters as s_rest.

#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include <Eigen/Core>

#include "modalkin/core/configuration.hpp"
#include "modalkin/kinds/detail/bending_disk.hpp"
#include "modalkin/kinds/detail/box_limits.hpp"
#include "modalkin/kinds/section_parameters.hpp"

namespace modalkin {

template <class Scalar>
struct ExtensibleBendingParameters {
  Scalar max_bend = Scalar(std::numeric_limits<double>::quiet_NaN());    // rad: largest |b|, > 0
  Scalar min_length = Scalar(std::numeric_limits<double>::quiet_NaN());  // m: shortest arc length, > 0
  Scalar max_length = Scalar(std::numeric_limits<double>::quiet_NaN());  // m: longest, >= min_length

  ExtensibleBendingParameters& with_max_bend(const Scalar& value) {
    max_bend = value;
    return *this;
  }
  ExtensibleBendingParameters& with_length_range(const Scalar& shortest, const Scalar& longest) {
    min_length = shortest;
    max_length = longest;
    return *this;
  }

  template <class Other>
  ExtensibleBendingParameters<Other> cast() const {
    return {Other(max_bend), Other(min_length), Other(max_length)};
  }
};

using ExtensibleBendingParametersd = ExtensibleBendingParameters<double>;

struct ExtensibleBending {
  static constexpr const char* name() { return "extensible_bending"; }
  static constexpr int kDof = 3;
  // The feasible set is smaller than its box of limits (a disk of bending): solvers project.
  static constexpr bool kBoxLimits = false;
  // The map is linear (configuration_jacobian is constant) and configuration() takes SIMD lanes for q:
  // the batch functions run it on them (batch/detail/kernels.hpp), the same arithmetic as here.
  static constexpr bool kLinearMap = true;
  template <class Scalar>
  using Parameters = ExtensibleBendingParameters<Scalar>;
  template <class Scalar>
  using Joints = Eigen::Matrix<Scalar, kDof, 1>;
  // Nothing for a calibration to fit (calibration/): the joints are the configuration, the rest limits.
  static constexpr std::array<const char*, 0> kGeometry{};
  template <class Scalar>
  static Scalar& geometry(Parameters<Scalar>& p, int) noexcept {
    return p.max_bend;  // never called: kGeometry is empty
  }

  static constexpr const char* joint_name(int m) { return m == 0 ? "bx" : (m == 1 ? "by" : "s"); }

  template <class Scalar>
  static void validate(const Parameters<Scalar>& p, int index) {
    using detail::is_finite;
    if (!is_finite(p.max_bend)) detail::reject_section(index, "max_bend", p.max_bend, "must be finite");
    if (!is_finite(p.min_length)) detail::reject_section(index, "min_length", p.min_length, "must be finite");
    if (!is_finite(p.max_length)) detail::reject_section(index, "max_length", p.max_length, "must be finite");
    if (!(p.max_bend > 0)) detail::reject_section(index, "max_bend", p.max_bend, "must be > 0");
    if (!(p.min_length > 0)) detail::reject_section(index, "min_length", p.min_length, "must be > 0");
    if (!(p.min_length <= p.max_length)) {
      std::ostringstream rule;
      rule << "must be <= max_length = " << p.max_length;
      detail::reject_section(index, "min_length", p.min_length, rule.str());
    }
    detail::reject_long_section(index, "max_length", p.max_length);
    detail::reject_wide_bend(index, "max_bend", p.max_bend, p.max_bend, "angles are in radians: degrees?");
  }

  // Q: Joints<Scalar>, or three SIMD lanes (kLinearMap).
  template <class Scalar, class Q>
  static Configuration<detail::JointValue<Q>> configuration(const Parameters<Scalar>&, const Q& q) noexcept {
    return {q[0], q[1], q[2], detail::JointValue<Q>(0)};
  }

  template <class Scalar>
  static ConfigurationJacobian<Scalar, kDof> configuration_jacobian(const Parameters<Scalar>&,
                                                                    const Joints<Scalar>&) noexcept {
    ConfigurationJacobian<Scalar, kDof> d = ConfigurationJacobian<Scalar, kDof>::Zero();
    d(0, 0) = d(1, 1) = d(2, 2) = Scalar(1);
    return d;
  }

  // Metres of motion per unit of joint m, for the solvers' step limit: 1 for the length; a bend of
  // |delta b| moves the tip by about |delta b| * length / 2.
  template <class Scalar>
  static Scalar step_length(const Parameters<Scalar>& p, int m) noexcept {
    return m == 2 ? Scalar(1) : p.min_length / Scalar(2);
  }

  template <class Scalar>
  static void limits(const Parameters<Scalar>& p, Joints<Scalar>& lower, Joints<Scalar>& upper) noexcept {
    lower = Joints<Scalar>(-p.max_bend, -p.max_bend, p.min_length);
    upper = Joints<Scalar>(p.max_bend, p.max_bend, p.max_length);
  }

  template <class Scalar>
  static bool feasible(const Parameters<Scalar>& p, const Joints<Scalar>& q) noexcept {
    return q[0] * q[0] + q[1] * q[1] <= p.max_bend * p.max_bend && q[2] >= p.min_length && q[2] <= p.max_length;
  }

  template <class Scalar>
  static void project(const Parameters<Scalar>& p, Joints<Scalar>& q,
                      Eigen::Matrix<Scalar, kDof, kDof>* jacobian = nullptr) noexcept {
    if (jacobian != nullptr) jacobian->setIdentity();
    detail::project_to_disk(p.max_bend, q, jacobian);
    // The length by hand: through detail::project_to_box, GCC 12.2 at -O3 lost this store
    // (docs/implementation_notes.md).
    if (!(q[2] >= p.min_length) || !(q[2] <= p.max_length)) {
      q[2] = q[2] < p.min_length ? p.min_length : p.max_length;
      if (jacobian != nullptr) (*jacobian)(2, 2) = Scalar(0);
    }
  }

  template <class Scalar>
  static Eigen::Matrix<Scalar, kDof, kDof> free_directions(const Parameters<Scalar>& p, const Joints<Scalar>& q,
                                                           const Joints<Scalar>& descent) noexcept {
    Eigen::Matrix<Scalar, kDof, kDof> P = Eigen::Matrix<Scalar, kDof, kDof>::Identity();
    detail::hold_on_circle(p.max_bend, q, descent, P);
    detail::hold_in_box(p.min_length, p.max_length, q, descent, P, 2, 1);
    return P;
  }
};

}  // namespace modalkin
