// Shape sensing from Python: Arm.estimate_shape through the C++ try_estimate_shape
// (sensing/shape_sensing.hpp), its ShapeEstimate, SensingStatus and ShapeFitError.
#include <cmath>
#include <sstream>
#include <string>

#include "core/arrays.hpp"
#include "bindings.hpp"
#include "sensing/observation_arrays.hpp"

namespace modalkin::python {

using namespace nb::literals;
using PyShapeEstimate = ShapeEstimate<double, Eigen::Dynamic>;

namespace {

PyObject* shape_fit_error = nullptr;  // the exception type, made once in bind_sensing; the module's for its life

std::string entry(const char* name, std::size_t i) { return std::string(name) + "[" + std::to_string(i) + "]"; }

// (K, 4, 4), or one (4, 4) as K = 1.
std::size_t transform_count(const InArray& a, const char* name) {
  if (a.ndim() == 2) {
    require_shape(a, name, {4, 4});
    return 1;
  }
  require_shape(a, name, {-1, 4, 4});
  return a.shape(0);
}

Observations<double> observations(const PyArm& arm, nb::handle frames, nb::handle frame_xi, nb::handle frame_offsets,
                                  nb::handle points, nb::handle point_xi, nb::handle point_offsets,
                                  nb::handle world_from_tracker) {
  const int sections = arm.impl->num_sections();
  Observations<double> o;
  if (!frames.is_none()) {
    const InArray F = as_float64(frames, "frames");
    const std::size_t K = transform_count(F, "frames");
    const std::vector<double> xi = frame_xi_values(frame_xi, K, sections);
    InArray offsets;
    if (!frame_offsets.is_none()) {
      offsets = as_float64(frame_offsets, "frame_offsets");
      if (transform_count(offsets, "frame_offsets") != K) throw nb::value_error("frame_offsets: one per frame");
    }
    for (std::size_t k = 0; k < K; ++k) {
      FrameObservation<double> f{xi[k], to_transform(F, k), Eigen::Isometry3d::Identity()};
      require_rigid(f.measured, entry("frames", k));
      if (offsets.data() != nullptr) {
        f.offset = to_transform(offsets, k);
        require_rigid(f.offset, entry("frame_offsets", k));
      }
      o.frames.push_back(f);
    }
  }
  if (!points.is_none()) {
    const InArray P = as_float64(points, "points");
    require_shape(P, "points", {-1, 3});
    const std::size_t count = P.shape(0);
    if (point_xi.is_none()) throw nb::value_error("point_xi: needed with points (where on the arm each marker is)");
    const std::vector<double> xi = xi_values(point_xi, count, "point_xi", sections);
    InArray offsets;
    if (!point_offsets.is_none()) {
      offsets = as_float64(point_offsets, "point_offsets");
      require_shape(offsets, "point_offsets", {static_cast<long>(count), 3});
    }
    for (std::size_t i = 0; i < count; ++i) {
      PointObservation<double> p{xi[i], to_vector3(P, i), Eigen::Vector3d::Zero()};
      if (offsets.data() != nullptr) p.offset = to_vector3(offsets, i);
      if (!p.measured.allFinite() || !p.offset.allFinite()) {
        throw nb::value_error((entry("points", i) + ": not finite").c_str());
      }
      o.points.push_back(p);
    }
  }
  if (o.size() == 0) throw nb::value_error("estimate_shape: no observations (give frames, points or both)");
  if (!world_from_tracker.is_none()) {
    const InArray W = as_float64(world_from_tracker, "world_from_tracker");
    require_shape(W, "world_from_tracker", {4, 4});
    o.world_from_tracker = to_transform(W);
    require_rigid(o.world_from_tracker, "world_from_tracker");
  }
  return o;
}

std::string explain(const PyShapeEstimate& e, int joints, double max_residual) {
  std::ostringstream s;
  s.precision(3);
  s << "estimate_shape: " << to_string(e.status) << ": ";
  switch (e.status) {
    case SensingStatus::poor_fit:
      s << "the markers sit " << e.residual_rms
        << " noise sigmas from the model (residual_rms > max_residual = " << max_residual << "; worst marker "
        << 1e3 * e.max_position_error << " mm, worst frame " << e.max_rotation_error * 180 / 3.14159265358979323846
        << " deg): a marker misplaced, a noise level set too low, or a shape the model cannot take";
      break;
    case SensingStatus::ambiguous:
      s << "two readings fit the markers equally well; the one nearest `previous` is returned";
      break;
    case SensingStatus::unobservable:
      s << "the markers determine " << e.rank << " of the " << joints
        << " joint directions (joint_sigma is inf for the rest): track a frame, or three points, at each section's tip";
      break;
    default: s << "the iteration limit (max_iterations) came first; q is the best found";
  }
  return s.str() + ". The estimate is the exception's `estimate`.";
}

nb::object estimate_shape(const PyArm& self, nb::handle frames, nb::handle frame_xi, nb::handle frame_offsets,
                          nb::handle points, nb::handle point_xi, nb::handle point_offsets,
                          nb::handle world_from_tracker, nb::handle previous, double position_sigma,
                          double rotation_sigma, double max_residual, int max_iterations, const std::string& check) {
  if (check != "raise" && check != "warn" && check != "none") {
    throw nb::value_error("check: 'raise', 'warn' or 'none'");
  }
  if (!(position_sigma > 0) || !std::isfinite(position_sigma)) throw nb::value_error("position_sigma: must be > 0 (m)");
  if (!(rotation_sigma > 0) || !std::isfinite(rotation_sigma))
    throw nb::value_error("rotation_sigma: must be > 0 (rad)");
  if (!(max_residual > 0)) throw nb::value_error("max_residual: must be > 0 (in noise sigmas)");
  if (max_iterations < 1) throw nb::value_error("max_iterations: must be >= 1");
  const Observations<double> obs =
      observations(self, frames, frame_xi, frame_offsets, points, point_xi, point_offsets, world_from_tracker);
  const int n = self.impl->num_joints();
  Eigen::VectorXd start;
  if (!previous.is_none()) {
    const PyShapeEstimate* last = nullptr;
    if (nb::try_cast(previous, last) && last != nullptr) {
      start = last->q;
    } else {
      const InArray a = as_float64(previous, "previous");
      require_shape(a, "previous", {n});
      start = to_vector(a);
    }
    if (start.size() != n || !start.allFinite()) {
      throw nb::value_error(("previous: " + std::to_string(n) + " finite joint values").c_str());
    }
  }
  SensingOptions<double> options;
  options.position_sigma = position_sigma;
  options.rotation_sigma = rotation_sigma;
  options.max_residual = max_residual;
  options.max_iterations = max_iterations;
  PyShapeEstimate estimate;
  const SensingStatus status = self.impl->estimate_shape(obs, previous.is_none() ? nullptr : &start, options, estimate);
  if (status == SensingStatus::invalid_input) {
    throw nb::value_error("estimate_shape: the arm's model could not be evaluated at the fit's joints");
  }
  nb::object result = nb::cast(std::move(estimate));
  if (status == SensingStatus::ok || check == "none") return result;
  const std::string message = explain(nb::cast<const PyShapeEstimate&>(result), n, max_residual);
  if (check == "warn") {
    if (PyErr_WarnEx(PyExc_RuntimeWarning, message.c_str(), 1) != 0) throw nb::python_error();
    return result;
  }
  nb::object error = nb::handle(shape_fit_error)(message);
  error.attr("estimate") = result;
  PyErr_SetObject(shape_fit_error, error.ptr());
  throw nb::python_error();
}

template <class Rows>
nb::object section_rows(const PyShapeEstimate& e, Rows rows, std::size_t width) {
  OutArray out = width == 1 ? new_array({e.sections.size()}) : new_array({e.sections.size(), width});
  for (std::size_t k = 0; k < e.sections.size(); ++k) rows(e.sections[k], out.data() + k * width);
  return out.object();
}

std::string repr(const PyShapeEstimate& e) {
  std::ostringstream s;
  s.precision(3);
  s << "ShapeEstimate(status=" << to_string(e.status) << ", residual_rms=" << e.residual_rms
    << ", max_position_error=" << e.max_position_error << " m, max_rotation_error=" << e.max_rotation_error
    << " rad, rank=" << e.rank << ", iterations=" << e.iterations << ")";
  return s.str();
}

}  // namespace

nb::object arm_estimate_shape(const PyArm& self, nb::handle frames, nb::handle frame_xi, nb::handle frame_offsets,
                              nb::handle points, nb::handle point_xi, nb::handle point_offsets,
                              nb::handle world_from_tracker, nb::handle previous, double position_sigma,
                              double rotation_sigma, double max_residual, int max_iterations,
                              const std::string& check) {
  return estimate_shape(self, frames, frame_xi, frame_offsets, points, point_xi, point_offsets, world_from_tracker,
                        previous, position_sigma, rotation_sigma, max_residual, max_iterations, check);
}

void bind_sensing(nb::module_& m) {
  const std::string ndarray = "numpy.typing.NDArray[numpy.float64]";
  nb::enum_<SensingStatus>(m, "SensingStatus", "How a shape estimate ended (ShapeEstimate.status).")
      .value("ok", SensingStatus::ok, "the fit explains the markers to the stated noise")
      .value("poor_fit", SensingStatus::poor_fit, "residual_rms beyond max_residual: the model does not explain them")
      .value("ambiguous", SensingStatus::ambiguous,
             "two readings fit equally well: the one nearest previous is returned")
      .value("unobservable", SensingStatus::unobservable, "the markers do not determine every joint")
      .value("not_converged", SensingStatus::not_converged, "the iteration limit came first")
      .value("invalid_input", SensingStatus::invalid_input, "the input could not be used");

  nb::class_<PyShapeEstimate>(m, "ShapeEstimate",
                              "An arm's joints read from a tracker (Arm.estimate_shape), with how well they are known.")
      .def_prop_ro(
          "q", [](const PyShapeEstimate& e) { return from_vector(e.q); },
          nb::sig(("def q(self) -> " + ndarray).c_str()),
          "(n,): the arm's joints (a routed arm's motor pulls) that explain the markers best")
      .def_prop_ro(
          "covariance", [](const PyShapeEstimate& e) { return from_matrix(e.covariance); },
          nb::sig(("def covariance(self) -> " + ndarray).c_str()),
          "(n, n): of q, from the stated noise; inf in the rows and columns of joints the markers miss")
      .def_prop_ro(
          "joint_sigma", [](const PyShapeEstimate& e) { return from_vector(e.joint_sigma); },
          nb::sig(("def joint_sigma(self) -> " + ndarray).c_str()), "(n,): one standard deviation of each joint")
      .def_prop_ro(
          "b",
          [](const PyShapeEstimate& e) {
            return section_rows(
                e, [](const SectionReading<double>& r, double* o) { o[0] = r.b[0], o[1] = r.b[1]; }, 2);
          },
          nb::sig(("def b(self) -> " + ndarray).c_str()), "(N, 2), rad: each section's bending vector")
      .def_prop_ro(
          "s",
          [](const PyShapeEstimate& e) {
            return section_rows(
                e, [](const auto& r, double* o) { *o = r.s; }, 1);
          },
          nb::sig(("def s(self) -> " + ndarray).c_str()), "(N,), m: each section's arc length")
      .def_prop_ro(
          "b_sigma",
          [](const PyShapeEstimate& e) {
            return section_rows(
                e, [](const SectionReading<double>& r, double* o) { o[0] = r.b_sigma[0], o[1] = r.b_sigma[1]; }, 2);
          },
          nb::sig(("def b_sigma(self) -> " + ndarray).c_str()), "(N, 2), rad: one standard deviation of b")
      .def_prop_ro(
          "s_sigma",
          [](const PyShapeEstimate& e) {
            return section_rows(
                e, [](const auto& r, double* o) { *o = r.s_sigma; }, 1);
          },
          nb::sig(("def s_sigma(self) -> " + ndarray).c_str()),
          "(N,), m: one standard deviation of s (0 for a kind whose length is held)")
      .def_ro("residual_rms", &PyShapeEstimate::residual_rms,
              "the RMS residual in noise sigmas: about 1 when the model explains the markers to the stated noise")
      .def_ro("max_position_error", &PyShapeEstimate::max_position_error,
              "m: the worst marker's distance from the model")
      .def_ro("max_rotation_error", &PyShapeEstimate::max_rotation_error, "rad: the worst frame's angle from the model")
      .def_ro("iterations", &PyShapeEstimate::iterations, "Levenberg-Marquardt iterations of the kept fit")
      .def_ro("rank", &PyShapeEstimate::rank, "how many joint directions the markers determine, of n")
      .def_ro("status", &PyShapeEstimate::status, "SensingStatus")
      .def_prop_ro(
          "ok", [](const PyShapeEstimate& e) { return e.status == SensingStatus::ok; }, "status == ok")
      .def("__repr__", &repr);

  // A type of its own, raised from estimate_shape alone: no C++ exception is translated to it.
  shape_fit_error = PyErr_NewExceptionWithDoc(
      "modalkin._modalkin.ShapeFitError",
      "A shape estimate that is not to be trusted as it stands (poor_fit, ambiguous, unobservable,\n"
      "not_converged): str(e) says which and why; e.estimate is the ShapeEstimate all the same. A ValueError.",
      PyExc_ValueError, nullptr);
  if (shape_fit_error == nullptr) throw nb::python_error();
  m.attr("ShapeFitError") = nb::handle(shape_fit_error);
}

}  // namespace modalkin::python
