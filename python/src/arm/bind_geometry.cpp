// Configuration-space conversions (bending vector <-> kappa, phi, ell; a measured section transform
// -> its configuration), the paper's ZXZ Euler angles and actuator layouts, as in C++.
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>

#include "core/arrays.hpp"
#include "bindings.hpp"
#include "modalkin/shape/actuator_layout.hpp"
#include "modalkin/shape/conversions.hpp"
#include "modalkin/shape/euler_zxz.hpp"

namespace modalkin::python {

using namespace nb::literals;

namespace {

const std::string kArrayLike = "numpy.typing.ArrayLike", kNDArray = "numpy.typing.NDArray[numpy.float64]";

Eigen::Vector2d bending_argument(nb::handle b) {
  const InArray a = as_float64(b, "b");
  require_shape(a, "b", {2});
  return {a.data()[0], a.data()[a.stride(0)]};
}

nb::object from_vector2(const Eigen::Vector2d& b) { return from_vector(Eigen::VectorXd(b)); }

Eigen::VectorXd vector_argument(nb::handle v, const char* name) {
  const InArray a = as_float64(v, name);
  require_shape(a, name, {-1});
  return to_vector(a);
}

std::string number(double x) { return nb::cast<std::string>(nb::repr(nb::float_(x))); }

}  // namespace

void bind_geometry(nb::module_& m) {
  m.def(
      "bending_vector",
      [](double theta, double phi) {
        return from_vector2(bending_vector(BendCoordinates<double>{theta, phi, 0.0}));
      },
      "theta"_a, "phi"_a, nb::sig(("def bending_vector(theta: float, phi: float) -> " + kNDArray).c_str()),
      "b = theta (cos phi, sin phi), (2,) rad: the bending vector of bending angle theta (rad) in the plane\n"
      "at angle phi (rad, from +x towards +y).");
  m.def(
      "bending_vector_from_curvature",
      [](double kappa, double phi, double ell) {
        return from_vector2(bending_vector(CurvatureCoordinates<double>{kappa, phi, ell}));
      },
      "kappa"_a, "phi"_a, "ell"_a,
      nb::sig(("def bending_vector_from_curvature(kappa: float, phi: float, ell: float) -> " + kNDArray).c_str()),
      "b = kappa ell (cos phi, sin phi), (2,) rad, from Webster and Jones' curvature kappa (1/m), plane\n"
      "angle phi (rad) and arc length ell (m).");
  m.def(
      "bend_coordinates",
      [](nb::handle b, double ell) {
        const BendCoordinates<double> c = bend_coordinates(bending_argument(b), ell);
        return std::make_tuple(c.theta, c.phi, c.ell);
      },
      "b"_a, "ell"_a,
      nb::sig(("def bend_coordinates(b: " + kArrayLike + ", ell: float) -> tuple[float, float, float]").c_str()),
      "(theta, phi, ell) of the bending vector b (2,): theta = |b| >= 0 rad, phi in (-pi, pi] rad (0 at the\n"
      "straight pose, where every phi is the same shape), ell (m) passed through.");
  m.def(
      "curvature_coordinates",
      [](nb::handle b, double ell) {
        if (!(ell > 0))
          throw nb::value_error(
              ("curvature_coordinates: ell = " + number(ell) + ": expected > 0 (kappa = |b| / ell)").c_str());
        const CurvatureCoordinates<double> c = curvature_coordinates(bending_argument(b), ell);
        return std::make_tuple(c.kappa, c.phi, c.ell);
      },
      "b"_a, "ell"_a,
      nb::sig(("def curvature_coordinates(b: " + kArrayLike + ", ell: float) -> tuple[float, float, float]").c_str()),
      "(kappa, phi, ell) of the bending vector b (2,) on arc length ell > 0 m: kappa = |b| / ell >= 0 (1/m).");

  using Fit = SectionFit<double>;
  nb::class_<Fit>(m, "SectionFit", "The constant-curvature configuration nearest a section transform.")
      .def_prop_ro(
          "b", [](const Fit& f) { return from_vector2(f.b); }, nb::sig(("def b(self) -> " + kNDArray).c_str()),
          "(2,) rad: the bending vector")
      .def_ro("s", &Fit::s, "m: the arc length")
      .def_ro("position_residual", &Fit::position_residual, "m: how far the fitted section's tip is from T's")
      .def_ro("rotation_residual", &Fit::rotation_residual, "rad: the angle between their rotations")
      .def("__repr__", [](const Fit& f) {
        return "SectionFit(b=[" + number(f.b[0]) + ", " + number(f.b[1]) + "], s=" + number(f.s) +
            ", position_residual=" + number(f.position_residual) +
            ", rotation_residual=" + number(f.rotation_residual) + ")";
      });
  m.def(
      "section_configuration",
      [](nb::handle T) {
        const InArray a = as_float64(T, "T");
        require_shape(a, "T", {4, 4});
        return section_configuration(to_transform(a));
      },
      "T"_a, nb::sig(("def section_configuration(T: " + kArrayLike + ") -> SectionFit").c_str()),
      "The configuration (b, s) of the constant-curvature section whose base-to-tip transform (4, 4) is T\n"
      "(a tracker at a section's tip, say), for bends below 180 degrees, with the residuals of the fit.");

  m.def(
      "rotation_from_zxz",
      [](nb::handle angles) {
        const InArray a = as_float64(angles, "angles");
        require_shape(a, "angles", {3});
        return from_matrix(rotation_from_zxz(to_vector3(a)));
      },
      "angles"_a, nb::sig(("def rotation_from_zxz(angles: " + kArrayLike + ") -> " + kNDArray).c_str()),
      "R = Rz(alpha) Rx(beta) Rz(gamma), (3, 3), from the paper's ZXZ Euler angles (alpha, beta, gamma),\n"
      "rad (eq. 14).");
  m.def(
      "zxz_from_rotation",
      [](nb::handle R) {
        const InArray a = as_float64(R, "R");
        require_shape(a, "R", {3, 3});
        const Eigen::Matrix3d M = to_matrix3(a);
        if (!is_rotation(M)) {
          throw nb::value_error(
              "R is not a rotation: expected finite, det R > 0 and max |R^T R - I| < 0.1 (what the solvers accept)");
        }
        return from_vector(Eigen::VectorXd(zxz_from_rotation(M)));
      },
      "R"_a, nb::sig(("def zxz_from_rotation(R: " + kArrayLike + ") -> " + kNDArray).c_str()),
      "(alpha, beta, gamma), rad, with beta in [0, pi], of the rotation R (3, 3). At beta = 0 or pi (the\n"
      "straight arm) only alpha + gamma is defined: alpha = 0 and gamma carries the rotation. Raises\n"
      "ValueError for a matrix that is not a rotation.");

  using Layout = ActuatorLayout<double>;
  using LayoutFit = Layout::Fit;
  nb::class_<LayoutFit>(m, "ActuatorFit", "A section configuration fitted to actuator displacements.")
      .def_prop_ro(
          "b", [](const LayoutFit& f) { return from_vector2(f.b); }, nb::sig(("def b(self) -> " + kNDArray).c_str()),
          "(2,) rad: the bending vector")
      .def_ro("extension", &LayoutFit::extension, "m: s - L (0 when fitted inextensible)")
      .def_ro("residual", &LayoutFit::residual, "m: max over actuators of |d - d(fit)|, 0 for a realisable d")
      .def("__repr__", [](const LayoutFit& f) {
        return "ActuatorFit(b=[" + number(f.b[0]) + ", " + number(f.b[1]) + "], extension=" + number(f.extension) +
            ", residual=" + number(f.residual) + ")";
      });
  nb::class_<Layout>(m, "ActuatorLayout",
                     "Where a section's actuators (tendons or extensors) sit: actuator m parallel to the backbone at\n"
                     "angle a_m (rad, from +x towards +y) and radius r_m (m). Its displacement for bending b and arc\n"
                     "length s is d_m = (s - L) - r_m (bx cos a_m + by sin a_m): its length change, so a pulled\n"
                     "tendon has d_m < 0 (a TendonPairs pull q is positive: the 0-degree tendon's d = -q1).")
      .def(nb::init<std::vector<double>, std::vector<double>>(), "angles"_a, "radii"_a,
           "Raises ValueError for fewer than 3 actuators, sizes that differ, a radius <= 0, or angles on one\n"
           "line through the axis.")
      .def_static("evenly_spaced", &Layout::evenly_spaced, "count"_a, "radius"_a, "first_angle"_a = 0.0,
                  "count actuators at first_angle + 2 pi m / count, all at one radius (3: the paper's extensors;\n"
                  "4: the common tendon layout).")
      .def_prop_ro("size", &Layout::size, "The number of actuators.")
      .def_prop_ro("angles", &Layout::angles, "rad")
      .def_prop_ro("radii", &Layout::radii, "m")
      .def(
          "map", [](const Layout& l) { return from_matrix(l.map()); },
          nb::sig(("def map(self) -> " + kNDArray).c_str()), "A (count, 3): d = A (bx, by, s - L).")
      .def(
          "displacements",
          [](const Layout& l, nb::handle b, double extension) {
            return from_vector(l.displacements(bending_argument(b), extension));
          },
          "b"_a, "extension"_a = 0.0,
          nb::sig(("def displacements(self, b: " + kArrayLike + ", extension: float = 0.0) -> " + kNDArray).c_str()),
          "Every actuator's displacement (count,), m, for bending b (2,) rad and extension s - L (m): its\n"
          "length change, negative for a pulled (shortened) tendon.")
      .def(
          "fit",
          [](const Layout& l, nb::handle d, bool extensible) { return l.fit(vector_argument(d, "d"), extensible); },
          "d"_a, "extensible"_a = true,
          nb::sig(("def fit(self, d: " + kArrayLike + ", extensible: bool = True) -> ActuatorFit").c_str()),
          "The least-squares configuration of displacements d (count,), m (length changes: a pull is\n"
          "negative), and its residual; extensible=False fixes s = L (tendons on an inextensible backbone).")
      .def(
          "configuration_of",
          [](const Layout& l, nb::handle d, bool extensible, double tolerance) {
            return l.configuration_of(vector_argument(d, "d"), extensible, tolerance);
          },
          "d"_a, "extensible"_a = true, "tolerance"_a = 1e-9,
          nb::sig(("def configuration_of(self, d: " + kArrayLike +
                   ", extensible: bool = True, tolerance: float = 1e-09) -> ActuatorFit")
                      .c_str()),
          "fit(), but raises ValueError when no constant-curvature shape realises d within tolerance (m).")
      .def("__repr__", [](const Layout& l) {
        std::ostringstream s;
        s << "ActuatorLayout(angles=[";
        for (int i = 0; i < l.size(); ++i) s << (i ? ", " : "") << number(l.angles()[static_cast<std::size_t>(i)]);
        s << "], radii=[";
        for (int i = 0; i < l.size(); ++i) s << (i ? ", " : "") << number(l.radii()[static_cast<std::size_t>(i)]);
        s << "])";
        return s.str();
      });
}

}  // namespace modalkin::python
