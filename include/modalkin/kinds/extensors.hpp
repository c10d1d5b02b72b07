#pragma once
// The paper's section kind (section 2.1): three extending actuators at 0, 120 and 240 degrees around
// the backbone, radius r; joint variables the length changes q = (l1, l2, l3), each in [l_min, l_max].
// Extending l1 bends the section towards -x.
//
// The map to configuration coordinates is linear (appendix A, the chord identity in
// docs/mathematics.md):  b = ((l2 + l3 - 2 l1), sqrt(3) (l3 - l2)) / (3 r),  s = L0 + (l1 + l2 + l3) / 3,
// with s_rest = L0 and s_extension = (l1 + l2 + l3) / 3, so that the MSFs keep the paper's truncation
// by total degree in (l1, l2, l3) (codegen/generate.py proves it).
//
// Every section kind has this interface (kinds/*.hpp); the arm reads nothing else of it.

#include <array>

#include <Eigen/Core>

#include "modalkin/core/configuration.hpp"
#include "modalkin/core/section_elements.hpp"
#include "modalkin/kinds/detail/box_limits.hpp"
#include "modalkin/kinds/section_parameters.hpp"

namespace modalkin {

struct Extensors {
  static constexpr const char* name() { return "extensors"; }
  static constexpr int kDof = 3;
  // The feasible set is its box of limits (limits()): solvers need no projection beyond clamping.
  static constexpr bool kBoxLimits = true;
  // The map is linear (configuration_jacobian is constant) and configuration() takes SIMD lanes for q:
  // the batch functions run it on them (batch/detail/kernels.hpp), the same arithmetic as here.
  static constexpr bool kLinearMap = true;
  template <class Scalar>
  using Parameters = SectionParameters<Scalar>;
  template <class Scalar>
  using Joints = Eigen::Matrix<Scalar, kDof, 1>;
  // What a calibration may fit (calibration/): the rest length and the actuators' radius.
  static constexpr std::array<const char*, 2> kGeometry{"rest_length", "radius"};
  template <class Scalar>
  static Scalar& geometry(Parameters<Scalar>& p, int i) noexcept {
    return i == 0 ? p.rest_length : p.radius;
  }

  // What joint variable m of a section is, for messages.
  static constexpr const char* joint_name(int m) {
    return m == 0 ? "actuator 1" : (m == 1 ? "actuator 2" : "actuator 3");
  }

  template <class Scalar>
  static void validate(const Parameters<Scalar>& p, int index) {
    modalkin::validate(p, index);
  }

  // The map's per-section constants, computed once when the arm is built (arm/detail/configuration_map.hpp).
  template <class Scalar>
  struct ConfigurationMap {
    explicit ConfigurationMap(const Parameters<Scalar>& p)
        : inv(Scalar(1) / (Scalar(3) * p.radius)),
          sqrt3_inv(Scalar(1.7320508075688772) * inv),
          rest_length(p.rest_length) {}
    Scalar inv;        // 1 / (3 r)
    Scalar sqrt3_inv;  // sqrt(3) / (3 r)
    Scalar rest_length;
  };

  // Q: Joints<Scalar>, or three SIMD lanes (kLinearMap).
  template <class Scalar, class Q>
  static Configuration<detail::JointValue<Q>> configuration(const ConfigurationMap<Scalar>& m, const Q& q) noexcept {
    using Value = detail::JointValue<Q>;
    return {m.inv * (q[1] + q[2] - Scalar(2) * q[0]), m.sqrt3_inv * (q[2] - q[1]), Value(m.rest_length),
            (q[0] + q[1] + q[2]) / Scalar(3)};
  }
  template <class Scalar>
  static Configuration<Scalar> configuration(const Parameters<Scalar>& p, const Joints<Scalar>& q) noexcept {
    return configuration(ConfigurationMap<Scalar>(p), q);
  }

  template <class Scalar>
  static ConfigurationJacobian<Scalar, kDof> configuration_jacobian(const ConfigurationMap<Scalar>& m,
                                                                    const Joints<Scalar>&) noexcept {
    const Scalar third(Scalar(1) / Scalar(3));
    ConfigurationJacobian<Scalar, kDof> d;
    d << Scalar(-2) * m.inv, m.inv, m.inv, Scalar(0), -m.sqrt3_inv, m.sqrt3_inv, Scalar(0), Scalar(0), Scalar(0), third,
        third, third;
    return d;
  }
  template <class Scalar>
  static ConfigurationJacobian<Scalar, kDof> configuration_jacobian(const Parameters<Scalar>& p,
                                                                    const Joints<Scalar>& q) noexcept {
    return configuration_jacobian(ConfigurationMap<Scalar>(p), q);
  }

  // Metres of motion per unit of joint m, for the solvers' step limit (options.max_step): the joints
  // are lengths.
  template <class Scalar>
  static Scalar step_length(const Parameters<Scalar>&, int) noexcept {
    return Scalar(1);
  }

  // ---- the feasible set: the box [l_min, l_max]^3 ------------------------------------------------
  template <class Scalar>
  static void limits(const Parameters<Scalar>& p, Joints<Scalar>& lower, Joints<Scalar>& upper) noexcept {
    lower.setConstant(p.l_min);
    upper.setConstant(p.l_max);
  }

  template <class Scalar>
  static bool feasible(const Parameters<Scalar>& p, const Joints<Scalar>& q) noexcept {
    return (q.array() >= p.l_min).all() && (q.array() <= p.l_max).all();
  }

  // The nearest feasible point; `jacobian` (when given) receives d project / dq at q.
  template <class Scalar>
  static void project(const Parameters<Scalar>& p, Joints<Scalar>& q,
                      Eigen::Matrix<Scalar, kDof, kDof>* jacobian = nullptr) noexcept {
    if (jacobian != nullptr) jacobian->setIdentity();
    detail::project_to_box(p.l_min, p.l_max, q, jacobian, 0, kDof);
  }

  // The projector onto the directions a solver may move in from q along `descent`: an actuator on a
  // bound that the descent pushes outward is held (the active set).
  template <class Scalar>
  static Eigen::Matrix<Scalar, kDof, kDof> free_directions(const Parameters<Scalar>& p, const Joints<Scalar>& q,
                                                           const Joints<Scalar>& descent) noexcept {
    Eigen::Matrix<Scalar, kDof, kDof> P = Eigen::Matrix<Scalar, kDof, kDof>::Identity();
    detail::hold_in_box(p.l_min, p.l_max, q, descent, P, 0, kDof);
    return P;
  }
};

// The paper's call (section 3): a model evaluated on an extensor section's actuator lengths q at xi,
// with the partials along q when `de` is given.
template <class Model, class Scalar>
void evaluate_extensor_section(const SectionParameters<Scalar>& s, const Vector3<Scalar>& q, const Scalar& xi,
                               ElementVector<Scalar>& e, ElementPartials<Scalar>* de = nullptr) noexcept {
  const Configuration<Scalar> c = Extensors::configuration(s, q);
  if (de == nullptr) {
    Model::evaluate(c, xi, e);
  } else {
    Model::evaluate(c, xi, e, Extensors::configuration_jacobian(s, q), *de);
  }
}

}  // namespace modalkin
