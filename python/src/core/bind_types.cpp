// The enums and the section parameters of every kind. Parameters are checked where the arm is built
// (Arm(...) raises ValueError naming the section and field), as in C++.
#include <sstream>
#include <string>

#include <nanobind/stl/string.h>

#include "core/arrays.hpp"
#include "bindings.hpp"

namespace modalkin::python {

using namespace nb::literals;

namespace {

// Fields as Python prints keyword arguments: repr(x) of a float (17 significant digits when needed).
std::string number(double x) { return nb::cast<std::string>(nb::repr(nb::float_(x))); }

template <class Class>
void equality(Class& c) {
  using T = typename Class::Type;
  c.def("__eq__", [](const T& a, const T& b) { return a == b; }).def("__eq__", [](const T&, nb::handle) {
    return false;
  });
}

}  // namespace

}  // namespace modalkin::python

// Field-wise equality for the parameter classes (Python's ==; NaN fields compare unequal, as NaN does).
namespace modalkin {
inline bool operator==(const SectionParameters<double>& a, const SectionParameters<double>& b) {
  return a.rest_length == b.rest_length && a.radius == b.radius && a.l_min == b.l_min && a.l_max == b.l_max;
}
inline bool operator==(const ExtensibleBendingParameters<double>& a, const ExtensibleBendingParameters<double>& b) {
  return a.max_bend == b.max_bend && a.min_length == b.min_length && a.max_length == b.max_length;
}
inline bool operator==(const InextensibleBendingParameters<double>& a, const InextensibleBendingParameters<double>& b) {
  return a.length == b.length && a.max_bend == b.max_bend;
}
inline bool operator==(const TendonPairsParameters<double>& a, const TendonPairsParameters<double>& b) {
  return a.length == b.length && a.radius == b.radius && a.max_pull == b.max_pull;
}
inline bool operator==(const SegmentedSectionParameters<double>& a, const SegmentedSectionParameters<double>& b) {
  return a.rest_length == b.rest_length && a.radius == b.radius && a.l_min == b.l_min && a.l_max == b.l_max &&
      a.segments == b.segments;
}
}  // namespace modalkin

namespace modalkin::python {

void bind_types(nb::module_& m) {
  nb::enum_<Status>(m, "Status", "Status of a kinematics call (the C++ hot path's).")
      .value("ok", Status::ok, "outputs written")
      .value("invalid_input", Status::invalid_input, "non-finite q or xi, xi outside [0, N], or a wrong size");
  nb::enum_<SolveStatus>(m, "SolveStatus", "How a solve ended; the result holds the best point found in every case.")
      .value("converged", SolveStatus::converged, "residuals within tolerance")
      .value("iteration_limit", SolveStatus::iteration_limit,
             "position IK: an attempt's max_iterations spent while it still descended")
      .value("time_limit", SolveStatus::time_limit, "max_time spent before convergence")
      .value("unreachable", SolveStatus::unreachable,
             "shown: the target lies beyond the arm's reach or bend (`detail` says which)")
      .value("invalid_input", SolveStatus::invalid_input, "a non-finite or wrongly sized input; `detail` says which")
      .value("search_exhausted", SolveStatus::search_exhausted,
             "every start ended above tolerance and the target is not shown unreachable (`detail` says how)");
  nb::enum_<JointFrame>(m, "JointFrame", "At an integer xi = k: section k's tip before or after its joint offset.")
      .value("after_offset", JointFrame::after_offset, "section k's tip times T_k^J (the mount of section k + 1)")
      .value("before_offset", JointFrame::before_offset, "section k's tip itself");
  nb::enum_<PositionMethod>(m, "PositionMethod", "solve_position's update rule.")
      .value("damped_least_squares", PositionMethod::damped_least_squares,
             "Levenberg-Marquardt with an active set at the limits (default)")
      .value("pseudo_inverse", PositionMethod::pseudo_inverse, "the paper's dq = gain J^T (J J^T)^-1 e, projected");
  nb::enum_<PoseAlgorithm>(m, "PoseAlgorithm", "The NLopt algorithm of the pose solvers.")
      .value("lbfgs", PoseAlgorithm::lbfgs, "limited-memory BFGS with bounds (default)")
      .value("slsqp", PoseAlgorithm::slsqp, "sequential quadratic programming")
      .value("mma", PoseAlgorithm::mma, "method of moving asymptotes");

  using Extensor = SectionParameters<double>;
  auto extensor =
      nb::class_<Extensor>(m, "SectionParameters",
                           "The paper's section (kind 'extensors'): three extending actuators at 120 degrees.")
          .def(nb::init<>())
          .def(
              "__init__",
              [](Extensor* p, double rest_length, double radius, double l_min, double l_max) {
                new (p) Extensor{rest_length, radius, l_min, l_max};
              },
              "rest_length"_a, "radius"_a, "l_min"_a, "l_max"_a)
          .def_rw("rest_length", &Extensor::rest_length, "L0, m: length unactuated, > 0")
          .def_rw("radius", &Extensor::radius, "r, m: the actuators' distance from the axis, > 0")
          .def_rw("l_min", &Extensor::l_min, "m: lower limit of every actuator's length change")
          .def_rw("l_max", &Extensor::l_max, "m: upper limit, l_min <= l_max")
          .def("__repr__", [](const Extensor& p) {
            return "SectionParameters(rest_length=" + number(p.rest_length) + ", radius=" + number(p.radius) +
                ", l_min=" + number(p.l_min) + ", l_max=" + number(p.l_max) + ")";
          });
  extensor.def("__reduce__", [](const Extensor& p) {
    return nb::make_tuple(nb::type<Extensor>(), nb::make_tuple(p.rest_length, p.radius, p.l_min, p.l_max));
  });
  equality(extensor);

  using Extensible = ExtensibleBendingParameters<double>;
  auto extensible =
      nb::class_<Extensible>(m, "ExtensibleBendingParameters",
                             "A configuration-space section (kind 'extensible_bending'): q = (bx, by, s),\n"
                             "the bending vector (rad) and the arc length (m); |b| <= max_bend.")
          .def(nb::init<>())
          .def(
              "__init__",
              [](Extensible* p, double max_bend, double min_length, double max_length) {
                new (p) Extensible{max_bend, min_length, max_length};
              },
              "max_bend"_a, "min_length"_a, "max_length"_a)
          .def_rw("max_bend", &Extensible::max_bend, "rad: largest |b|, > 0")
          .def_rw("min_length", &Extensible::min_length, "m: shortest arc length, > 0")
          .def_rw("max_length", &Extensible::max_length, "m: longest, >= min_length")
          .def("__repr__", [](const Extensible& p) {
            return "ExtensibleBendingParameters(max_bend=" + number(p.max_bend) +
                ", min_length=" + number(p.min_length) + ", max_length=" + number(p.max_length) + ")";
          });
  extensible.def("__reduce__", [](const Extensible& p) {
    return nb::make_tuple(nb::type<Extensible>(), nb::make_tuple(p.max_bend, p.min_length, p.max_length));
  });
  equality(extensible);

  using Inextensible = InextensibleBendingParameters<double>;
  auto inextensible =
      nb::class_<Inextensible>(m, "InextensibleBendingParameters",
                               "A configuration-space section of fixed length (kind 'inextensible_bending'):\n"
                               "q = (bx, by), rad; |b| <= max_bend.")
          .def(nb::init<>())
          .def(
              "__init__",
              [](Inextensible* p, double length, double max_bend) {
                new (p) Inextensible{length, max_bend};
              },
              "length"_a, "max_bend"_a)
          .def_rw("length", &Inextensible::length, "m: arc length, > 0")
          .def_rw("max_bend", &Inextensible::max_bend, "rad: largest |b|, > 0")
          .def("__repr__", [](const Inextensible& p) {
            return "InextensibleBendingParameters(length=" + number(p.length) + ", max_bend=" + number(p.max_bend) +
                ")";
          });
  inextensible.def("__reduce__", [](const Inextensible& p) {
    return nb::make_tuple(nb::type<Inextensible>(), nb::make_tuple(p.length, p.max_bend));
  });
  equality(inextensible);

  using Tendons = TendonPairsParameters<double>;
  auto tendons =
      nb::class_<Tendons>(m, "TendonPairsParameters",
                          "Four tendons at 90 degrees in two antagonistic pairs (kind 'tendon_pairs'):\n"
                          "q = (d1, d2), m, the pulls of the pairs at 0 and 90 degrees (positive: the tendon\n"
                          "at 0 or 90 degrees shortened, bending the section towards it; negative: its\n"
                          "antagonist's pull); inextensible. ActuatorLayout's displacements are length\n"
                          "changes, -d1 for the 0-degree tendon.")
          .def(nb::init<>())
          .def(
              "__init__",
              [](Tendons* p, double length, double radius, double max_pull) {
                new (p) Tendons{length, radius, max_pull};
              },
              "length"_a, "radius"_a, "max_pull"_a)
          .def_rw("length", &Tendons::length, "m: backbone arc length, > 0")
          .def_rw("radius", &Tendons::radius, "m: the tendons' distance from the axis, > 0")
          .def_rw("max_pull", &Tendons::max_pull, "m: largest |d| of each pair, > 0")
          .def("__repr__", [](const Tendons& p) {
            return "TendonPairsParameters(length=" + number(p.length) + ", radius=" + number(p.radius) +
                ", max_pull=" + number(p.max_pull) + ")";
          });
  tendons.def("__reduce__", [](const Tendons& p) {
    return nb::make_tuple(nb::type<Tendons>(), nb::make_tuple(p.length, p.radius, p.max_pull));
  });
  equality(tendons);

  using Segmented = SegmentedSectionParameters<double>;
  auto segmented =
      nb::class_<Segmented>(m, "SegmentedSectionParameters",
                            "The paper's segmented section (eq. A.12-A.13, kind 'segmented_extensors'): the\n"
                            "extensor section built of `segments` rigid links.")
          .def(nb::init<>())
          .def(
              "__init__",
              [](Segmented* p, double rest_length, double radius, double l_min, double l_max, int segments) {
                new (p) Segmented{rest_length, radius, l_min, l_max, segments};
              },
              "rest_length"_a, "radius"_a, "l_min"_a, "l_max"_a, "segments"_a)
          .def_rw("rest_length", &Segmented::rest_length, "L0, m: total link length unactuated")
          .def_rw("radius", &Segmented::radius, "r, m: the actuators' distance from the axis")
          .def_rw("l_min", &Segmented::l_min, "m: lower limit of every length change")
          .def_rw("l_max", &Segmented::l_max, "m: upper limit")
          .def_rw("segments", &Segmented::segments, "n >= 1 rigid links")
          .def("__repr__", [](const Segmented& p) {
            return "SegmentedSectionParameters(rest_length=" + number(p.rest_length) + ", radius=" + number(p.radius) +
                ", l_min=" + number(p.l_min) + ", l_max=" + number(p.l_max) +
                ", segments=" + std::to_string(p.segments) + ")";
          });
  segmented.def("__reduce__", [](const Segmented& p) {
    return nb::make_tuple(nb::type<Segmented>(), nb::make_tuple(p.rest_length, p.radius, p.l_min, p.l_max, p.segments));
  });
  equality(segmented);
}

}  // namespace modalkin::python
