#pragma once
// A tendon-driven section of fixed length with two antagonistic tendon pairs: four tendons at 0, 90,
// 180 and 270 degrees around the backbone, radius r. Joint variables (2): the pulls q = (d1, d2), in
// metres, on the tendons at 0 and 90 degrees; their antagonists at 180 and 270 degrees pay out the
// same length. A pull d on the tendon at angle a shortens it by d and bends the section towards it:
//
//   b = (d1, d2) / r        (a tendon at angle a, radius r has length s - r (bx cos a + by sin a))
//
// Each pull lies in [-max_pull, max_pull] (negative: the antagonist pulls): a box.
//
//   mk::TendonPairsParametersd{}.with_length(0.12).with_radius(0.008).with_max_pull(0.012)

#include <array>
#include <limits>

#include <Eigen/Core>

#include "modalkin/core/configuration.hpp"
#include "modalkin/kinds/detail/box_limits.hpp"
#include "modalkin/kinds/section_parameters.hpp"

namespace modalkin {

template <class Scalar>
struct TendonPairsParameters {
  Scalar length = Scalar(std::numeric_limits<double>::quiet_NaN());    // m: backbone arc length, > 0
  Scalar radius = Scalar(std::numeric_limits<double>::quiet_NaN());    // m: tendons' distance from the axis, > 0
  Scalar max_pull = Scalar(std::numeric_limits<double>::quiet_NaN());  // m: largest |d| of each pair, > 0

  TendonPairsParameters& with_length(const Scalar& value) {
    length = value;
    return *this;
  }
  TendonPairsParameters& with_radius(const Scalar& value) {
    radius = value;
    return *this;
  }
  TendonPairsParameters& with_max_pull(const Scalar& value) {
    max_pull = value;
    return *this;
  }

  template <class Other>
  TendonPairsParameters<Other> cast() const {
    return {Other(length), Other(radius), Other(max_pull)};
  }
};

using TendonPairsParametersd = TendonPairsParameters<double>;

struct TendonPairs {
  static constexpr const char* name() { return "tendon_pairs"; }
  static constexpr int kDof = 2;
  // The feasible set is its box of limits (limits()): solvers need no projection beyond clamping.
  static constexpr bool kBoxLimits = true;
  // The map is linear (configuration_jacobian is constant) and configuration() takes SIMD lanes for q:
  // the batch functions run it on them (batch/detail/kernels.hpp), the same arithmetic as here.
  static constexpr bool kLinearMap = true;
  template <class Scalar>
  using Parameters = TendonPairsParameters<Scalar>;
  template <class Scalar>
  using Joints = Eigen::Matrix<Scalar, kDof, 1>;
  // What a calibration may fit (calibration/): the backbone length and the tendons' radius.
  static constexpr std::array<const char*, 2> kGeometry{"length", "radius"};
  template <class Scalar>
  static Scalar& geometry(Parameters<Scalar>& p, int i) noexcept {
    return i == 0 ? p.length : p.radius;
  }

  static constexpr const char* joint_name(int m) { return m == 0 ? "d1 (tendon at 0 deg)" : "d2 (tendon at 90 deg)"; }

  template <class Scalar>
  static void validate(const Parameters<Scalar>& p, int index) {
    using detail::is_finite;
    if (!is_finite(p.length)) detail::reject_section(index, "length", p.length, "must be finite");
    if (!is_finite(p.radius)) detail::reject_section(index, "radius", p.radius, "must be finite");
    if (!is_finite(p.max_pull)) detail::reject_section(index, "max_pull", p.max_pull, "must be finite");
    if (!(p.length > 0)) detail::reject_section(index, "length", p.length, "must be > 0");
    if (!(p.radius > 0)) detail::reject_section(index, "radius", p.radius, "must be > 0");
    if (!(p.max_pull > 0)) detail::reject_section(index, "max_pull", p.max_pull, "must be > 0");
    // The tendon drawn in by d spans s - d of the section: none would be left at d = s. (A radius
    // wider than a short piece of a split section is fine: the model spaces no discs.)
    if (!(p.max_pull < p.length)) {
      detail::reject_section(index, "max_pull", p.max_pull,
                             "must be shorter than the section's length: a tendon drawn in by max_pull spans length - "
                             "max_pull of the section, and none would be left");
    }
    detail::reject_long_section(index, "length", p.length);
    detail::reject_wide_bend(index, "max_pull", p.max_pull, Scalar(p.max_pull / p.radius),
                             "bend = max_pull / radius: both in metres?");
  }

  // The map's per-section constants, computed once when the arm is built (arm/detail/configuration_map.hpp).
  // b = d * (1 / r): within an ulp of d / r, without the division on every call.
  template <class Scalar>
  struct ConfigurationMap {
    explicit ConfigurationMap(const Parameters<Scalar>& p) : inv_radius(Scalar(1) / p.radius), length(p.length) {}
    Scalar inv_radius;
    Scalar length;
  };

  // Q: Joints<Scalar>, or two SIMD lanes (kLinearMap).
  template <class Scalar, class Q>
  static Configuration<detail::JointValue<Q>> configuration(const ConfigurationMap<Scalar>& m, const Q& q) noexcept {
    using Value = detail::JointValue<Q>;
    return {q[0] * m.inv_radius, q[1] * m.inv_radius, Value(m.length), Value(0)};
  }
  template <class Scalar>
  static Configuration<Scalar> configuration(const Parameters<Scalar>& p, const Joints<Scalar>& q) noexcept {
    return configuration(ConfigurationMap<Scalar>(p), q);
  }

  template <class Scalar>
  static ConfigurationJacobian<Scalar, kDof> configuration_jacobian(const ConfigurationMap<Scalar>& m,
                                                                    const Joints<Scalar>&) noexcept {
    ConfigurationJacobian<Scalar, kDof> d = ConfigurationJacobian<Scalar, kDof>::Zero();
    d(0, 0) = d(1, 1) = m.inv_radius;
    return d;
  }
  template <class Scalar>
  static ConfigurationJacobian<Scalar, kDof> configuration_jacobian(const Parameters<Scalar>& p,
                                                                    const Joints<Scalar>& q) noexcept {
    return configuration_jacobian(ConfigurationMap<Scalar>(p), q);
  }

  template <class Scalar>
  static Scalar step_length(const Parameters<Scalar>&, int) noexcept {
    return Scalar(1);  // pulls are lengths
  }

  template <class Scalar>
  static void limits(const Parameters<Scalar>& p, Joints<Scalar>& lower, Joints<Scalar>& upper) noexcept {
    lower.setConstant(-p.max_pull);
    upper.setConstant(p.max_pull);
  }

  template <class Scalar>
  static bool feasible(const Parameters<Scalar>& p, const Joints<Scalar>& q) noexcept {
    return (q.array() >= -p.max_pull).all() && (q.array() <= p.max_pull).all();
  }

  template <class Scalar>
  static void project(const Parameters<Scalar>& p, Joints<Scalar>& q,
                      Eigen::Matrix<Scalar, kDof, kDof>* jacobian = nullptr) noexcept {
    if (jacobian != nullptr) jacobian->setIdentity();
    detail::project_to_box(Scalar(-p.max_pull), p.max_pull, q, jacobian, 0, kDof);
  }

  template <class Scalar>
  static Eigen::Matrix<Scalar, kDof, kDof> free_directions(const Parameters<Scalar>& p, const Joints<Scalar>& q,
                                                           const Joints<Scalar>& descent) noexcept {
    Eigen::Matrix<Scalar, kDof, kDof> P = Eigen::Matrix<Scalar, kDof, kDof>::Identity();
    detail::hold_in_box(Scalar(-p.max_pull), p.max_pull, q, descent, P, 0, kDof);
    return P;
  }
};

}  // namespace modalkin
