// Calibration from Python: Arm.calibrate through the C++ calibrate (calibration/calibrate.hpp), on the
// exact model of the arm (calibration_factory.hpp), its Calibration, CalibrationStatus and
// CalibrationError.
#include <cmath>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>

#include "core/arrays.hpp"
#include "bindings.hpp"
#include "calibration/calibration_factory.hpp"
#include "sensing/observation_arrays.hpp"

namespace modalkin::python {

using namespace nb::literals;

namespace {

PyObject* calibration_error = nullptr;  // the exception type, made once in bind_calibration

struct PyCalibration {
  nb::object arm;  // the calibrated modalkin.Arm
  CalibrationReport report;
};

std::string entry(const char* name, std::size_t s, std::size_t k) {
  return std::string(name) + "[" + std::to_string(s) + ", " + std::to_string(k) + "]";
}

// Element (i, j) of item (s, k) of an (S, K, r, c) array.
double at(const InArray& a, std::size_t s, std::size_t k, std::size_t i, std::size_t j = 0) {
  std::ptrdiff_t offset = static_cast<std::ptrdiff_t>(s) * a.stride(0) + static_cast<std::ptrdiff_t>(k) * a.stride(1) +
      static_cast<std::ptrdiff_t>(i) * a.stride(2);
  if (a.ndim() == 4) offset += static_cast<std::ptrdiff_t>(j) * a.stride(3);
  return a.data()[offset];
}

Eigen::Isometry3d checked_transform(const InArray& a, std::size_t row, const std::string& name) {
  const Eigen::Isometry3d T = to_transform(a, row);
  require_rigid(T, name);
  return T;
}

// The samples: commands (S, n); frames (S, K, 4, 4) and points (S, P, 3), a NaN entry marking one not
// seen in that sample.
CalibrationSamples<double> samples_of(const PyArm& arm, nb::handle commands, nb::handle frames, nb::handle frame_xi,
                                      nb::handle frame_offsets, nb::handle points, nb::handle point_xi,
                                      nb::handle point_offsets, nb::handle world_from_tracker) {
  const int sections = arm.impl->num_sections(), n = arm.impl->num_joints();
  const InArray C = as_float64(commands, "commands");
  require_shape(C, "commands", {-1, n});
  const std::size_t S = C.shape(0);
  CalibrationSamples<double> samples(S);
  Eigen::Isometry3d world = Eigen::Isometry3d::Identity();
  if (!world_from_tracker.is_none()) {
    const InArray W = as_float64(world_from_tracker, "world_from_tracker");
    require_shape(W, "world_from_tracker", {4, 4});
    world = checked_transform(W, 0, "world_from_tracker");
  }
  for (std::size_t s = 0; s < S; ++s) {
    samples[s].command = to_vector(C, s);
    if (!samples[s].command.allFinite()) {
      throw nb::value_error(("commands[" + std::to_string(s) + "]: not finite").c_str());
    }
    samples[s].observations.world_from_tracker = world;
  }
  if (!frames.is_none()) {
    const InArray F = as_float64(frames, "frames");
    require_shape(F, "frames", {static_cast<long>(S), -1, 4, 4});
    const std::size_t K = F.shape(1);
    const std::vector<double> xi = frame_xi_values(frame_xi, K, sections);
    std::vector<Eigen::Isometry3d> offsets(K, Eigen::Isometry3d::Identity());
    if (!frame_offsets.is_none()) {
      const InArray O = as_float64(frame_offsets, "frame_offsets");
      require_shape(O, "frame_offsets", {static_cast<long>(K), 4, 4});
      for (std::size_t k = 0; k < K; ++k)
        offsets[k] = checked_transform(O, k, "frame_offsets[" + std::to_string(k) + "]");
    }
    for (std::size_t s = 0; s < S; ++s) {
      for (std::size_t k = 0; k < K; ++k) {
        Eigen::Matrix4d M;
        for (int i = 0; i < 4; ++i)
          for (int j = 0; j < 4; ++j) M(i, j) = at(F, s, k, static_cast<std::size_t>(i), static_cast<std::size_t>(j));
        if (M.hasNaN()) continue;  // not seen in this sample
        Eigen::Isometry3d T;
        T.matrix() = M;
        require_rigid(T, entry("frames", s, k));
        samples[s].observations.frames.push_back({xi[k], T, offsets[k]});
      }
    }
  }
  if (!points.is_none()) {
    const InArray P = as_float64(points, "points");
    require_shape(P, "points", {static_cast<long>(S), -1, 3});
    const std::size_t count = P.shape(1);
    if (point_xi.is_none()) throw nb::value_error("point_xi: needed with points (where on the arm each marker is)");
    const std::vector<double> xi = xi_values(point_xi, count, "point_xi", sections);
    std::vector<Eigen::Vector3d> offsets(count, Eigen::Vector3d::Zero());
    if (!point_offsets.is_none()) {
      const InArray O = as_float64(point_offsets, "point_offsets");
      require_shape(O, "point_offsets", {static_cast<long>(count), 3});
      for (std::size_t i = 0; i < count; ++i) offsets[i] = to_vector3(O, i);
      for (const auto& o : offsets)
        if (!o.allFinite()) throw nb::value_error("point_offsets: not finite");
    }
    for (std::size_t s = 0; s < S; ++s) {
      for (std::size_t i = 0; i < count; ++i) {
        const Eigen::Vector3d p(at(P, s, i, 0), at(P, s, i, 1), at(P, s, i, 2));
        if (p.hasNaN()) continue;
        if (!p.allFinite()) throw nb::value_error((entry("points", s, i) + ": not finite").c_str());
        samples[s].observations.points.push_back({xi[i], p, offsets[i]});
      }
    }
  }
  if (frames.is_none() && points.is_none())
    throw nb::value_error("calibrate: no observations (give frames, points or both)");
  for (std::size_t s = 0; s < S; ++s) {
    if (samples[s].observations.size() == 0) {
      throw nb::value_error(("calibrate: sample " + std::to_string(s) + " has no observation seen (all NaN)").c_str());
    }
  }
  return samples;
}

CalibrationOptions options_of(nb::handle fit, nb::handle fixed) {
  CalibrationOptions o;
  if (!fit.is_none()) {
    o.geometry = o.base_mount = o.joint_offsets = o.tool_offset = o.actuator_zeros = false;
    for (nb::handle group : fit) {
      const std::string g = nb::cast<std::string>(nb::str(group));
      if (g == "geometry")
        o.geometry = true;
      else if (g == "base_mount")
        o.base_mount = true;
      else if (g == "joint_offsets")
        o.joint_offsets = true;
      else if (g == "tool_offset")
        o.tool_offset = true;
      else if (g == "actuator_zeros")
        o.actuator_zeros = true;
      else {
        throw nb::value_error(("fit: '" + g +
                               "' is no parameter group ('geometry', 'base_mount', 'joint_offsets', 'tool_offset', "
                               "'actuator_zeros')")
                                  .c_str());
      }
    }
  }
  if (!fixed.is_none()) {
    if (nb::isinstance<nb::str>(fixed)) throw nb::type_error("fixed: a sequence of parameter names, not one string");
    for (nb::handle name : fixed) o.fixed.push_back(nb::cast<std::string>(name));
  }
  return o;
}

std::string explain(const CalibrationReport& r, double max_residual) {
  std::ostringstream s;
  s.precision(3);
  s << "calibrate: " << to_string(r.status) << ": ";
  if (r.status == CalibrationStatus::poor_fit) {
    s << "the inliers sit " << r.residual_rms
      << " noise sigmas from the calibrated model (max_residual = " << max_residual << "; position RMS "
      << 1e3 * r.position_rms
      << " mm): a parameter not fitted that matters, a model that cannot take the arm's shapes, or a noise level set "
         "too low";
  } else {
    s << "the iteration limit (max_iterations) came first; the estimate is the best found";
  }
  return s.str() + ". The result is the exception's `calibration`.";
}

nb::object parameter_column(const CalibrationReport& r, double CalibrationParameter::*field) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(r.parameters.size()));
  for (std::size_t j = 0; j < r.parameters.size(); ++j) v[static_cast<Eigen::Index>(j)] = r.parameters[j].*field;
  return from_vector(v);
}

std::string repr(const PyCalibration& c) {
  const CalibrationReport& r = c.report;
  std::ostringstream s;
  s.precision(3);
  s << "Calibration(status=" << to_string(r.status) << ", " << r.parameters.size() << " parameters, rank " << r.rank
    << ", position_rms " << 1e3 * r.position_rms_before << " -> " << 1e3 * r.position_rms << " mm, "
    << r.outliers.size() << " outliers";
  if (!r.unidentifiable.empty()) {
    s << ", unidentifiable:";
    for (const auto& d : r.unidentifiable) s << " [" << d.description << "]";
  }
  return s.str() + ")";
}

}  // namespace

nb::object arm_calibrate(const PyArm& self, nb::handle commands, nb::handle frames, nb::handle frame_xi,
                         nb::handle frame_offsets, nb::handle points, nb::handle point_xi, nb::handle point_offsets,
                         nb::handle world_from_tracker, nb::handle fit, nb::handle fixed, double position_sigma,
                         double rotation_sigma, double huber, double outlier, bool reject_outliers, double max_residual,
                         int max_iterations, const std::string& check) {
  if (check != "raise" && check != "warn" && check != "none") throw nb::value_error("check: 'raise', 'warn' or 'none'");
  CalibrationOptions options = options_of(fit, fixed);
  options.position_sigma = position_sigma;
  options.rotation_sigma = rotation_sigma;
  options.huber = huber;
  options.outlier = outlier;
  options.reject_outliers = reject_outliers;
  options.max_residual = max_residual;
  options.max_iterations = max_iterations;
  const CalibrationSamples<double> samples =
      samples_of(self, commands, frames, frame_xi, frame_offsets, points, point_xi, point_offsets, world_from_tracker);
  CalibratedDescription result;
  {
    nb::gil_scoped_release release;  // offline work: other Python threads go on meanwhile
    result = calibrate_description(description_of_arm(self), samples, options);
  }
  PyCalibration made{arm_object(result.arm), std::move(result.report)};
  const CalibrationStatus status = made.report.status;
  nb::object out = nb::cast(std::move(made));
  if (status == CalibrationStatus::ok || check == "none") return out;
  const std::string message = explain(nb::cast<const PyCalibration&>(out).report, max_residual);
  if (check == "warn") {
    if (PyErr_WarnEx(PyExc_RuntimeWarning, message.c_str(), 1) != 0) throw nb::python_error();
    return out;
  }
  nb::object error = nb::handle(calibration_error)(message);
  error.attr("calibration") = out;
  PyErr_SetObject(calibration_error, error.ptr());
  throw nb::python_error();
}

void bind_calibration(nb::module_& m) {
  const std::string ndarray = "numpy.typing.NDArray[numpy.float64]";
  nb::enum_<CalibrationStatus>(m, "CalibrationStatus", "How a calibration ended (Calibration.status).")
      .value("ok", CalibrationStatus::ok, "converged, the inliers' residual at the stated noise")
      .value("poor_fit", CalibrationStatus::poor_fit, "converged, but residual_rms beyond max_residual")
      .value("not_converged", CalibrationStatus::not_converged, "the iteration limit came first");

  nb::class_<PyCalibration>(m, "Calibration",
                            "An arm's parameters fitted to recorded samples (Arm.calibrate; docs/calibration.md).")
      .def_ro("arm", &PyCalibration::arm, nb::sig("def arm(self) -> Arm"),
              "the calibrated Arm, in the model it was given: command it with q = command + zeros")
      .def_prop_ro(
          "zeros", [](const PyCalibration& c) { return from_vector(c.report.zeros); },
          nb::sig(("def zeros(self) -> " + ndarray).c_str()),
          "(n,): the actuator zeros (a routed arm's motors), 0 where not fitted")
      .def(
          "joints",
          [](const PyCalibration& c, nb::handle commands) {
            nb::object q = nb::module_::import_("numpy").attr("asarray")(commands, "dtype"_a = "float64");
            return q.attr("__add__")(from_vector(c.report.zeros));
          },
          "commands"_a, "The calibrated arm's joints at these commands (n,) or (M, n): commands + zeros.")
      .def_prop_ro(
          "names",
          [](const PyCalibration& c) {
            std::vector<std::string> n;
            for (const auto& p : c.report.parameters) n.push_back(p.name);
            return n;
          },
          "each fitted parameter's name: 'section1.rest_length', 'base.x', 'offset1.rz', 'zero.q3', ...")
      .def_prop_ro(
          "groups",
          [](const PyCalibration& c) {
            std::vector<std::string> g;
            for (const auto& p : c.report.parameters) g.emplace_back(to_string(p.group));
            return g;
          },
          "each parameter's group: 'geometry', 'base_mount', 'joint_offset', 'tool_offset', 'actuator_zero'")
      .def_prop_ro(
          "nominal", [](const PyCalibration& c) { return parameter_column(c.report, &CalibrationParameter::nominal); },
          nb::sig(("def nominal(self) -> " + ndarray).c_str()),
          "each parameter's nominal value (a geometry field's; 0 for a correction or a zero)")
      .def_prop_ro(
          "estimate",
          [](const PyCalibration& c) { return parameter_column(c.report, &CalibrationParameter::estimate); },
          nb::sig(("def estimate(self) -> " + ndarray).c_str()), "each parameter's estimate (m, rad)")
      .def_prop_ro(
          "standard_error",
          [](const PyCalibration& c) { return parameter_column(c.report, &CalibrationParameter::standard_error); },
          nb::sig(("def standard_error(self) -> " + ndarray).c_str()),
          "one standard deviation of each estimate; inf for a parameter the data cannot see on its own")
      .def_prop_ro(
          "identifiable",
          [](const PyCalibration& c) {
            std::vector<bool> v;
            for (const auto& p : c.report.parameters) v.push_back(p.identifiable);
            return v;
          },
          "whether the data determines each parameter on its own")
      .def_prop_ro(
          "unidentifiable",
          [](const PyCalibration& c) {
            std::vector<std::string> d;
            for (const auto& u : c.report.unidentifiable) d.push_back(u.description);
            return d;
          },
          "the parameter combinations the data cannot see (they stay nominal), e.g.\n"
          "'section1.rest_length - zero.q1 - zero.q2 - zero.q3'")
      .def_prop_ro(
          "covariance", [](const PyCalibration& c) { return from_matrix(c.report.covariance); },
          nb::sig(("def covariance(self) -> " + ndarray).c_str()),
          "(p, p): of the estimates; inf in the rows and columns of parameters not identifiable")
      .def_prop_ro(
          "outliers",
          [](const PyCalibration& c) {
            std::vector<std::tuple<int, int, double>> o;
            for (const auto& x : c.report.outliers) o.emplace_back(x.sample, x.observation, x.residual);
            return o;
          },
          "(sample, observation, residual) of each observation set aside: observation counts the sample's\n"
          "frames first, then its points (those seen); residual is its whitened norm")
      .def_prop_ro(
          "residual_rms", [](const PyCalibration& c) { return c.report.residual_rms; },
          "the inliers' whitened RMS residual after calibration: about 1 at the stated noise")
      .def_prop_ro(
          "residual_rms_before", [](const PyCalibration& c) { return c.report.residual_rms_before; },
          "the same at the nominal arm")
      .def_prop_ro(
          "position_rms", [](const PyCalibration& c) { return c.report.position_rms; },
          "m, the inliers' RMS position error")
      .def_prop_ro(
          "position_rms_before", [](const PyCalibration& c) { return c.report.position_rms_before; },
          "m, the same at the nominal arm")
      .def_prop_ro(
          "rotation_rms", [](const PyCalibration& c) { return c.report.rotation_rms; },
          "rad, the inlier frames' RMS angle")
      .def_prop_ro(
          "rotation_rms_before", [](const PyCalibration& c) { return c.report.rotation_rms_before; },
          "rad, the same at the nominal arm")
      .def_prop_ro(
          "iterations", [](const PyCalibration& c) { return c.report.iterations; }, "Levenberg-Marquardt iterations")
      .def_prop_ro(
          "rank", [](const PyCalibration& c) { return c.report.rank; },
          "how many parameter directions the data determines")
      .def_prop_ro(
          "status", [](const PyCalibration& c) { return c.report.status; }, "CalibrationStatus")
      .def_prop_ro(
          "ok", [](const PyCalibration& c) { return c.report.usable(); }, "status == ok")
      .def("__repr__", &repr);

  calibration_error = PyErr_NewExceptionWithDoc(
      "modalkin._modalkin.CalibrationError",
      "A calibration that is not to be trusted as it stands (poor_fit, not_converged): str(e) says which\n"
      "and why; e.calibration is the Calibration all the same. A ValueError.",
      PyExc_ValueError, nullptr);
  if (calibration_error == nullptr) throw nb::python_error();
  m.attr("CalibrationError") = nb::handle(calibration_error);
}

}  // namespace modalkin::python
