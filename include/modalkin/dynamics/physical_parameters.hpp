#pragma once
// The physical parameters of a section and of a rigid body fixed to a section's tip (docs/dynamics.md
// derives what each one means in the energies). SI units throughout: kg, m, s, N, rad.
//
// Build one by name, as the geometry (kinds/section_parameters.hpp):
//   SectionPhysics<double, 3>{}.with_mass(0.05).with_disc_inertia(0.0125).with_joint_stiffness(700)
// Every field has a default but the mass and the slice inertia, which stay NaN until set and are
// rejected by ArmDynamics with the section's number and the field.

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include "modalkin/core/validation.hpp"

namespace modalkin {

template <class Scalar, int Dof>
struct SectionPhysics {
  using Vector = Eigen::Matrix<Scalar, Dof, 1>;
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

  Scalar mass = Scalar(kNaN);  // kg, the section's, spread evenly along xi: > 0
  // kg m^2: the section's slices' rotational inertia about their own centres (summed over the
  // section), in the slice frame (x, y across the section, z along the backbone). Diagonal, and a
  // physical inertia: each entry at most the sum of the other two.
  Eigen::Matrix<Scalar, 3, 1> slice_inertia = Eigen::Matrix<Scalar, 3, 1>::Constant(Scalar(kNaN));
  Scalar bending_stiffness = Scalar(0);     // EI, N m^2: energy 1/2 EI |b|^2 / s
  Scalar axial_stiffness = Scalar(0);       // ka, N/m: energy 1/2 ka (s - s0)^2
  Scalar rest_arc_length = Scalar(kNaN);    // s0, m: NaN = its arc length at the feasible q nearest 0
  Vector joint_stiffness = Vector::Zero();  // per joint, in its units (N/m, N m/rad): 1/2 k q^2
  Vector joint_damping = Vector::Zero();    // per joint, N s/m or N m s/rad: force -d q_dot
  Scalar limit_stiffness = Scalar(0);       // beyond a joint limit, 1/2 k_lim dist^2 (0: no penalty)
  // How far beyond a limit, as a fraction of the joint's range, a state may go before a step says
  // beyond_limits (the penalty no longer holds the arm).
  Scalar limit_tolerance = Scalar(0.05);
  // Rigid limits: a joint reaching its section's feasible set stops there and bounces off with this
  // coefficient of restitution (1 elastic, 0 plastic) at the instant the step locates. NaN (the
  // default): the limits are the penalty's alone.
  Scalar limit_restitution = Scalar(kNaN);

  SectionPhysics& with_mass(const Scalar& kg) {
    mass = kg;
    return *this;
  }
  SectionPhysics& with_slice_inertia(const Eigen::Matrix<Scalar, 3, 1>& diagonal) {
    slice_inertia = diagonal;
    return *this;
  }
  // A thin disc of the given radius per slice: m r^2 (1/4, 1/4, 1/2) (ROBIO 2011); set the mass first.
  SectionPhysics& with_disc_inertia(const Scalar& radius) {
    slice_inertia = mass * radius * radius * Eigen::Matrix<Scalar, 3, 1>(Scalar(0.25), Scalar(0.25), Scalar(0.5));
    return *this;
  }
  SectionPhysics& with_bending_stiffness(const Scalar& EI) {
    bending_stiffness = EI;
    return *this;
  }
  SectionPhysics& with_axial_stiffness(const Scalar& ka, const Scalar& s0 = Scalar(kNaN)) {
    axial_stiffness = ka;
    rest_arc_length = s0;
    return *this;
  }
  SectionPhysics& with_joint_stiffness(const Scalar& k) {  // every joint of the section
    joint_stiffness.setConstant(k);
    return *this;
  }
  SectionPhysics& with_joint_damping(const Scalar& d) {
    joint_damping.setConstant(d);
    return *this;
  }
  SectionPhysics& with_limit_stiffness(const Scalar& k) {
    limit_stiffness = k;
    return *this;
  }
  SectionPhysics& with_rigid_limits(const Scalar& restitution = Scalar(1)) {
    limit_restitution = restitution;
    return *this;
  }
  bool has_rigid_limits() const noexcept { return limit_restitution == limit_restitution; }

  template <class Other>
  SectionPhysics<Other, Dof> cast() const {
    SectionPhysics<Other, Dof> p;
    p.mass = Other(mass);
    p.slice_inertia = slice_inertia.template cast<Other>();
    p.bending_stiffness = Other(bending_stiffness);
    p.axial_stiffness = Other(axial_stiffness);
    p.rest_arc_length = Other(rest_arc_length);
    p.joint_stiffness = joint_stiffness.template cast<Other>();
    p.joint_damping = joint_damping.template cast<Other>();
    p.limit_stiffness = Other(limit_stiffness);
    p.limit_tolerance = Other(limit_tolerance);
    p.limit_restitution = Other(limit_restitution);
    return p;
  }
};

// A rigid body fixed to a section's tip frame (after its joint offset): an end plate, a payload.
template <class Scalar>
struct TipBody {
  Scalar mass = Scalar(0);                                                    // kg, >= 0 (0: none)
  Eigen::Matrix<Scalar, 3, 1> center = Eigen::Matrix<Scalar, 3, 1>::Zero();   // m, in the tip frame
  Eigen::Matrix<Scalar, 3, 3> inertia = Eigen::Matrix<Scalar, 3, 3>::Zero();  // kg m^2, about center

  static TipBody point_mass(const Scalar& kg,
                            const Eigen::Matrix<Scalar, 3, 1>& at = Eigen::Matrix<Scalar, 3, 1>::Zero()) {
    TipBody b;
    b.mass = kg;
    b.center = at;
    return b;
  }

  template <class Other>
  TipBody<Other> cast() const {
    TipBody<Other> b;
    b.mass = Other(mass);
    b.center = center.template cast<Other>();
    b.inertia = inertia.template cast<Other>();
    return b;
  }
};

namespace detail {

template <class Scalar>
[[noreturn]] void reject_physics(int index, const std::string& field, const Scalar& value, const std::string& rule) {
  std::ostringstream m;
  m << "modalkin: section " << index + 1 << ": " << field << " " << rule << " (got " << value
    << (value == value ? "" : ": not set?") << ")";
  throw std::invalid_argument(m.str());
}

template <class Scalar>
void require_nonnegative(int index, const std::string& field, const Scalar& value) {
  if (!(is_finite(value) && value >= Scalar(0))) reject_physics(index, field, value, "must be finite and >= 0");
}

// An inertia's principal values must satisfy the triangle inequalities (its second moments >= 0).
template <class Scalar>
void require_physical_inertia(int index, const std::string& field, const Eigen::Matrix<Scalar, 3, 1>& I) {
  for (int a = 0; a < 3; ++a) require_nonnegative(index, field + "[" + std::to_string(a) + "]", I[a]);
  const Scalar slack = Scalar(1e-12) * (I[0] + I[1] + I[2]);
  for (int a = 0; a < 3; ++a) {
    if (I[a] > I[(a + 1) % 3] + I[(a + 2) % 3] + slack) {
      reject_physics(index, field + "[" + std::to_string(a) + "]", I[a],
                     "is more than the sum of the other two: not the inertia of a body");
    }
  }
}

template <class Scalar, int Dof>
void validate_physics(const SectionPhysics<Scalar, Dof>& p, int index) {
  if (!(is_finite(p.mass) && p.mass > Scalar(0))) reject_physics(index, "mass", p.mass, "must be finite and > 0 (kg)");
  require_physical_inertia(index, "slice_inertia", p.slice_inertia);
  require_nonnegative(index, "bending_stiffness", p.bending_stiffness);
  require_nonnegative(index, "axial_stiffness", p.axial_stiffness);
  if (p.rest_arc_length == p.rest_arc_length && !(is_finite(p.rest_arc_length) && p.rest_arc_length > Scalar(0))) {
    reject_physics(index, "rest_arc_length", p.rest_arc_length,
                   "must be finite and > 0, or NaN for the unloaded length");
  }
  for (int m = 0; m < Dof; ++m) {
    require_nonnegative(index, "joint_stiffness[" + std::to_string(m) + "]", p.joint_stiffness[m]);
    require_nonnegative(index, "joint_damping[" + std::to_string(m) + "]", p.joint_damping[m]);
  }
  require_nonnegative(index, "limit_stiffness", p.limit_stiffness);
  if (!(is_finite(p.limit_tolerance) && p.limit_tolerance > Scalar(0))) {
    reject_physics(index, "limit_tolerance", p.limit_tolerance, "must be finite and > 0");
  }
  if (p.has_rigid_limits() && !(p.limit_restitution >= Scalar(0) && p.limit_restitution <= Scalar(1))) {
    reject_physics(index, "limit_restitution", p.limit_restitution, "must be in [0, 1], or NaN for no rigid limits");
  }
}

template <class Scalar>
void validate_tip_body(const TipBody<Scalar>& b, int index) {
  require_nonnegative(index, "tip body mass", b.mass);
  for (int a = 0; a < 3; ++a) {
    if (!is_finite(b.center[a])) reject_physics(index, "tip body center", b.center[a], "must be finite");
  }
  const Eigen::Matrix<Scalar, 3, 3>& I = b.inertia;
  const Scalar asymmetry = (I - I.transpose()).cwiseAbs().maxCoeff();
  if (!I.allFinite() || asymmetry > Scalar(1e-12) * (Scalar(1e-300) + I.cwiseAbs().maxCoeff())) {
    reject_physics(index, "tip body inertia", asymmetry, "must be finite and symmetric (max |I - I^T| shown)");
  }
  // A derivative scalar's dynamics is a cast of checked double parameters (ArmDynamics::cast), and
  // Eigen's eigensolver needs a floating-point scalar.
  if constexpr (std::is_floating_point_v<Scalar>) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix<Scalar, 3, 3>> principal(I);
    require_physical_inertia(index, "tip body inertia (principal)", principal.eigenvalues().eval());
  }
}

}  // namespace detail
}  // namespace modalkin
