// modalkin.Dynamics: an arm's physical parameters and its equations of motion, statics, steps and
// rollouts (single and batch, on threads without the GIL), from the C++ library (dynamics/).
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <typeinfo>
#include <vector>

#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include "core/arrays.hpp"
#include "bindings.hpp"
#include "dynamics/dynamics_object.hpp"
#include "modalkin/paper/prototype.hpp"
#include "modalkin/paper/prototype_dynamics.hpp"

namespace modalkin::python {

using namespace nb::literals;

namespace {

constexpr const char* kArrayLike = "numpy.typing.ArrayLike";
constexpr const char* kNDArray = "numpy.typing.NDArray[numpy.float64]";
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string class_name(nb::handle h) { return nb::cast<std::string>(nb::handle(h.type()).attr("__name__")); }

[[noreturn]] void not_finite(const InArray& a, const char* what, const char* name, const std::size_t* index,
                             double value) {
  std::ostringstream m;
  m << what << ": " << name;
  for (std::size_t d = 0; d < a.ndim(); ++d) m << "[" << index[d] << "]";
  m << " = " << value << ": must be finite";
  throw nb::value_error(m.str().c_str());
}

// The first non-finite entry of a float64 array, named: "q[2] = nan". Hot: one pass over the entries
// (the last index fastest), the message only built for the entry that fails.
void require_finite(const InArray& a, const char* what, const char* name) {
  const std::size_t ndim = a.ndim();
  for (std::size_t d = 0; d < ndim; ++d) {
    if (a.shape(d) == 0) return;
  }
  std::size_t index[InArray::kMaxDims] = {};
  std::ptrdiff_t offset = 0;
  for (;;) {
    if (!std::isfinite(a.data()[offset])) not_finite(a, what, name, index, a.data()[offset]);
    std::size_t d = ndim;
    for (; d > 0; --d) {
      offset += a.stride(d - 1);
      if (++index[d - 1] < a.shape(d - 1)) break;
      offset -= a.stride(d - 1) * static_cast<std::ptrdiff_t>(a.shape(d - 1));
      index[d - 1] = 0;
    }
    if (d == 0) return;
  }
}

// A joint vector argument (n,), finite, copied into v (the dynamics' scratch: no allocation).
void joints_into(const AnyDynamics& dyn, nb::handle value, const char* name, const char* what, Eigen::VectorXd& v) {
  const InArray a = as_float64(value, name);
  require_shape(a, name, {static_cast<long>(dyn.num_joints())});
  require_finite(a, what, name);
  copy_row(a, 0, v);
}

Eigen::VectorXd joints_of(const AnyDynamics& dyn, nb::handle value, const char* name, const char* what) {
  Eigen::VectorXd v(dyn.num_joints());
  joints_into(dyn, value, name, what, v);
  return v;
}

[[noreturn]] void failed(const char* what) {
  throw nb::value_error((std::string(what) + ": the result is not finite (the state overflows the model)").c_str());
}

Eigen::VectorXd per_joint_gains(nb::handle value, const char* name, int n) {
  Eigen::VectorXd out(n);
  if (PyFloat_Check(value.ptr()) || PyLong_Check(value.ptr())) {
    out.setConstant(nb::cast<double>(value));
  } else {
    const InArray a = as_float64(value, name);
    require_shape(a, name, {n});
    out = to_vector(a);
  }
  for (int j = 0; j < n; ++j) {
    if (!std::isfinite(out[j])) {
      throw nb::value_error((std::string(name) + "[" + std::to_string(j) + "] must be finite").c_str());
    }
  }
  return out;
}

// ---- modalkin.SectionPhysics, TipBody

Eigen::VectorXd joint_values(nb::handle value, const char* name) {
  if (PyFloat_Check(value.ptr()) || PyLong_Check(value.ptr()))
    return Eigen::VectorXd::Constant(1, nb::cast<double>(value));
  const InArray a = as_float64(value, name);
  if (a.ndim() != 1 || a.shape(0) == 0) {
    throw nb::value_error(
        (std::string(name) + ": a number, or one value per joint of the section (got shape " + shape_text(a) + ")")
            .c_str());
  }
  return to_vector(a);
}

PhysicsSpec make_physics(double mass, nb::handle slice_inertia, double bending_stiffness, double axial_stiffness,
                         double rest_arc_length, nb::handle joint_stiffness, nb::handle joint_damping,
                         double limit_stiffness, double limit_tolerance, nb::handle disc_radius,
                         nb::handle limit_restitution) {
  PhysicsSpec s;
  s.mass = mass;
  if (!slice_inertia.is_none() && !disc_radius.is_none()) {
    throw nb::value_error("SectionPhysics: give slice_inertia or disc_radius, not both");
  }
  if (!slice_inertia.is_none()) {
    const InArray I = as_float64(slice_inertia, "slice_inertia");
    require_shape(I, "slice_inertia", {3});
    s.slice_inertia = to_vector3(I);
  } else if (!disc_radius.is_none()) {  // a thin disc per slice, as SectionPhysics::with_disc_inertia
    const double r = nb::cast<double>(disc_radius);
    s.slice_inertia = mass * r * r * Eigen::Vector3d(0.25, 0.25, 0.5);
  }
  s.bending_stiffness = bending_stiffness;
  s.axial_stiffness = axial_stiffness;
  s.rest_arc_length = rest_arc_length;
  s.joint_stiffness = joint_values(joint_stiffness, "joint_stiffness");
  s.joint_damping = joint_values(joint_damping, "joint_damping");
  s.limit_stiffness = limit_stiffness;
  s.limit_tolerance = limit_tolerance;
  if (!limit_restitution.is_none()) s.limit_restitution = nb::cast<double>(limit_restitution);
  return s;
}

void construct_physics(PhysicsSpec* p, double mass, nb::handle slice_inertia, double bending_stiffness,
                       double axial_stiffness, double rest_arc_length, nb::handle joint_stiffness,
                       nb::handle joint_damping, double limit_stiffness, double limit_tolerance, nb::handle disc_radius,
                       nb::handle limit_restitution) {
  new (p) PhysicsSpec(make_physics(mass, slice_inertia, bending_stiffness, axial_stiffness, rest_arc_length,
                                   joint_stiffness, joint_damping, limit_stiffness, limit_tolerance, disc_radius,
                                   limit_restitution));
}

std::string number(double x) { return nb::cast<std::string>(nb::repr(nb::float_(x))); }

PhysicsSpec prototype_physics(double radius) {
  const SectionPhysics<double, 3> p = paper::prototype_section_physics<double>(radius);
  PhysicsSpec s;
  s.mass = p.mass;
  s.slice_inertia = p.slice_inertia;
  s.bending_stiffness = p.bending_stiffness;
  s.joint_stiffness = Eigen::VectorXd::Constant(1, p.joint_stiffness[0]);  // the same for every actuator
  s.joint_damping = Eigen::VectorXd::Constant(1, p.joint_damping[0]);
  s.limit_stiffness = p.limit_stiffness;
  return s;
}

std::string values_text(const Eigen::VectorXd& v) {
  if (v.size() == 1) return number(v[0]);
  std::string s = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? ", " : "") + number(v[i]);
  return s + "]";
}

nb::object values_object(const Eigen::VectorXd& v) {
  if (v.size() == 1) return nb::float_(v[0]);
  return from_vector(v);
}

void bind_physics(nb::module_& m) {
  nb::class_<PhysicsSpec>(m, "SectionPhysics",
                          "A section's physical parameters (SI units: kg, m, s, N, rad). docs/dynamics.md derives\n"
                          "what each means in the energies. Checked where Dynamics is built, as in C++ (ValueError\n"
                          "naming the section and the field): mass and slice inertia must be set.")
      .def("__init__", &construct_physics, "mass"_a, "slice_inertia"_a.none() = nb::none(), "bending_stiffness"_a = 0.0,
           "axial_stiffness"_a = 0.0, "rest_arc_length"_a = kNaN, "joint_stiffness"_a = 0.0, "joint_damping"_a = 0.0,
           "limit_stiffness"_a = 0.0, "limit_tolerance"_a = 0.05, nb::kw_only(), "disc_radius"_a.none() = nb::none(),
           "limit_restitution"_a.none() = nb::none(),
           nb::sig(
               "def __init__(self, mass: float, slice_inertia: numpy.typing.ArrayLike | None = None, "
               "bending_stiffness: float = 0.0, axial_stiffness: float = 0.0, rest_arc_length: float = float('nan'), "
               "joint_stiffness: float | numpy.typing.ArrayLike = 0.0, joint_damping: float | "
               "numpy.typing.ArrayLike = 0.0, limit_stiffness: float = 0.0, limit_tolerance: float = 0.05, *, "
               "disc_radius: float | None = None, limit_restitution: float | None = None) -> None"),
           "mass: kg, the section's, spread evenly along it (> 0).\n"
           "slice_inertia: kg m^2, (3,): the slices' rotational inertia about their centres, summed over the\n"
           "section, in the slice frame (x, y across, z along the backbone); or disc_radius (m): a thin disc\n"
           "per slice, m r^2 (1/4, 1/4, 1/2).\n"
           "bending_stiffness: EI, N m^2 (energy 1/2 EI |b|^2 / s). axial_stiffness: N/m about\n"
           "rest_arc_length (m; NaN: the arc length at the feasible joints nearest zero).\n"
           "joint_stiffness, joint_damping: per joint in its units (N/m or N m/rad; N s/m or N m s/rad), one\n"
           "number for every joint or one each. limit_stiffness: the penalty beyond a joint limit;\n"
           "limit_tolerance: how far beyond (a fraction of the range) a state may go before a step says\n"
           "beyond_limits. limit_restitution: rigid limits, 0 (plastic) to 1 (elastic): a step stops each\n"
           "joint at its section's feasible set and bounces it off with this restitution; None: the\n"
           "penalty alone.")
      .def_rw("mass", &PhysicsSpec::mass, "kg")
      .def_prop_ro(
          "slice_inertia", [](const PhysicsSpec& p) { return from_vector(p.slice_inertia); },
          nb::sig((std::string("def slice_inertia(self) -> ") + kNDArray).c_str()), "kg m^2, (3,)")
      .def_rw("bending_stiffness", &PhysicsSpec::bending_stiffness, "EI, N m^2")
      .def_rw("axial_stiffness", &PhysicsSpec::axial_stiffness, "N/m")
      .def_rw("rest_arc_length", &PhysicsSpec::rest_arc_length, "m (NaN: the unloaded length)")
      .def_prop_ro(
          "joint_stiffness", [](const PhysicsSpec& p) { return values_object(p.joint_stiffness); },
          "per joint (a number: every joint)")
      .def_prop_ro(
          "joint_damping", [](const PhysicsSpec& p) { return values_object(p.joint_damping); },
          "per joint (a number: every joint)")
      .def_rw("limit_stiffness", &PhysicsSpec::limit_stiffness, "beyond a joint limit, in the joint's units")
      .def_rw("limit_tolerance", &PhysicsSpec::limit_tolerance, "a fraction of the joint's range")
      .def_prop_rw(
          "limit_restitution",
          [](const PhysicsSpec& p) -> std::optional<double> {
            if (std::isnan(p.limit_restitution)) return std::nullopt;
            return p.limit_restitution;
          },
          [](PhysicsSpec& p, std::optional<double> e) { p.limit_restitution = e ? *e : kNaN; },
          "rigid limits' restitution, 0 to 1 (None: no rigid limits, the penalty alone)")
      .def("__reduce__",
           [](const PhysicsSpec& p) {  // the keyword-only restitution through functools.partial
             nb::object make = nb::borrow(nb::type<PhysicsSpec>());
             if (!std::isnan(p.limit_restitution)) {
               make =
                   nb::module_::import_("functools").attr("partial")(make, "limit_restitution"_a = p.limit_restitution);
             }
             return nb::make_tuple(
                 make,
                 nb::make_tuple(p.mass, from_vector(p.slice_inertia), p.bending_stiffness, p.axial_stiffness,
                                p.rest_arc_length, values_object(p.joint_stiffness), values_object(p.joint_damping),
                                p.limit_stiffness, p.limit_tolerance));
           })
      .def("__repr__", [](const PhysicsSpec& p) {
        return "SectionPhysics(mass=" + number(p.mass) + ", slice_inertia=[" + number(p.slice_inertia[0]) + ", " +
            number(p.slice_inertia[1]) + ", " + number(p.slice_inertia[2]) +
            "], bending_stiffness=" + number(p.bending_stiffness) + ", axial_stiffness=" + number(p.axial_stiffness) +
            ", rest_arc_length=" + number(p.rest_arc_length) + ", joint_stiffness=" + values_text(p.joint_stiffness) +
            ", joint_damping=" + values_text(p.joint_damping) + ", limit_stiffness=" + number(p.limit_stiffness) +
            ", limit_tolerance=" + number(p.limit_tolerance) +
            (std::isnan(p.limit_restitution) ? std::string() : ", limit_restitution=" + number(p.limit_restitution)) +
            ")";
      });

  m.def("prototype_section_physics", &prototype_physics, "radius"_a = paper::prototype_section<double>().radius,
        "The prototype's section physics (docs/dynamics.md): 0.05 kg, a disc of the given radius per slice,\n"
        "EI = 0.00375 N m^2, 700 N/m and 15 N s/m per actuator, 1e6 N/m beyond the limits (ROBIO 2011).");

  using Body = TipBody<double>;
  nb::class_<Body>(m, "TipBody",
                   "A rigid body fixed to a section's tip frame (after its joint offset): a plate, a payload.")
      .def(
          "__init__",
          [](Body* b, double mass, nb::handle center, nb::handle inertia) {
            Body out;
            out.mass = mass;
            if (!center.is_none()) {
              const InArray c = as_float64(center, "center");
              require_shape(c, "center", {3});
              out.center = to_vector3(c);
            }
            if (!inertia.is_none()) {
              const InArray I = as_float64(inertia, "inertia");
              require_shape(I, "inertia", {3, 3});
              out.inertia = to_matrix3(I);
            }
            new (b) Body(out);
          },
          "mass"_a = 0.0, "center"_a.none() = nb::none(), "inertia"_a.none() = nb::none(),
          nb::sig("def __init__(self, mass: float = 0.0, center: numpy.typing.ArrayLike | None = None, inertia: "
                  "numpy.typing.ArrayLike | None = None) -> None"),
          "mass: kg (>= 0; 0: none). center: m, (3,), in the tip frame. inertia: kg m^2, (3, 3), about the\n"
          "centre, symmetric and physical.")
      .def_rw("mass", &Body::mass, "kg")
      .def_prop_ro(
          "center", [](const Body& b) { return from_vector(b.center); },
          nb::sig((std::string("def center(self) -> ") + kNDArray).c_str()), "m, (3,)")
      .def_prop_ro(
          "inertia", [](const Body& b) { return from_matrix(b.inertia); },
          nb::sig((std::string("def inertia(self) -> ") + kNDArray).c_str()), "kg m^2, (3, 3)")
      .def("__reduce__",
           [](const Body& b) {
             return nb::make_tuple(nb::type<Body>(),
                                   nb::make_tuple(b.mass, from_vector(b.center), from_matrix(b.inertia)));
           })
      .def("__repr__", [](const Body& b) {
        return "TipBody(mass=" + number(b.mass) + ", center=[" + number(b.center[0]) + ", " + number(b.center[1]) +
            ", " + number(b.center[2]) + "])";
      });

  nb::class_<Energies<double>>(m, "Energies", "The arm's energies at a state, J.")
      .def_ro("kinetic", &Energies<double>::kinetic, "1/2 v^T M v")
      .def_ro("gravity", &Energies<double>::gravity, "the gravitational potential (0 at the base's height)")
      .def_ro("elastic", &Energies<double>::elastic, "bending, axial, joint springs and the limit penalty")
      .def_prop_ro(
          "total", [](const Energies<double>& e) { return e.total(); },
          "their sum: constant in undamped, unforced motion")
      .def("__repr__", [](const Energies<double>& e) {
        return "Energies(kinetic=" + number(e.kinetic) + ", gravity=" + number(e.gravity) +
            ", elastic=" + number(e.elastic) + ")";
      });
}

// ---- modalkin.Dynamics

void construct_dynamics(PyDynamics* self, nb::object arm, nb::sequence physics, nb::handle tips, nb::handle gravity,
                        int nodes) {
  PyArm* a = nullptr;
  if (!nb::try_cast(arm, a) || a == nullptr)
    throw nb::type_error(("arm: a modalkin.Arm, got " + class_name(arm)).c_str());
  PyDynamics made;
  made.arm = arm;
  const std::size_t N = static_cast<std::size_t>(a->impl->num_sections());
  if (nb::len(physics) != N) {
    throw nb::value_error(("physics: " + std::to_string(nb::len(physics)) + " SectionPhysics for " + std::to_string(N) +
                           " sections (one per section)")
                              .c_str());
  }
  for (std::size_t k = 0; k < N; ++k) {
    PhysicsSpec p;
    if (!nb::try_cast(physics[k], p)) {
      throw nb::type_error(
          ("physics[" + std::to_string(k) + "]: a SectionPhysics, got " + class_name(physics[k])).c_str());
    }
    made.spec.physics.push_back(p);
  }
  if (!tips.is_none()) {
    const nb::sequence list = nb::borrow<nb::sequence>(tips);
    if (nb::len(list) != N) {
      throw nb::value_error(("tips: " + std::to_string(nb::len(list)) + " TipBody for " + std::to_string(N) +
                             " sections (one per section, or None)")
                                .c_str());
    }
    for (std::size_t k = 0; k < N; ++k) {
      TipBody<double> b;
      if (!nb::try_cast(list[k], b)) {
        throw nb::type_error(("tips[" + std::to_string(k) + "]: a TipBody, got " + class_name(list[k])).c_str());
      }
      made.spec.tips.push_back(b);
    }
    made.tips_given = true;
  }
  const InArray g = as_float64(gravity, "gravity");
  require_shape(g, "gravity", {3});
  made.spec.gravity = to_vector3(g);
  if (nodes < 0) throw nb::value_error("nodes: the quadrature nodes per section, 1 to 128 (0: the model's own)");
  made.spec.nodes = nodes;
  made.impl.reset(a->impl->new_dynamics(made.spec));  // std::invalid_argument (ValueError) naming section and field
  new (self) PyDynamics(std::move(made));
}

nb::object checked(const char* what, Status s, const OutArray& out) {
  if (s != Status::ok) failed(what);
  return out.object();
}

nb::object mass_matrix(const PyDynamics& self, nb::handle q) {
  const AnyDynamics& dyn = *self.impl;
  Eigen::VectorXd& Q = dyn.scratch(0);
  joints_into(dyn, q, "q", "mass_matrix", Q);
  const std::size_t n = static_cast<std::size_t>(dyn.num_joints());
  OutArray out = new_array({n, n});
  return checked("mass_matrix", dyn.mass_matrix(Q, out.data()), out);
}

nb::object coriolis_matrix(const PyDynamics& self, nb::handle q, nb::handle v) {
  const AnyDynamics& dyn = *self.impl;
  Eigen::VectorXd &Q = dyn.scratch(0), &V = dyn.scratch(1);
  joints_into(dyn, q, "q", "coriolis_matrix", Q);
  joints_into(dyn, v, "v", "coriolis_matrix", V);
  const std::size_t n = static_cast<std::size_t>(dyn.num_joints());
  OutArray out = new_array({n, n});
  return checked("coriolis_matrix", dyn.coriolis_matrix(Q, V, out.data()), out);
}

nb::object bias_forces(const PyDynamics& self, nb::handle q, nb::handle v) {
  const AnyDynamics& dyn = *self.impl;
  Eigen::VectorXd &Q = dyn.scratch(0), &V = dyn.scratch(1);
  joints_into(dyn, q, "q", "bias_forces", Q);
  joints_into(dyn, v, "v", "bias_forces", V);
  OutArray out = new_array({static_cast<std::size_t>(dyn.num_joints())});
  return checked("bias_forces", dyn.bias_forces(Q, V, out.data()), out);
}

nb::object inverse_dynamics(const PyDynamics& self, nb::handle q, nb::handle v, nb::handle a) {
  const AnyDynamics& dyn = *self.impl;
  Eigen::VectorXd &Q = dyn.scratch(0), &V = dyn.scratch(1), &A = dyn.scratch(2);
  joints_into(dyn, q, "q", "inverse_dynamics", Q);
  joints_into(dyn, v, "v", "inverse_dynamics", V);
  joints_into(dyn, a, "a", "inverse_dynamics", A);
  OutArray out = new_array({static_cast<std::size_t>(dyn.num_joints())});
  return checked("inverse_dynamics", dyn.inverse_dynamics(Q, V, A, out.data()), out);
}

nb::object forward_dynamics(const PyDynamics& self, nb::handle q, nb::handle v, nb::handle tau) {
  const AnyDynamics& dyn = *self.impl;
  Eigen::VectorXd &Q = dyn.scratch(0), &V = dyn.scratch(1), &T = dyn.scratch(2);
  joints_into(dyn, q, "q", "forward_dynamics", Q);
  joints_into(dyn, v, "v", "forward_dynamics", V);
  joints_into(dyn, tau, "tau", "forward_dynamics", T);
  OutArray out = new_array({static_cast<std::size_t>(dyn.num_joints())});
  return checked("forward_dynamics", dyn.forward_dynamics(Q, V, T, out.data()), out);
}

PyObject* beyond_limits_warning = nullptr;  // the warning type, made once in bind_dynamics; the module's for its life

// The arm whose joints are the dynamics' state: the given arm, or a routed arm's chain (the sections'
// own pulls), so that one set of coordinates goes with a Dynamics.
nb::object dynamics_arm(PyDynamics& self) {
  const PyArm& given = nb::cast<const PyArm&>(self.arm);
  if (!given.routed) return self.arm;
  if (!self.chain.is_valid()) {
    io::ArmDescription chain = description_of_arm(given);
    chain.routed = false;
    chain.routed_limits = RoutedLimits::motor_travel;
    self.chain = arm_object(chain);
  }
  return self.chain;
}

// Warns BeyondLimitsWarning (raises when warnings are errors) for a pose outside the feasible set: what
// the model gives there is an extrapolation past the arm's mechanical limits.
void flag_beyond_limits(const AnyDynamics& dyn, const Eigen::VectorXd& q, const char* what) {
  if (dyn.within_limits(q)) return;
  const Eigen::VectorXd lo = dyn.lower_limits(), hi = dyn.upper_limits();
  std::ostringstream m;
  m.precision(6);
  m << what << ": q is outside the arm's joint limits";
  for (Eigen::Index j = 0; j < q.size(); ++j) {
    if (q[j] < lo[j] || q[j] > hi[j]) {
      m << " (q[" << j << "] = " << q[j] << " beyond [" << lo[j] << ", " << hi[j] << "])";
      break;
    }
  }
  m << ": the forces there are the model's extrapolation past the arm's mechanical limits, with the physics' limit "
       "penalty (limit_stiffness; none at 0)";
  if (PyErr_WarnEx(beyond_limits_warning, m.str().c_str(), 1) != 0) throw nb::python_error();
}

nb::object joint_forces(const PyDynamics& self, nb::handle tensions) {
  const AnyDynamics& dyn = *self.impl;
  const std::string why = dyn.tension_support();
  if (!why.empty()) throw nb::value_error(("joint_forces" + why.substr(why.find(':'))).c_str());
  const InArray t = as_float64(tensions, "tensions");
  require_shape(t, "tensions", {static_cast<long>(2 * dyn.num_joints())});
  require_finite(t, "joint_forces", "tensions");
  const Eigen::VectorXd T = to_vector(t);
  if ((T.array() < 0).any())
    throw nb::value_error("joint_forces: tensions must be >= 0 (N): a tendon pulls, never pushes");
  OutArray out = new_array({static_cast<std::size_t>(dyn.num_joints())});
  return checked("joint_forces", dyn.joint_forces(T, out.data()), out);
}

nb::object tendon_tensions(const PyDynamics& self, nb::handle motors, nb::handle q, double stiffness) {
  const AnyDynamics& dyn = *self.impl;
  const std::string why = dyn.tension_support();
  if (!why.empty()) throw nb::value_error(("tensions" + why.substr(why.find(':'))).c_str());
  const InArray m = as_float64(motors, "motors");
  require_shape(m, "motors", {static_cast<long>(2 * dyn.num_joints())});
  require_finite(m, "tensions", "motors");
  const Eigen::VectorXd Q = joints_of(dyn, q, "q", "tensions");
  if (!(stiffness > 0) || !std::isfinite(stiffness)) {
    throw nb::value_error("tensions: stiffness must be finite and > 0 (N/m): each tendon's, from motor to anchor");
  }
  OutArray out = new_array({static_cast<std::size_t>(2 * dyn.num_joints())});
  return checked("tensions", dyn.tensions(to_vector(m), Q, stiffness, out.data()), out);
}

Energies<double> energies(const PyDynamics& self, nb::handle q, nb::handle v) {
  const AnyDynamics& dyn = *self.impl;
  Eigen::VectorXd &Q = dyn.scratch(0), &V = dyn.scratch(1);
  joints_into(dyn, q, "q", "energies", Q);
  if (v.is_none()) {
    V.setZero();
  } else {
    joints_into(dyn, v, "v", "energies", V);
  }
  Energies<double> e;
  if (dyn.energies(Q, V, e) != Status::ok) failed("energies");
  return e;
}

nb::object holding_forces(const PyDynamics& self, nb::handle q) {
  const AnyDynamics& dyn = *self.impl;
  Eigen::VectorXd& Q = dyn.scratch(0);
  joints_into(dyn, q, "q", "holding_forces", Q);
  flag_beyond_limits(dyn, Q, "holding_forces");
  OutArray out = new_array({static_cast<std::size_t>(dyn.num_joints())});
  return checked("holding_forces", dyn.holding_forces(Q, out.data()), out);
}

nb::tuple equilibrium(const PyDynamics& self, nb::handle tau, nb::handle q0, int max_iterations, double tolerance) {
  const AnyDynamics& dyn = *self.impl;
  const Eigen::VectorXd T =
      tau.is_none() ? Eigen::VectorXd::Zero(dyn.num_joints()) : joints_of(dyn, tau, "tau", "equilibrium");
  Eigen::VectorXd q = q0.is_none() ? Eigen::VectorXd::Zero(dyn.num_joints()) : joints_of(dyn, q0, "q0", "equilibrium");
  if (q0.is_none()) q = q.cwiseMax(dyn.lower_limits()).cwiseMin(dyn.upper_limits());
  if (max_iterations < 1) throw nb::value_error("equilibrium: max_iterations must be >= 1");
  if (!(tolerance > 0) || !std::isfinite(tolerance)) throw nb::value_error("equilibrium: tolerance must be > 0");
  StaticsOptions options;
  options.max_iterations = max_iterations;
  options.tolerance = tolerance;
  StaticsReport report;
  const StaticsStatus s = dyn.equilibrium(T, q, options, report);
  if (s == StaticsStatus::invalid_input) failed("equilibrium");
  return nb::make_tuple(from_vector(q), s, report.iterations, report.residual);
}

nb::tuple static_stability(const PyDynamics& self, nb::handle q) {
  const AnyDynamics& dyn = *self.impl;
  Eigen::VectorXd& Q = dyn.scratch(0);
  joints_into(dyn, q, "q", "static_stability", Q);
  StaticStability out;
  if (dyn.static_stability(Q, out) != Status::ok) failed("static_stability");
  return nb::make_tuple(out.smallest_curvature, out.stable);
}

nb::tuple step(const PyDynamics& self, nb::handle q, nb::handle v, nb::handle tau, double dt, Integrator integrator) {
  const AnyDynamics& dyn = *self.impl;
  Eigen::VectorXd Q = joints_of(dyn, q, "q", "step"), V = joints_of(dyn, v, "v", "step");
  Eigen::VectorXd& T = dyn.scratch(2);
  if (tau.is_none()) {
    T.setZero();
  } else {
    joints_into(dyn, tau, "tau", "step", T);
  }
  if (!(dt > 0) || !std::isfinite(dt)) throw nb::value_error("step: dt must be finite and > 0 (s)");
  const StepStatus s = dyn.step(Q, V, T, dt, integrator);
  return nb::make_tuple(from_vector(Q), from_vector(V), s);
}

nb::tuple least_tensions(const PyDynamics& self, nb::handle tau, double pretension, double max_tension) {
  const AnyDynamics& dyn = *self.impl;
  const std::string why = dyn.tension_support();
  if (!why.empty()) throw nb::value_error(why.c_str());
  const Eigen::VectorXd T = joints_of(dyn, tau, "tau", "least_tensions");
  if (!(pretension >= 0) || !std::isfinite(pretension)) {
    throw nb::value_error("least_tensions: pretension must be finite and >= 0 (N)");
  }
  if (!(max_tension > 0)) throw nb::value_error("least_tensions: max_tension must be > 0 (N)");
  OutArray out = new_array({static_cast<std::size_t>(2 * dyn.num_joints())});
  const TensionStatus s = dyn.least_tensions(T, pretension, max_tension, out.data());
  if (s == TensionStatus::invalid_input) failed("least_tensions");
  return nb::make_tuple(out.object(), s);
}

// ---- rollouts

// The force argument as the C++ rollout reads it; holds the arrays it points into.
struct ForceArgument {
  ForceSpec spec;
  InArray values, path_q, path_v, path_a;
  Eigen::MatrixXd zero_path;  // v or a of a computed-torque path not given
  nb::object callable;
  std::string error;                             // a callable's wrong result
  std::optional<nb::python_error> python_error;  // what a callable raised
};

const PyDynamics& dynamics_of(nb::handle h, const char* what) {
  PyDynamics* d = nullptr;
  if (!nb::try_cast(h, d) || d == nullptr)
    throw nb::type_error((std::string(what) + ": a modalkin.Dynamics, got " + class_name(h)).c_str());
  return *d;
}

// An array read as (M or 1, steps or 1, n), broadcast as numpy does.
void broadcast_rows(ForceArgument& f, const InArray& a, std::size_t M, int steps, long n, const char* name) {
  const std::size_t d = a.ndim();
  const std::size_t rows = d == 3 ? a.shape(0) : 1, times = d >= 2 ? a.shape(d - 2) : 1;
  if (d < 1 || d > 3 || a.shape(d - 1) != static_cast<std::size_t>(n) || (rows != 1 && rows != M) ||
      (times != 1 && times != static_cast<std::size_t>(steps))) {
    throw nb::value_error((std::string(name) + " has shape " + shape_text(a) + ": expected (" + std::to_string(n) +
                           ",) for a constant force, (steps, n) = (" + std::to_string(steps) + ", " +
                           std::to_string(n) + ") per step, or (M, steps or 1, n) with M = " + std::to_string(M) +
                           " rollouts")
                              .c_str());
  }
  f.spec.data = a.data();
  f.spec.joint_stride = a.stride(d - 1);
  f.spec.step_stride = times == 1 ? 0 : a.stride(d - 2);
  f.spec.rollout_stride = rows == 1 ? 0 : a.stride(0);
}

void path_array(const nb::object& value, const char* name, int steps, long n, InArray& held, const double*& data,
                ForceArgument& f) {
  if (value.is_none()) {
    if (f.zero_path.size() == 0) f.zero_path.setZero(n, steps);
    data = f.zero_path.data();  // column-major n x steps: C order steps x n
    return;
  }
  held = as_float64(value, name);
  require_shape(held, name, {-1, n});
  if (held.shape(0) < static_cast<std::size_t>(steps)) {
    throw nb::value_error((std::string(name) + " has " + std::to_string(held.shape(0)) + " rows for " +
                           std::to_string(steps) + " steps: one per step")
                              .c_str());
  }
  require_finite(held, "ComputedTorque", name);
  if (held.stride(1) != 1 || held.stride(0) != n) {  // the controller reads C order
    held = as_float64(nb::module_::import_("numpy").attr("ascontiguousarray")(value, "dtype"_a = "float64"), name);
  }
  data = held.data();
}

void force_argument(ForceArgument& f, nb::handle forces, const AnyDynamics& dyn, std::size_t M, int steps, bool batch) {
  const long n = dyn.num_joints();
  if (forces.is_none()) return;
  PyPD* pd = nullptr;
  PyComputedTorque* ct = nullptr;
  if (nb::try_cast(forces, pd) && pd != nullptr) {
    f.spec.type = ForceSpec::Type::pd;
    f.values = as_float64(pd->target, "PD.target");
    const InArray& target = f.values;
    const std::size_t d = target.ndim();
    if (!((d == 1 || d == 2) && target.shape(d - 1) == static_cast<std::size_t>(n) &&
          (d == 1 || target.shape(0) == M || target.shape(0) == 1))) {
      throw nb::value_error(("PD.target has shape " + shape_text(target) +
                             ": expected (n,) or (M, n) with n = " + std::to_string(n) + ", M = " + std::to_string(M))
                                .c_str());
    }
    require_finite(target, "PD", "target");
    f.spec.data = target.data();
    f.spec.joint_stride = target.stride(d - 1);
    f.spec.rollout_stride = d == 2 && target.shape(0) == M && M > 1 ? target.stride(0) : 0;
    f.spec.step_stride = 0;
    f.spec.kp = per_joint_gains(pd->kp, "PD.kp", static_cast<int>(n));
    f.spec.kd = per_joint_gains(pd->kd, "PD.kd", static_cast<int>(n));
    f.spec.hold_against_gravity = pd->hold_against_gravity;
    return;
  }
  if (nb::try_cast(forces, ct) && ct != nullptr) {
    f.spec.type = ForceSpec::Type::computed_torque;
    path_array(ct->q, "ComputedTorque.q", steps, n, f.path_q, f.spec.path_q, f);
    path_array(ct->v, "ComputedTorque.v", steps, n, f.path_v, f.spec.path_v, f);
    path_array(ct->a, "ComputedTorque.a", steps, n, f.path_a, f.spec.path_a, f);
    f.spec.path_rows = static_cast<std::size_t>(steps);
    f.spec.kp = per_joint_gains(ct->kp, "ComputedTorque.kp", static_cast<int>(n));
    f.spec.kd = per_joint_gains(ct->kd, "ComputedTorque.kd", static_cast<int>(n));
    if (!ct->model.is_none()) {
      const PyDynamics& model = dynamics_of(ct->model, "ComputedTorque.model");
      if (typeid(*model.impl) != typeid(dyn) || model.impl->num_joints() != dyn.num_joints()) {
        throw nb::value_error(
            "ComputedTorque.model: the dynamics of an arm of the simulated one's kind, model and size");
      }
      f.spec.controller_model = model.impl.get();
    }
    return;
  }
  if (PyCallable_Check(forces.ptr())) {
    f.spec.type = ForceSpec::Type::callback;
    f.callable = nb::borrow(forces);
    f.spec.callback = [&f, n](int, double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                              Eigen::VectorXd& tau) -> bool {
      try {
        const nb::object result = f.callable(t, from_vector(q), from_vector(v));
        const InArray a = as_float64(result, "forces(t, q, v)");
        if (a.ndim() != 1 || a.shape(0) != static_cast<std::size_t>(n)) {
          f.error = "forces(t, q, v) returned shape " + shape_text(a) + ", expected (" + std::to_string(n) + ",)";
          return false;
        }
        require_finite(a, "forces(t, q, v)", "result");
        copy_row(a, 0, tau);
        return true;
      } catch (nb::python_error& e) {
        f.python_error.emplace(std::move(e));
        return false;
      } catch (const std::exception& e) {
        f.error = e.what();
        return false;
      }
    };
    return;
  }
  f.values = as_float64(forces, "forces");
  require_finite(f.values, "simulate", "forces");
  if (!batch && f.values.ndim() == 3) {
    throw nb::value_error(
        ("forces has shape " + shape_text(f.values) + " for one rollout: (n,) or (steps, n)").c_str());
  }
  broadcast_rows(f, f.values, M, steps, n, "forces");
  f.spec.type = f.spec.step_stride == 0 ? ForceSpec::Type::constant : ForceSpec::Type::schedule;
}

PyTrajectory simulate(nb::handle dynamics, nb::handle q0, nb::handle v0, nb::handle forces, double duration, double dt,
                      Integrator integrator, int record_every, int threads) {
  // One Dynamics for every rollout, or one per rollout (domain randomisation).
  std::vector<const AnyDynamics*> models;
  const PyDynamics* first = nullptr;
  PyDynamics* one = nullptr;
  if (nb::try_cast(dynamics, one) && one != nullptr) {
    first = one;
  } else if (nb::isinstance<nb::sequence>(dynamics) && !nb::isinstance<nb::str>(dynamics)) {
    const nb::sequence list = nb::borrow<nb::sequence>(dynamics);
    if (nb::len(list) == 0) throw nb::value_error("simulate: an empty list of dynamics");
    for (std::size_t r = 0; r < nb::len(list); ++r) {
      const PyDynamics& d = dynamics_of(list[r], ("simulate: dynamics[" + std::to_string(r) + "]").c_str());
      if (first == nullptr) first = &d;
      if (typeid(*d.impl) != typeid(*first->impl) || d.impl->num_joints() != first->impl->num_joints()) {
        throw nb::value_error(("simulate: dynamics[" + std::to_string(r) +
                               "] is of another kind, model or size than dynamics[0]: one batch is one arm type")
                                  .c_str());
      }
      models.push_back(d.impl.get());
    }
  } else {
    throw nb::type_error(
        ("simulate: dynamics is a modalkin.Dynamics or a sequence of them, got " + class_name(dynamics)).c_str());
  }
  const AnyDynamics& dyn = *first->impl;
  const long n = dyn.num_joints();
  if (!(dt > 0) || !std::isfinite(dt)) throw nb::value_error("simulate: dt must be finite and > 0 (s)");
  if (!(duration >= 0) || !std::isfinite(duration))
    throw nb::value_error("simulate: duration must be finite and >= 0 (s)");
  if (record_every < 1) throw nb::value_error("simulate: record_every must be >= 1");
  const double step_count = std::floor(duration / dt + 0.5);
  if (step_count > 1e9) throw nb::value_error("simulate: more than 10^9 steps (duration / dt)");
  const int steps = static_cast<int>(step_count);

  const InArray Q0 = as_float64(q0, "q0");
  const bool batch = Q0.ndim() == 2 || !models.empty();
  if (Q0.ndim() == 2) {
    require_shape(Q0, "q0", {-1, n});
  } else {
    require_shape(Q0, "q0", {n});
  }
  const std::size_t M = !models.empty() ? models.size() : Q0.ndim() == 2 ? Q0.shape(0) : 1;
  if (Q0.ndim() == 2 && Q0.shape(0) != M) {
    throw nb::value_error(
        ("q0 has " + std::to_string(Q0.shape(0)) + " rows for " + std::to_string(M) + " dynamics: one per rollout")
            .c_str());
  }
  require_finite(Q0, "simulate", "q0");
  InArray V0;
  Eigen::VectorXd zeros;
  if (v0.is_none()) {
    zeros.setZero(n);
    V0 = InArray::contiguous(zeros.data(), {static_cast<std::size_t>(n)});
  } else {
    V0 = as_float64(v0, "v0");
    if (V0.ndim() == 2) {
      require_shape(V0, "v0", {static_cast<long>(M), n});
    } else {
      require_shape(V0, "v0", {n});
    }
    require_finite(V0, "simulate", "v0");
  }
  ForceArgument force;
  force_argument(force, forces, dyn, M, steps, batch);
  Workers* workers = thread_pool(threads);

  const std::size_t frames = static_cast<std::size_t>(recorded_states(steps, record_every));
  const std::size_t un = static_cast<std::size_t>(n);
  OutArray q = batch ? new_array({M, frames, un}) : new_array({frames, un});
  OutArray v = batch ? new_array({M, frames, un}) : new_array({frames, un});
  OutArray qf = batch ? new_array({M, un}) : new_array({un});
  OutArray vf = batch ? new_array({M, un}) : new_array({un});
  std::vector<RolloutReport> reports(M);
  const RolloutOutputs out{q.data(), v.data(), qf.data(), vf.data(), reports.data()};
  const AnyDynamics* const* per_rollout = models.empty() ? nullptr : models.data();
  if (force.spec.type == ForceSpec::Type::callback) {
    dyn.rollouts(nullptr, M, per_rollout, batch_rows(Q0), batch_rows(V0), force.spec, steps, dt, integrator,
                 record_every, out);
  } else {
    nb::gil_scoped_release released;
    dyn.rollouts(workers, M, per_rollout, batch_rows(Q0), batch_rows(V0), force.spec, steps, dt, integrator,
                 record_every, out);
  }
  if (force.python_error) throw nb::python_error(*force.python_error);
  if (!force.error.empty()) throw nb::value_error(force.error.c_str());

  PyTrajectory trajectory;
  OutArray t = new_array({frames});
  for (std::size_t j = 0; j < frames; ++j) {
    t.data()[j] = static_cast<double>(std::min(static_cast<int>(j) * record_every, steps)) * dt;
  }
  trajectory.t = t.object();
  trajectory.q = q.object();
  trajectory.v = v.object();
  trajectory.q_final = qf.object();
  trajectory.v_final = vf.object();
  trajectory.batch = batch;
  if (batch) {
    nb::list status;
    OutArray failed_step = new_array({M}, DType::int32);
    for (std::size_t r = 0; r < M; ++r) {
      status.append(nb::cast(reports[r].status));
      failed_step.data_as<std::int32_t>()[r] = reports[r].failed_step;
    }
    trajectory.status = status;
    trajectory.failed_step = failed_step.object();
  } else {
    trajectory.status = nb::cast(reports[0].status);
    trajectory.failed_step = nb::int_(reports[0].failed_step);
  }
  return trajectory;
}

PyAdaptiveTrajectory simulate_adaptive(nb::handle dynamics, nb::handle q0, nb::handle v0, nb::handle forces,
                                       double duration, double relative_tolerance, double absolute_tolerance,
                                       double initial_step, double min_step, double max_step) {
  const PyDynamics& d = dynamics_of(dynamics, "simulate_adaptive: dynamics");
  const AnyDynamics& dyn = *d.impl;
  const long n = dyn.num_joints();
  AdaptiveOptions options;
  options.relative_tolerance = relative_tolerance;
  options.absolute_tolerance = absolute_tolerance;
  options.initial_step = initial_step;
  options.min_step = min_step;
  options.max_step = max_step;
  if (!options.valid()) {
    throw nb::value_error(
        "simulate_adaptive: tolerances finite and >= 0 (not both 0), initial_step finite and > 0, 0 < min_step <= "
        "max_step (s)");
  }
  if (!(duration >= 0) || !std::isfinite(duration)) {
    throw nb::value_error("simulate_adaptive: duration must be finite and >= 0 (s)");
  }
  const Eigen::VectorXd q_start = joints_of(dyn, q0, "q0", "simulate_adaptive");
  const Eigen::VectorXd v_start =
      v0.is_none() ? Eigen::VectorXd::Zero(n) : joints_of(dyn, v0, "v0", "simulate_adaptive");
  PyComputedTorque* ct = nullptr;
  if (nb::try_cast(forces, ct) && ct != nullptr) {
    throw nb::value_error("simulate_adaptive: a ComputedTorque path is given per fixed step; use simulate()");
  }
  if (!forces.is_none() && !PyCallable_Check(forces.ptr()) && !nb::isinstance<PyPD>(forces) &&
      as_float64(forces, "forces").ndim() != 1) {
    throw nb::value_error(
        "simulate_adaptive: forces is None, a constant (n,), a PD or a callable f(t, q, v) -> tau: forces per step "
        "have no steps to follow here");
  }
  ForceArgument force;
  force_argument(force, forces, dyn, 1, 1, false);
  std::vector<double> t, dt, q, v;
  const AdaptiveReport report = dyn.simulate_adaptive(q_start, v_start, duration, force.spec, options, t, dt, q, v);
  if (force.python_error) throw nb::python_error(*force.python_error);
  if (!force.error.empty()) throw nb::value_error(force.error.c_str());
  PyAdaptiveTrajectory out;
  const std::size_t frames = t.size(), un = static_cast<std::size_t>(n);
  OutArray ta = new_array({frames}), dta = new_array({frames}), qa = new_array({frames, un}),
           va = new_array({frames, un});
  std::copy(t.begin(), t.end(), ta.data());
  std::copy(dt.begin(), dt.end(), dta.data());
  std::copy(q.begin(), q.end(), qa.data());
  std::copy(v.begin(), v.end(), va.data());
  out.t = ta.object();
  out.dt = dta.object();
  out.q = qa.object();
  out.v = va.object();
  out.status = report.status;
  out.steps = report.steps_taken;
  out.rejected_steps = report.rejected_steps;
  out.shortest_step = report.steps_taken > 0 ? report.shortest_step : 0.0;
  out.longest_step = report.longest_step;
  return out;
}

std::string dynamics_repr(const PyDynamics& self) {
  const AnyDynamics& d = *self.impl;
  std::ostringstream s;
  s << "modalkin.Dynamics(kind='" << d.kind() << "', model='" << d.model() << "', sections=" << d.num_sections()
    << ", joints=" << d.num_joints() << ", nodes=" << d.num_nodes() << ", gravity=[" << self.spec.gravity[0] << ", "
    << self.spec.gravity[1] << ", " << self.spec.gravity[2] << "])";
  return s.str();
}

}  // namespace

void bind_dynamics(nb::module_& m) {
  const std::string array_like = kArrayLike, ndarray = kNDArray;
  nb::enum_<Integrator>(m, "Integrator", "The time step of step() and simulate() (docs/dynamics.md, \"Integration\").")
      .value("semi_implicit_euler", Integrator::semi_implicit_euler,
             "symplectic Euler with the stiff forces implicit to first order: stable at 1 ms (default)")
      .value("rk4", Integrator::rk4, "classical Runge-Kutta, fourth order: where the step resolves the fastest mode")
      .value("implicit_midpoint", Integrator::implicit_midpoint,
             "the implicit midpoint rule, second order: no numerical damping, a mode keeps its energy at any dt");
  nb::enum_<StepStatus>(m, "StepStatus", "How a step (or a rollout) ended.")
      .value("ok", StepStatus::ok, "the state advanced")
      .value("invalid_input", StepStatus::invalid_input, "a non-finite state or force: the state is untouched")
      .value("diverged", StepStatus::diverged, "the step gave a non-finite state: the state is untouched")
      .value("beyond_limits", StepStatus::beyond_limits,
             "the state advanced, past a joint limit by more than its tolerance")
      .value("not_converged", StepStatus::not_converged,
             "an implicit step's iteration missed its tolerance (try a smaller dt): the state is untouched");
  nb::enum_<StaticsStatus>(m, "StaticsStatus", "How equilibrium() ended.")
      .value("converged", StaticsStatus::converged, "the forces balance within the tolerance")
      .value("invalid_input", StaticsStatus::invalid_input, "non-finite inputs")
      .value("not_converged", StaticsStatus::not_converged, "the iteration limit came first: q is the best found")
      .value("beyond_limits", StaticsStatus::beyond_limits, "balanced, past a joint limit by more than its tolerance")
      .value("unstable", StaticsStatus::unstable,
             "balanced at a saddle or a maximum of the static energy: the arm would not stay there");
  nb::enum_<TensionStatus>(m, "TensionStatus", "How least_tensions() ended.")
      .value("ok", TensionStatus::ok, "tensions within max_tension")
      .value("invalid_input", TensionStatus::invalid_input, "non-finite or negative inputs")
      .value("above_max_tension", TensionStatus::above_max_tension, "the least tensions exceed max_tension");

  bind_physics(m);

  nb::class_<PyPD>(m, "PD",
                   "A joint-space PD controller for simulate(): tau = h(target, 0) + kp (target - q) - kd v, the\n"
                   "first term (the force that holds the target against gravity and elasticity) only with\n"
                   "hold_against_gravity. Runs in C++, without the GIL.")
      .def(
          "__init__",
          [](PyPD* p, nb::object target, nb::object kp, nb::object kd, bool hold) {
            new (p) PyPD{std::move(target), std::move(kp), std::move(kd), hold};
          },
          "target"_a, "kp"_a, "kd"_a, "hold_against_gravity"_a = true,
          nb::sig("def __init__(self, target: numpy.typing.ArrayLike, kp: float | numpy.typing.ArrayLike, kd: float | "
                  "numpy.typing.ArrayLike, hold_against_gravity: bool = True) -> None"),
          "target: (n,), or (M, n) one per rollout. kp, kd: per joint (a number: every joint), in the joints'\n"
          "force units per unit of q and of q_dot.")
      .def_ro("target", &PyPD::target)
      .def_ro("kp", &PyPD::kp)
      .def_ro("kd", &PyPD::kd)
      .def_ro("hold_against_gravity", &PyPD::hold_against_gravity)
      .def("__reduce__", [](const PyPD& p) {
        return nb::make_tuple(nb::type<PyPD>(), nb::make_tuple(p.target, p.kp, p.kd, p.hold_against_gravity));
      });
  nb::class_<PyComputedTorque>(
      m, "ComputedTorque",
      "A computed-torque controller for simulate(): tau = ID(q, v, a_d + kp (q_d - q) + kd (v_d\n"
      "- v)) along a path given per step, by the inverse dynamics of `model` (None: each\n"
      "rollout's own, a perfect model; else a nominal one). Runs in C++, without the GIL.")
      .def(
          "__init__",
          [](PyComputedTorque* c, nb::object q, nb::object v, nb::object a, nb::object kp, nb::object kd,
             nb::object model) {
            new (c) PyComputedTorque{std::move(q),  std::move(v),  std::move(a),
                                     std::move(kp), std::move(kd), std::move(model)};
          },
          "q"_a, "v"_a.none() = nb::none(), "a"_a.none() = nb::none(), "kp"_a = 100.0, "kd"_a = 20.0,
          "model"_a.none() = nb::none(),
          nb::sig("def __init__(self, q: numpy.typing.ArrayLike, v: numpy.typing.ArrayLike | None = None, a: "
                  "numpy.typing.ArrayLike | None = None, kp: float | numpy.typing.ArrayLike = 100.0, kd: float | "
                  "numpy.typing.ArrayLike = 20.0, model: 'Dynamics | None' = None) -> None"),
          "q, v, a: the desired joints, rates and accelerations, (steps, n), one row per step (v, a None:\n"
          "zero). kp, kd: per joint, 1/s^2 and 1/s (the error dynamics e'' + kd e' + kp e = 0).")
      .def_ro("q", &PyComputedTorque::q)
      .def_ro("v", &PyComputedTorque::v)
      .def_ro("a", &PyComputedTorque::a)
      .def_ro("kp", &PyComputedTorque::kp)
      .def_ro("kd", &PyComputedTorque::kd)
      .def_ro("model", &PyComputedTorque::model)
      .def("__reduce__", [](const PyComputedTorque& c) {
        return nb::make_tuple(nb::type<PyComputedTorque>(), nb::make_tuple(c.q, c.v, c.a, c.kp, c.kd, c.model));
      });

  nb::class_<PyTrajectory>(m, "Trajectory",
                           "simulate()'s record. t: (T,) s. q, v: (T, n), or (M, T, n) for a batch; after a rollout\n"
                           "stopped (invalid_input, diverged) its rows are NaN. q_final, v_final: (n,) or (M, n), the\n"
                           "last state (the last finite one where it stopped). status: a StepStatus, or a list of\n"
                           "M; failed_step: the step that gave it (-1: ok), an int or (M,) int32.")
      .def_ro("t", &PyTrajectory::t)
      .def_ro("q", &PyTrajectory::q)
      .def_ro("v", &PyTrajectory::v)
      .def_ro("q_final", &PyTrajectory::q_final)
      .def_ro("v_final", &PyTrajectory::v_final)
      .def_ro("status", &PyTrajectory::status)
      .def_ro("failed_step", &PyTrajectory::failed_step)
      .def_prop_ro(
          "ok",
          [](const PyTrajectory& t) {
            if (!t.batch) return nb::cast<StepStatus>(t.status) == StepStatus::ok;
            for (nb::handle s : nb::borrow<nb::list>(t.status)) {
              if (nb::cast<StepStatus>(s) != StepStatus::ok) return false;
            }
            return true;
          },
          "every rollout's status is ok")
      .def("__getstate__",
           [](const PyTrajectory& t) {
             return nb::make_tuple(t.t, t.q, t.v, t.q_final, t.v_final, t.status, t.failed_step, t.batch);
           })
      .def("__setstate__",
           [](PyTrajectory& t, const nb::tuple& s) {
             new (&t) PyTrajectory{s[0], s[1], s[2], s[3], s[4], s[5], s[6], nb::cast<bool>(s[7])};
           })
      .def("__repr__", [](const PyTrajectory& t) {
        return "modalkin.Trajectory(t: " + nb::cast<std::string>(nb::repr(t.t.attr("shape"))) +
            ", q: " + nb::cast<std::string>(nb::repr(t.q.attr("shape"))) +
            ", status=" + nb::cast<std::string>(nb::repr(t.status)) + ")";
      });

  const std::string vec = "def {0}(self, q: " + array_like;
  nb::class_<PyDynamics>(m, "Dynamics",
                         "An arm with its physical parameters: its equations of motion M(q) q_ddot + h(q, q_dot) =\n"
                         "tau, energies, statics, steps and rollouts (the C++ library's dynamics/, docs/dynamics.md).\n"
                         "tau is the generalised force conjugate to the arm's joints (the paper's extensors: the\n"
                         "actuators' forces, N); a routed arm's dynamics is its chain's (the sections' own joints).\n"
                         "Compiled for the models 'exact' and 'msf11', every kind.")
      .def("__init__", &construct_dynamics, "arm"_a, "physics"_a, "tips"_a.none() = nb::none(),
           "gravity"_a = nb::make_tuple(0.0, 0.0, -9.81), "nodes"_a = 0,
           nb::sig("def __init__(self, arm: Arm, physics: Sequence[SectionPhysics], tips: Sequence[TipBody] | None "
                   "= None, gravity: numpy.typing.ArrayLike = (0.0, 0.0, -9.81), nodes: int = 0) -> None"),
           "physics: one SectionPhysics per section. tips: one TipBody per section, or None. gravity: m/s^2\n"
           "in the world frame. nodes: Gauss-Legendre nodes per section (0: the model's exact count).\n"
           "Raises ValueError naming the section and field of an invalid parameter, or for a model without\n"
           "compiled dynamics.")
      .def_static(
          "load", [](nb::handle path) { return load_arm_file(path, true); }, "path"_a,
          nb::sig("def load(path: str | os.PathLike[str]) -> Dynamics"),
          "The dynamics an arm file describes: its arm and each section's physics (docs/arm_file.md).\n"
          "Raises ArmFileError (a ValueError) naming the file, line and field of what is wrong.")
      .def_static(
          "from_dict", [](nb::handle description) { return arm_from_dict(description, true); }, "description"_a,
          nb::sig("def from_dict(description: dict[str, typing.Any]) -> Dynamics"),
          "The dynamics of an arm file's content as a dict; errors as load().")
      .def(
          "save", [](nb::handle self, nb::handle path) { save_arm_file(self, path); }, "path"_a,
          nb::sig("def save(self, path: str | os.PathLike[str]) -> None"),
          "Writes the arm file of this arm and its physics: Dynamics.load reads back the same dynamics to\n"
          "the last bit.")
      .def(
          "to_dict", [](nb::handle self) { return arm_to_dict(self); },
          nb::sig("def to_dict(self) -> dict[str, typing.Any]"), "What save() writes, as a dict.")
      .def("mass_matrix", &mass_matrix, "q"_a,
           nb::sig(("def mass_matrix(self, q: " + array_like + ") -> " + ndarray).c_str()),
           "M(q), (n, n), symmetric positive definite.")
      .def("coriolis_matrix", &coriolis_matrix, "q"_a, "v"_a,
           nb::sig(("def coriolis_matrix(self, q: " + array_like + ", v: " + array_like + ") -> " + ndarray).c_str()),
           "C(q, v), (n, n): C v is h's velocity part, and M_dot - 2 C is skew.")
      .def("bias_forces", &bias_forces, "q"_a, "v"_a,
           nb::sig(("def bias_forces(self, q: " + array_like + ", v: " + array_like + ") -> " + ndarray).c_str()),
           "h(q, v), (n,): Coriolis, centrifugal, gravity, elastic and damping forces.")
      .def("inverse_dynamics", &inverse_dynamics, "q"_a, "v"_a, "a"_a,
           nb::sig(("def inverse_dynamics(self, q: " + array_like + ", v: " + array_like + ", a: " + array_like +
                    ") -> " + ndarray)
                       .c_str()),
           "tau = M(q) a + h(q, v), (n,).")
      .def("forward_dynamics", &forward_dynamics, "q"_a, "v"_a, "tau"_a,
           nb::sig(("def forward_dynamics(self, q: " + array_like + ", v: " + array_like + ", tau: " + array_like +
                    ") -> " + ndarray)
                       .c_str()),
           "q_ddot = M(q)^-1 (tau - h(q, v)), (n,).")
      .def("energies", &energies, "q"_a, "v"_a.none() = nb::none(),
           nb::sig(
               ("def energies(self, q: " + array_like + ", v: " + array_like + " | None = None) -> Energies").c_str()),
           "The kinetic, gravitational and elastic energies at (q, v) (v None: at rest), J.")
      .def("holding_forces", &holding_forces, "q"_a,
           nb::sig(("def holding_forces(self, q: " + array_like + ") -> " + ndarray).c_str()),
           "Inverse statics: the generalised force that holds q against gravity and elasticity, h(q, 0).")
      .def("equilibrium", &equilibrium, "tau"_a.none() = nb::none(), "q0"_a.none() = nb::none(), nb::kw_only(),
           "max_iterations"_a = 100, "tolerance"_a = 1e-11,
           nb::sig(("def equilibrium(self, tau: " + array_like + " | None = None, q0: " + array_like +
                    " | None = None, *, max_iterations: int = 100, tolerance: float = 1e-11) -> tuple[" + ndarray +
                    ", StaticsStatus, int, float]")
                       .c_str()),
           "Forward statics: from q0 (None: the feasible joints nearest 0), the q where h(q, 0) = tau (None:\n"
           "0), by Newton on the energy. Returns (q, status, iterations, residual): residual the largest\n"
           "force imbalance at q, in the joints' force units; status unstable where q is a saddle.")
      .def("static_stability", &static_stability, "q"_a,
           nb::sig(("def static_stability(self, q: " + array_like + ") -> tuple[float, bool]").c_str()),
           "Whether q, held by constant forces (holding_forces, or tendon tensions), is stable: (smallest\n"
           "eigenvalue of the static energy's Hessian at q, stable), a saddle where it is negative.")
      .def("step", &step, "q"_a, "v"_a, "tau"_a.none() = nb::none(), "dt"_a = 1e-3,
           "integrator"_a = Integrator::semi_implicit_euler,
           nb::sig(("def step(self, q: " + array_like + ", v: " + array_like + ", tau: " + array_like +
                    " | None = None, dt: float = 0.001, integrator: Integrator = "
                    "modalkin._modalkin.Integrator.semi_implicit_euler) -> tuple[" +
                    ndarray + ", " + ndarray + ", StepStatus]")
                       .c_str()),
           "One step of dt s under tau (held over it): (q, v, status), the state unchanged unless status is\n"
           "ok or beyond_limits.")
      .def("least_tensions", &least_tensions, "tau"_a, "pretension"_a = 0.0,
           "max_tension"_a = std::numeric_limits<double>::infinity(),
           nb::sig(("def least_tensions(self, tau: " + array_like +
                    ", pretension: float = 0.0, max_tension: float = float('inf')) -> tuple[" + ndarray +
                    ", TensionStatus]")
                       .c_str()),
           "Tendon pairs: the least tendon tensions >= 0 (N, four per section at 0, 90, 180, 270 degrees,\n"
           "routed through the proximal sections) whose joint forces are tau, plus a pretension; status\n"
           "above_max_tension when one exceeds max_tension. ValueError for other kinds.")
      .def(
          "simulate",
          [](nb::handle self, nb::handle q0, nb::handle v0, nb::handle forces, double duration, double dt,
             Integrator integrator, int record_every,
             int threads) { return simulate(self, q0, v0, forces, duration, dt, integrator, record_every, threads); },
          "q0"_a, "v0"_a.none() = nb::none(), "forces"_a.none() = nb::none(), nb::kw_only(), "duration"_a = 1.0,
          "dt"_a = 1e-3, "integrator"_a = Integrator::semi_implicit_euler, "record_every"_a = 1, "threads"_a = 1,
          nb::sig(("def simulate(self, q0: " + array_like + ", v0: " + array_like +
                   " | None = None, forces: object = None, *, duration: float = 1.0, dt: float = 0.001, integrator: "
                   "Integrator = modalkin._modalkin.Integrator.semi_implicit_euler, record_every: int = 1, threads: "
                   "int = 1) -> Trajectory")
                      .c_str()),
          "simulate(self, ...): see modalkin.simulate.")
      .def(
          "simulate_adaptive",
          [](nb::handle self, nb::handle q0, nb::handle v0, nb::handle forces, double duration, double rtol,
             double atol, double initial_step, double min_step, double max_step) {
            return simulate_adaptive(self, q0, v0, forces, duration, rtol, atol, initial_step, min_step, max_step);
          },
          "q0"_a, "v0"_a.none() = nb::none(), "forces"_a.none() = nb::none(), nb::kw_only(), "duration"_a = 1.0,
          "relative_tolerance"_a = 1e-6, "absolute_tolerance"_a = 1e-9, "initial_step"_a = 1e-4, "min_step"_a = 1e-12,
          "max_step"_a = std::numeric_limits<double>::infinity(),
          nb::sig(("def simulate_adaptive(self, q0: " + array_like + ", v0: " + array_like +
                   " | None = None, forces: object = None, *, duration: float = 1.0, relative_tolerance: float = "
                   "1e-06, absolute_tolerance: float = 1e-09, initial_step: float = 0.0001, min_step: float = "
                   "1e-12, max_step: float = float('inf')) -> AdaptiveTrajectory")
                      .c_str()),
          "simulate_adaptive(self, ...): see modalkin.simulate_adaptive.")
      .def_prop_ro("arm", &dynamics_arm,
                   "The modalkin.Arm whose joints are this dynamics' q: the arm given, or for a routed arm its\n"
                   "chain (the sections' own pulls, routed=False), so that dyn.arm.pose(q) is the pose of the\n"
                   "state q. The routed arm itself, in motor space, is routed_arm.")
      .def_prop_ro(
          "routed_arm", [](const PyDynamics& d) { return nb::cast<const PyArm&>(d.arm).routed ? d.arm : nb::none(); },
          "The routed arm given (motor pulls for joints), or None: its section_joints(motors) is the\n"
          "dynamics' q, its motor_joints(q) the motors of a state q.")
      .def(
          "tip_pose", [](PyDynamics& d, nb::handle q) { return dynamics_arm(d).attr("tip_pose")(q); }, "q"_a,
          nb::sig(("def tip_pose(self, q: " + array_like + ") -> " + ndarray).c_str()),
          "The tip's pose (4, 4) at the dynamics' joints q (for a routed arm the sections' own pulls):\n"
          "self.arm.tip_pose(q).")
      .def(
          "backbone",
          [](PyDynamics& d, nb::handle q, nb::handle count) { return dynamics_arm(d).attr("backbone")(q, count); },
          "q"_a, "count"_a = 32,
          nb::sig(("def backbone(self, q: " + array_like + ", count: int = 32) -> " + ndarray).c_str()),
          "Frames at count points evenly spaced in xi over [0, N], (count, 4, 4), at the dynamics' joints q:\n"
          "self.arm.backbone(q, count).")
      .def("joint_forces", &joint_forces, "tensions"_a,
           nb::sig(("def joint_forces(self, tensions: " + array_like + ") -> " + ndarray).c_str()),
           "Tendon pairs: the generalised force tau (n,) that tendon tensions (4N,) >= 0 give, tau = W^T t\n"
           "(t in least_tensions' order; the C++ TendonDrive::try_joint_forces). ValueError for other\n"
           "kinds and for negative or non-finite tensions.")
      .def("tensions", &tendon_tensions, "motors"_a, "q"_a, "stiffness"_a,
           nb::sig(
               ("def tensions(self, motors: " + array_like + ", q: " + array_like + ", stiffness: float) -> " + ndarray)
                   .c_str()),
           "Tendon pairs: the tensions (4N,) of elastic tendons of stiffness N/m, each pulled in by its\n"
           "motor by motors (4N,) m, at joints q: k max(0, motor - pull(q)), a slack tendon carrying none\n"
           "(the C++ TendonDrive::try_tensions). ValueError for other kinds.")
      .def_prop_ro(
          "physics",
          [](const PyDynamics& d) {
            nb::list out;
            for (const PhysicsSpec& p : d.spec.physics) out.append(nb::cast(p));
            return out;
          },
          "The sections' physics (copies).")
      .def_prop_ro(
          "tips",
          [](const PyDynamics& d) -> nb::object {
            if (!d.tips_given) return nb::none();
            nb::list out;
            for (const TipBody<double>& b : d.spec.tips) out.append(nb::cast(b));
            return out;
          },
          "The tip bodies (copies), or None.")
      .def_prop_ro(
          "gravity", [](const PyDynamics& d) { return from_vector(d.spec.gravity); }, "m/s^2, (3,)")
      .def_prop_ro(
          "kind", [](const PyDynamics& d) { return std::string(d.impl->kind()); }, "The arm's section kind.")
      .def_prop_ro(
          "model", [](const PyDynamics& d) { return d.impl->model(); }, "The section model's name.")
      .def_prop_ro(
          "num_sections", [](const PyDynamics& d) { return d.impl->num_sections(); }, "N.")
      .def_prop_ro(
          "num_joints", [](const PyDynamics& d) { return d.impl->num_joints(); }, "n: the state's q and q_dot.")
      .def_prop_ro(
          "num_nodes", [](const PyDynamics& d) { return d.impl->num_nodes(); }, "Quadrature nodes per section.")
      .def_prop_ro(
          "lower_limits", [](const PyDynamics& d) { return from_vector(d.impl->lower_limits()); },
          "The joints' lower limits, (n,) (the limit penalty's).")
      .def_prop_ro(
          "upper_limits", [](const PyDynamics& d) { return from_vector(d.impl->upper_limits()); },
          "The joints' upper limits, (n,).")
      .def_prop_ro(
          "rest_arc_lengths", [](const PyDynamics& d) { return from_vector(d.impl->rest_arc_lengths()); },
          "Each section's rest arc length s0 as resolved, m.")
      .def("__reduce__",
           [](const PyDynamics& d) {
             nb::list physics, tips;
             for (const PhysicsSpec& p : d.spec.physics) physics.append(nb::cast(p));
             for (const TipBody<double>& b : d.spec.tips) tips.append(nb::cast(b));
             return nb::make_tuple(nb::type<PyDynamics>(),
                                   nb::make_tuple(d.arm, physics, d.tips_given ? nb::object(tips) : nb::none(),
                                                  from_vector(d.spec.gravity), d.spec.nodes));
           })
      .def("__repr__", &dynamics_repr);

  beyond_limits_warning = PyErr_NewExceptionWithDoc(
      "modalkin._modalkin.BeyondLimitsWarning",
      "A pose outside the arm's joint limits went in where the answer is the model's extrapolation past\n"
      "them (holding_forces). A UserWarning: warnings.simplefilter('error', BeyondLimitsWarning) raises it.",
      PyExc_UserWarning, nullptr);
  if (beyond_limits_warning == nullptr) throw nb::python_error();
  m.attr("BeyondLimitsWarning") = nb::handle(beyond_limits_warning);

  m.def("simulate", &simulate, "dynamics"_a, "q0"_a, "v0"_a.none() = nb::none(), "forces"_a.none() = nb::none(),
        nb::kw_only(), "duration"_a = 1.0, "dt"_a = 1e-3, "integrator"_a = Integrator::semi_implicit_euler,
        "record_every"_a = 1, "threads"_a = 1,
        nb::sig(("def simulate(dynamics: Dynamics | Sequence[Dynamics], q0: " + array_like + ", v0: " + array_like +
                 " | None = None, forces: object = None, *, duration: float = 1.0, dt: float = 0.001, integrator: "
                 "Integrator = modalkin._modalkin.Integrator.semi_implicit_euler, record_every: int = 1, threads: "
                 "int = 1) -> Trajectory")
                    .c_str()),
        "Rollouts of fixed steps of dt s over duration s (the C++ library's try_rollout), recording every\n"
        "record_every-th state (the first and the last always).\n"
        "q0: (n,) for one rollout, (M, n) for M at once on `threads` threads (0: one per hardware thread)\n"
        "without the GIL: each rollout is computed alone, so the result is bit-identical whatever the\n"
        "thread count. v0: (n,) or (M, n), None: at rest. dynamics: one Dynamics, or M of one arm type\n"
        "(domain randomisation: each rollout its own parameters).\n"
        "forces: None (zero); an array (n,) constant, (steps, n) per step, or (M, steps or 1, n) per rollout;\n"
        "a PD or ComputedTorque controller (C++, without the GIL); or a Python callable f(t, q, v) -> tau\n"
        "(n,), called per step with the GIL: the slow path, which runs a batch's rollouts one after another.\n"
        "A rollout that diverges stops with its status; the others are unaffected. Raises ValueError for\n"
        "non-finite or misshapen inputs and for a callable's wrong result, and re-raises its exception.");

  nb::class_<PyAdaptiveTrajectory>(
      m, "AdaptiveTrajectory",
      "simulate_adaptive()'s record, every accepted step. t: (T,) s, dt: (T,) the step that\n"
      "ended at t (0 for the start): the step-size history. q, v: (T, n). status: a\n"
      "StepStatus (not_converged: the tolerance needed a step under min_step); steps and\n"
      "rejected_steps: the accepted and refused attempts; shortest_step, longest_step (s).")
      .def_ro("t", &PyAdaptiveTrajectory::t)
      .def_ro("dt", &PyAdaptiveTrajectory::dt)
      .def_ro("q", &PyAdaptiveTrajectory::q)
      .def_ro("v", &PyAdaptiveTrajectory::v)
      .def_ro("status", &PyAdaptiveTrajectory::status)
      .def_ro("steps", &PyAdaptiveTrajectory::steps)
      .def_ro("rejected_steps", &PyAdaptiveTrajectory::rejected_steps)
      .def_ro("shortest_step", &PyAdaptiveTrajectory::shortest_step)
      .def_ro("longest_step", &PyAdaptiveTrajectory::longest_step)
      .def_prop_ro(
          "ok", [](const PyAdaptiveTrajectory& t) { return t.status == StepStatus::ok; }, "status == ok.")
      .def("__repr__", [](const PyAdaptiveTrajectory& t) {
        std::ostringstream s;
        s << "modalkin.AdaptiveTrajectory(status=" << to_string(t.status) << ", steps=" << t.steps
          << ", rejected_steps=" << t.rejected_steps << ")";
        return s.str();
      });

  const AdaptiveOptions ao;
  m.def("simulate_adaptive", &simulate_adaptive, "dynamics"_a, "q0"_a, "v0"_a.none() = nb::none(),
        "forces"_a.none() = nb::none(), nb::kw_only(), "duration"_a = 1.0,
        "relative_tolerance"_a = ao.relative_tolerance, "absolute_tolerance"_a = ao.absolute_tolerance,
        "initial_step"_a = ao.initial_step, "min_step"_a = ao.min_step, "max_step"_a = ao.max_step,
        nb::sig(("def simulate_adaptive(dynamics: Dynamics, q0: " + array_like + ", v0: " + array_like +
                 " | None = None, forces: object = None, *, duration: float = 1.0, relative_tolerance: float = "
                 "1e-06, absolute_tolerance: float = 1e-09, initial_step: float = 0.0001, min_step: float = 1e-12, "
                 "max_step: float = float('inf')) -> AdaptiveTrajectory")
                    .c_str()),
        "Error-controlled time stepping for studies (the C++ library's try_adaptive_rollout, the\n"
        "Dormand-Prince 5(4) pair, docs/dynamics.md \"Adaptive stepping\"): each step as long as its error\n"
        "estimate allows, |e_i| <= absolute_tolerance + relative_tolerance |y_i| in every component of q\n"
        "and v; every accepted step recorded with its length. q0, v0: (n,) (v0 None: at rest). forces:\n"
        "None (zero), a constant (n,), a PD, or a callable f(t, q, v) -> tau evaluated at every stage.\n"
        "For real-time loops and batches, fixed steps: simulate(). Raises ValueError for bad input.");

  m.def(
      "prototype_dynamics",
      [](nb::object arm) {
        PyArm* a = nullptr;
        if (!nb::try_cast(arm, a) || a == nullptr) throw nb::type_error("prototype_dynamics: a modalkin.Arm");
        if (std::string(a->impl->kind()) != "extensors") {
          throw nb::value_error("prototype_dynamics: an arm of the paper's extensor sections (kind 'extensors')");
        }
        const auto& sections = std::get<std::vector<SectionParameters<double>>>(a->sections);
        nb::list physics;
        for (const SectionParameters<double>& s : sections) physics.append(nb::cast(prototype_physics(s.radius)));
        return nb::type<PyDynamics>()(arm, physics);
      },
      "arm"_a, nb::sig("def prototype_dynamics(arm: Arm) -> Dynamics"),
      "The prototype's physics (prototype_section_physics, each section's radius) on an extensor arm, gravity\n"
      "along -z: the C++ paper::prototype_dynamics.");
}

}  // namespace modalkin::python
