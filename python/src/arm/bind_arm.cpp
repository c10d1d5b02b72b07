// modalkin.Arm: construction from sections of any kind, the kinematics (single and batch), limits.
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include "core/arrays.hpp"
#include "bindings.hpp"
#include "modalkin/paper/prototype.hpp"

namespace modalkin::python {

using namespace nb::literals;

namespace {

constexpr const char* kArrayLike = "numpy.typing.ArrayLike";
constexpr const char* kNDArray = "numpy.typing.NDArray[numpy.float64]";

// The one xi of a single call: None is the tip (xi = N).
double single_xi(const AnyArm& arm, nb::handle xi, const char* what) {
  if (xi.is_none()) return arm.num_sections();
  if (PyFloat_CheckExact(xi.ptr())) return PyFloat_AS_DOUBLE(xi.ptr());  // the common case, without lookups
  double value;
  const bool has_axes = nb::hasattr(xi, "shape") && nb::len(nb::object(xi.attr("shape"))) > 0;  // (1,) is not a number
  if (has_axes || nb::isinstance<nb::bool_>(xi) || !nb::try_cast(xi, value, /*convert=*/true)) {
    throw nb::type_error((std::string(what) + ": xi must be a number (or None for the tip), got " +
                          nb::cast<std::string>(nb::handle(xi.type()).attr("__name__")))
                             .c_str());
  }
  return value;
}

// xi of a batch call: one for every row (a number or None) or one per row (an (M,) array).
struct BatchXiArgument {
  std::vector<double> per_row;
  double all = 0;
  bool has_rows = false;
  BatchXi view() const { return has_rows ? BatchXi(per_row.data()) : BatchXi(all); }
  double operator()(std::size_t r) const { return has_rows ? per_row[r] : all; }
};

BatchXiArgument batch_xi(const AnyArm& arm, nb::handle xi, std::size_t M, const char* what) {
  BatchXiArgument out;
  const bool array_like = nb::isinstance<nb::list>(xi) || nb::isinstance<nb::tuple>(xi) ||
      (nb::hasattr(xi, "shape") && nb::len(nb::object(xi.attr("shape"))) > 0);
  if (!array_like) {
    out.all = single_xi(arm, xi, what);
    return out;
  }
  const InArray a = as_float64(xi, "xi");
  require_shape(a, "xi", {static_cast<long>(M)});
  out.has_rows = true;
  out.per_row.resize(M);
  for (std::size_t r = 0; r < M; ++r) out.per_row[r] = a.data()[static_cast<std::ptrdiff_t>(r) * a.stride(0)];
  return out;
}

enum class OnInvalid { raise, nan };

OnInvalid on_invalid(const std::string& invalid) {
  if (invalid == "raise") return OnInvalid::raise;
  if (invalid == "nan") return OnInvalid::nan;
  throw nb::value_error(("invalid = '" + invalid + "': expected 'raise' or 'nan'").c_str());
}

// The configurations argument: (n,) for one, (M, n) for a batch.
InArray joints_argument(const AnyArm& arm, nb::handle q, const char* name = "q") {
  InArray a = as_float64(q, name);
  const long n = arm.num_joints();
  if (a.ndim() == 2) {
    require_shape(a, name, {-1, n});
  } else {
    require_shape(a, name, {n});
  }
  return a;
}

[[noreturn]] void reject(const AnyArm& arm, const char* what, const Eigen::VectorXd& q, double xi, long row = -1) {
  std::string why = arm.diagnose(q, xi);
  if (why.empty()) why = "the model's result is not finite (q overflows it)";
  const std::string where = row >= 0 ? " row " + std::to_string(row) + ":" : "";
  throw nb::value_error((std::string(what) + ":" + where + " " + why).c_str());
}

// After a batch call: with invalid = 'raise', the first row that is not ok is the caller's error.
void check_rows(const AnyArm& arm, const char* what, const InArray& Q, const BatchXiArgument& xi,
                const std::vector<Status>& status, OnInvalid invalid) {
  if (invalid == OnInvalid::nan) return;
  for (std::size_t r = 0; r < status.size(); ++r) {
    if (status[r] != Status::ok) reject(arm, what, to_vector(Q, r), xi(r), static_cast<long>(r));
  }
}

nb::object pose(const PyArm& self, nb::handle q, nb::handle xi, JointFrame frame, int threads,
                const std::string& invalid, nb::handle out_argument) {
  const AnyArm& arm = *self.impl;
  const OnInvalid mode = on_invalid(invalid);
  const InArray Q = joints_argument(arm, q);
  if (Q.ndim() == 1) {
    const double at = single_xi(arm, xi, "pose");
    OutArray out = out_array(out_argument, {4, 4});
    // The arm's own scratch (no allocation), filled after the last call into Python: under the GIL no
    // other thread runs between here and the result.
    Eigen::VectorXd& joints = arm.joints_scratch();
    copy_row(Q, 0, joints);
    if (arm.pose(joints, at, frame, out.data()) != Status::ok) reject(arm, "pose", joints, at);
    return out.object();
  }
  const std::size_t M = Q.shape(0);
  const BatchXiArgument at = batch_xi(arm, xi, M, "pose");
  Workers* workers = thread_pool(threads);
  OutArray out = out_array(out_argument, {M, 4, 4});
  std::vector<Status> status(M);
  {
    nb::gil_scoped_release released;
    arm.batch_pose(workers, batch_rows(Q), M, at.view(), frame, out.data(), status.data());
  }
  check_rows(arm, "pose", Q, at, status, mode);
  return out.object();
}

nb::object jacobian(const PyArm& self, nb::handle q, nb::handle xi, JointFrame frame, bool with_pose, int threads,
                    const std::string& invalid, nb::handle out_argument) {
  const AnyArm& arm = *self.impl;
  const OnInvalid mode = on_invalid(invalid);
  const InArray Q = joints_argument(arm, q);
  const std::size_t n = static_cast<std::size_t>(arm.num_joints());
  if (Q.ndim() == 1) {
    const double at = single_xi(arm, xi, "jacobian");
    OutArray J = out_array(out_argument, {6, n});
    OutArray T = with_pose ? new_array({4, 4}) : OutArray();
    Eigen::VectorXd& joints = arm.joints_scratch();  // as in pose
    copy_row(Q, 0, joints);
    if (arm.jacobian(joints, at, frame, J.data(), with_pose ? T.data() : nullptr) != Status::ok) {
      reject(arm, "jacobian", joints, at);
    }
    return with_pose ? nb::object(nb::make_tuple(J.object(), T.object())) : J.object();
  }
  const std::size_t M = Q.shape(0);
  const BatchXiArgument at = batch_xi(arm, xi, M, "jacobian");
  Workers* workers = thread_pool(threads);
  OutArray J = out_array(out_argument, {M, 6, n});
  OutArray T = with_pose ? new_array({M, 4, 4}) : OutArray();
  std::vector<Status> status(M);
  {
    nb::gil_scoped_release released;
    arm.batch_jacobian(workers, batch_rows(Q), M, at.view(), frame, J.data(), with_pose ? T.data() : nullptr,
                       status.data());
  }
  check_rows(arm, "jacobian", Q, at, status, mode);
  return with_pose ? nb::object(nb::make_tuple(J.object(), T.object())) : J.object();
}

nb::object backbone(const PyArm& self, nb::handle q, int count, const std::string& invalid) {
  const AnyArm& arm = *self.impl;
  const OnInvalid mode = on_invalid(invalid);
  if (count < 2 || count > 1000000) {
    throw nb::value_error(
        ("backbone: count = " + std::to_string(count) + ": expected 2 (base and tip) to 1000000 frames").c_str());
  }
  const InArray Q = joints_argument(arm, q);
  const std::size_t frames = static_cast<std::size_t>(count);
  if (Q.ndim() == 1) {
    const Eigen::VectorXd joints = to_vector(Q);
    OutArray out = new_array({frames, 4, 4});
    if (arm.backbone(joints, count, out.data()) != Status::ok) reject(arm, "backbone", joints, 0.0);
    return out.object();
  }
  const std::size_t M = Q.shape(0);
  OutArray out = new_array({M, frames, 4, 4});
  std::vector<Status> status(M);
  {
    nb::gil_scoped_release released;
    for (std::size_t r = 0; r < M; ++r) {
      double* rows = out.data() + r * frames * 16;
      status[r] = arm.backbone(to_vector(Q, r), count, rows);
      if (status[r] != Status::ok) std::fill(rows, rows + frames * 16, std::numeric_limits<double>::quiet_NaN());
    }
  }
  check_rows(arm, "backbone", Q, BatchXiArgument{}, status, mode);
  return out.object();
}

nb::object within_limits(const PyArm& self, nb::handle q) {
  const AnyArm& arm = *self.impl;
  const InArray Q = joints_argument(arm, q);
  if (Q.ndim() == 1) return nb::bool_(arm.within_limits(to_vector(Q)));
  const std::size_t M = Q.shape(0);
  OutArray flags = new_array({M}, DType::boolean);
  for (std::size_t r = 0; r < M; ++r) flags.data_as<bool>()[r] = arm.within_limits(to_vector(Q, r));
  return flags.object();
}

nb::object project_to_limits(const PyArm& self, nb::handle q) {
  const AnyArm& arm = *self.impl;
  const InArray Q = joints_argument(arm, q);
  const std::size_t n = static_cast<std::size_t>(arm.num_joints());
  const std::size_t M = Q.ndim() == 1 ? 1 : Q.shape(0);
  OutArray out = Q.ndim() == 1 ? new_array({n}) : new_array({M, n});
  for (std::size_t r = 0; r < M; ++r) {
    Eigen::VectorXd joints = to_vector(Q, r);
    for (Eigen::Index j = 0; j < joints.size(); ++j) {
      if (!std::isfinite(joints[j])) {
        throw nb::value_error(("project_to_limits: q" + (Q.ndim() == 2 ? "[" + std::to_string(r) + "]" : "") + "[" +
                               std::to_string(j) + "] = " + std::to_string(joints[j]) + ": q must be finite")
                                  .c_str());
      }
    }
    arm.project_to_limits(joints);
    for (std::size_t j = 0; j < n; ++j) out.data()[r * n + j] = joints[static_cast<Eigen::Index>(j)];
  }
  return out.object();
}

// The sections argument: a list of one parameter class, which says the kind.
template <class Parameters>
std::vector<Parameters> sections_of(const nb::sequence& sections, const char* kind_class) {
  std::vector<Parameters> out;
  const std::size_t count = nb::len(sections);
  for (std::size_t i = 0; i < count; ++i) {
    Parameters p;
    if (!nb::try_cast(sections[i], p)) {
      throw nb::type_error(("sections[" + std::to_string(i) + "] is a " +
                            nb::cast<std::string>(nb::handle(sections[i].type()).attr("__name__")) +
                            ", sections[0] a " + kind_class + ": an arm's sections are of one kind")
                               .c_str());
    }
    out.push_back(p);
  }
  return out;
}

ArmSpec spec_of(std::size_t sections, nb::handle joint_offsets, nb::handle base) {
  ArmSpec spec;
  if (joint_offsets.is_none()) {
    spec.joint_offsets.assign(sections, Eigen::Isometry3d::Identity());
  } else {
    const InArray offsets = as_float64(joint_offsets, "joint_offsets");
    require_shape(offsets, "joint_offsets", {static_cast<long>(sections), 4, 4});
    for (std::size_t k = 0; k < sections; ++k) spec.joint_offsets.push_back(to_transform(offsets, k));
  }
  if (!base.is_none()) {
    const InArray b = as_float64(base, "base");
    require_shape(b, "base", {4, 4});
    spec.base = to_transform(b);
  }
  return spec;
}

int check_grid(int grid) {
  if (grid < 2 || grid > 101) throw nb::value_error("grid must be 2 to 101 points per axis");
  return grid;
}

}  // namespace

bool is_truncated_model(const std::string& model) {
  if (model.rfind("msf", 0) != 0) return false;
  return model != "msf" + std::to_string(generated::msf_full_precision_order);
}

PyArm make_arm_object(SectionsOfAnyKind sections, const ArmSpec& spec, const std::string& model, bool routed) {
  PyArm made;
  made.routed = routed;
  made.routed_limits = spec.routed_limits;
  if (!routed && spec.routed_limits != RoutedLimits::motor_travel) {
    throw std::invalid_argument(
        "modalkin: limits='section_pulls' is for a routed arm (routed=True): a chain's "
        "joints are the sections' own pulls already");
  }
  if (routed && !std::holds_alternative<std::vector<TendonPairsParameters<double>>>(sections)) {
    throw std::invalid_argument("modalkin: routing through proximal sections is for tendon_pairs sections");
  }
  if (auto* s = std::get_if<std::vector<SectionParameters<double>>>(&sections)) {
    made.impl = make_extensors_arm(model, *s, spec);
  } else if (auto* s = std::get_if<std::vector<ExtensibleBendingParameters<double>>>(&sections)) {
    made.impl = make_extensible_bending_arm(model, *s, spec);
  } else if (auto* s = std::get_if<std::vector<InextensibleBendingParameters<double>>>(&sections)) {
    made.impl = make_inextensible_bending_arm(model, *s, spec);
  } else if (auto* s = std::get_if<std::vector<TendonPairsParameters<double>>>(&sections)) {
    made.impl = routed ? make_routed_tendon_pairs_arm(model, *s, spec) : make_tendon_pairs_arm(model, *s, spec);
  } else {
    made.impl =
        make_segmented_extensors_arm(model, std::get<std::vector<SegmentedSectionParameters<double>>>(sections), spec);
  }
  made.sections = std::move(sections);
  check_model_accuracy(made);
  return made;
}

void check_model_accuracy(PyArm& arm) {
  if (!is_truncated_model(arm.impl->model())) return;
  const std::vector<SectionAccuracy> report = arm.impl->model_accuracy(15);
  for (std::size_t k = 0; k < report.size(); ++k) {
    if (report[k].element_error_percent > arm.worst_element_error_percent) {
      arm.worst_element_error_percent = report[k].element_error_percent;
      arm.worst_section = static_cast<int>(k);
    }
  }
  if (arm.worst_element_error_percent <= kAccurateElementErrorPercent) return;
  const SectionAccuracy& worst = report[static_cast<std::size_t>(arm.worst_section)];
  std::ostringstream message;
  message << "modalkin.Arm: model '" << arm.impl->model() << "' is used beyond its accuracy: section "
          << arm.worst_section + 1 << " bends up to " << worst.max_bend_degrees
          << " degrees within its limits, where the model's elements are off by up to " << worst.element_error_percent
          << " % of their range (its tip by " << worst.tip_position_error
          << " m). Use model='exact', or the order select_order(arm, 1.0) gives ("
          << arm.impl->select_order(kAccurateElementErrorPercent, 15) << ").";
  if (PyErr_WarnEx(PyExc_UserWarning, message.str().c_str(), 2) != 0) throw nb::python_error();
}

namespace {

RoutedLimits routed_limits_of(const std::string& limits) {
  if (limits == "motor_travel") return RoutedLimits::motor_travel;
  if (limits == "section_pulls") return RoutedLimits::section_pulls;
  throw nb::value_error(("limits='" + limits + "': expected 'motor_travel' or 'section_pulls'").c_str());
}

const char* limits_name(RoutedLimits limits) {
  return limits == RoutedLimits::section_pulls ? "section_pulls" : "motor_travel";
}

void construct(PyArm* self, nb::sequence sections, nb::handle joint_offsets, nb::handle base, const std::string& model,
               bool routed, const std::string& name, const std::string& limits) {
  const std::size_t count = nb::len(sections);
  if (count == 0) throw nb::value_error("sections: an arm needs at least one section");
  ArmSpec spec = spec_of(count, joint_offsets, base);
  spec.routed_limits = routed_limits_of(limits);
  nb::handle first = sections[0];
  if (routed && !nb::isinstance<TendonPairsParameters<double>>(first)) {
    throw nb::value_error("routed=True: routing through proximal sections is for TendonPairsParameters sections");
  }
  SectionsOfAnyKind list;
  if (nb::isinstance<SectionParameters<double>>(first)) {
    list = sections_of<SectionParameters<double>>(sections, "SectionParameters");
  } else if (nb::isinstance<ExtensibleBendingParameters<double>>(first)) {
    list = sections_of<ExtensibleBendingParameters<double>>(sections, "ExtensibleBendingParameters");
  } else if (nb::isinstance<InextensibleBendingParameters<double>>(first)) {
    list = sections_of<InextensibleBendingParameters<double>>(sections, "InextensibleBendingParameters");
  } else if (nb::isinstance<TendonPairsParameters<double>>(first)) {
    list = sections_of<TendonPairsParameters<double>>(sections, "TendonPairsParameters");
  } else if (nb::isinstance<SegmentedSectionParameters<double>>(first)) {
    list = sections_of<SegmentedSectionParameters<double>>(sections, "SegmentedSectionParameters");
  } else {
    throw nb::type_error(("sections[0] is a " + nb::cast<std::string>(nb::handle(first.type()).attr("__name__")) +
                          ": expected SectionParameters, ExtensibleBendingParameters, InextensibleBendingParameters, "
                          "TendonPairsParameters or SegmentedSectionParameters")
                             .c_str());
  }
  new (self) PyArm(make_arm_object(std::move(list), spec, model, routed));
  self->name = name;
}

std::string repr(const PyArm& self) {
  const AnyArm& arm = *self.impl;
  std::ostringstream s;
  const bool section_pulls = self.routed_limits == RoutedLimits::section_pulls;
  s << "modalkin.Arm(kind='" << arm.kind() << "'" << (self.routed ? ", routed" : "")
    << (section_pulls ? ", limits='section_pulls'" : "") << ", model='" << arm.model() << "'";
  if (self.worst_element_error_percent >= 0) {
    s << " (worst element error " << std::setprecision(3) << self.worst_element_error_percent << " % over the limits"
      << (self.worst_element_error_percent > kAccurateElementErrorPercent ? ": beyond its accuracy" : "") << ")";
  }
  s << ", sections=" << arm.num_sections() << ", joints=" << arm.num_joints() << ")";
  return s.str();
}

// q (n,) or (M, n) times A^T row by row: each row mapped by A.
nb::object mapped(const PyArm& self, nb::handle q, const Eigen::MatrixXd& A, const char* what) {
  const InArray Q = joints_argument(*self.impl, q);
  const std::size_t rows = Q.ndim() == 2 ? Q.shape(0) : 1;
  const std::size_t n = static_cast<std::size_t>(self.impl->num_joints());
  OutArray out = Q.ndim() == 2 ? new_array({rows, n}) : new_array({n});
  for (std::size_t r = 0; r < rows; ++r) {
    const Eigen::VectorXd x = to_vector(Q, r);
    if (!x.allFinite()) throw nb::value_error((std::string(what) + ": q must be finite").c_str());
    Eigen::Map<Eigen::VectorXd>(out.data() + r * n, static_cast<Eigen::Index>(n)) = A * x;
  }
  return out.object();
}

nb::list sections_list(const PyArm& self) {
  nb::list out;
  std::visit(
      [&](const auto& list) {
        for (const auto& p : list) out.append(nb::cast(p));
      },
      self.sections);
  return out;
}

}  // namespace

void bind_arm(nb::module_& m) {
  const std::string array_like = kArrayLike, ndarray = kNDArray;
  const std::string xi_type = "float | " + array_like + " | None";
  nb::class_<PyArm>(m, "Arm",
                    "A multisection continuum arm: sections of one kind, each followed by a joint offset, on a base\n"
                    "mount, with one section model (chosen by name, model_names()). Lengths in metres, angles in\n"
                    "radians, poses as 4 x 4 homogeneous transforms in the base frame (the world, with a base mount).\n"
                    "xi in [0, num_sections] is the point along the arm (the paper's Table 2): None is the tip.")
      .def("__init__", &construct, "sections"_a, "joint_offsets"_a.none() = nb::none(), "base"_a.none() = nb::none(),
           "model"_a = "exact", "routed"_a = false, "name"_a = "", "limits"_a = "motor_travel",
           nb::sig(("def __init__(self, sections: Sequence[SectionParameters | ExtensibleBendingParameters | "
                    "InextensibleBendingParameters | TendonPairsParameters | SegmentedSectionParameters], "
                    "joint_offsets: " +
                    array_like + " | None = None, base: " + array_like +
                    " | None = None, model: str = 'exact', routed: bool = False, name: str = '', "
                    "limits: str = 'motor_travel') -> None")
                       .c_str()),
           "sections: one parameter object per section, all of one kind (the kind of the arm).\n"
           "joint_offsets: (N, 4, 4) rigid transforms, offset k after section k (None: identities).\n"
           "base: (4, 4) rigid transform of the arm's base in the world (None: the identity).\n"
           "model: 'exact' (the closed form, default), 'msf1' ... 'msf15' (the paper's truncated MSFs: 'msf11'\n"
           "is the paper's), 'msf38' (full precision), 'cp' (the curve-parametric baseline). A truncated model\n"
           "whose elements miss 1 % of their range somewhere in the feasible set warns (UserWarning) here;\n"
           "model_accuracy() and select_order() say by how much and which order would do.\n"
           "routed: TendonPairs sections only: tendons routed through the proximal sections, the joint\n"
           "variables being motor pulls (m).\n"
           "name: what the arm is called, free text (an arm file's \"name\"); save, to_dict and pickling keep it.\n"
           "limits: a routed arm's, what each section's max_pull bounds: 'motor_travel' (each of its motors'\n"
           "travel, a box), or 'section_pulls' (the section's own pulls, its bend, whatever the proximal\n"
           "sections draw on its tendons; a parallelotope in motor space, solved in the sections' pulls).\n"
           "Raises ValueError naming the section and field of an invalid parameter, or an offset that is\n"
           "not a rigid transform; TypeError for sections of mixed kinds.")
      .def("pose", &pose, "q"_a, "xi"_a.none() = nb::none(), "frame"_a = JointFrame::after_offset, nb::kw_only(),
           "threads"_a = 1, "invalid"_a = "raise", "out"_a.none() = nb::none(),
           nb::sig(("def pose(self, q: " + array_like + ", xi: " + xi_type +
                    " = None, frame: JointFrame = modalkin._modalkin.JointFrame.after_offset, *, threads: int = 1, "
                    "invalid: str = 'raise', "
                    "out: numpy.typing.NDArray[numpy.float64] | None = None) -> " +
                    ndarray)
                       .c_str()),
           "The pose at xi: q of shape (n,) gives (4, 4); a batch q of shape (M, n) gives (M, 4, 4), with\n"
           "xi one number or one per row (M,), computed by the C++ batch functions with the GIL released on\n"
           "`threads` threads (0: one per hardware thread).\n"
           "Raises ValueError for a non-finite q or xi, or xi outside [0, N], naming the entry; for a batch,\n"
           "invalid='nan' gives NaN rows instead. out: a C-contiguous float64 array of the result's shape to\n"
           "write into (and return): no allocation per call, for loops at a controller's rate.")
      .def("jacobian", &jacobian, "q"_a, "xi"_a.none() = nb::none(), "frame"_a = JointFrame::after_offset,
           nb::kw_only(), "with_pose"_a = false, "threads"_a = 1, "invalid"_a = "raise", "out"_a.none() = nb::none(),
           nb::sig(("def jacobian(self, q: " + array_like + ", xi: " + xi_type +
                    " = None, frame: JointFrame = modalkin._modalkin.JointFrame.after_offset, *, with_pose: bool = "
                    "False, threads: int = 1, "
                    "invalid: str = 'raise', out: numpy.typing.NDArray[numpy.float64] | None = None) -> " +
                    ndarray + " | tuple[" + ndarray + ", " + ndarray + "]")
                       .c_str()),
           "The geometric Jacobian at xi, (6, n): linear velocity (m per unit of q) on top, angular (rad per\n"
           "unit) below, in the base frame; columns of sections beyond xi are zero. A batch q (M, n) gives\n"
           "(M, 6, n). with_pose=True returns (J, T) with the pose(s) too. Errors and out as pose().")
      .def("backbone", &backbone, "q"_a, "count"_a = 32, nb::kw_only(), "invalid"_a = "raise",
           nb::sig(
               ("def backbone(self, q: " + array_like + ", count: int = 32, *, invalid: str = 'raise') -> " + ndarray)
                   .c_str()),
           "Frames at `count` points evenly spaced in xi over [0, N], (count, 4, 4); at integer xi, after the\n"
           "joint offset. A batch q (M, n) gives (M, count, 4, 4).")
      .def("estimate_shape", &arm_estimate_shape, "frames"_a.none() = nb::none(), nb::kw_only(),
           "frame_xi"_a.none() = nb::none(), "frame_offsets"_a.none() = nb::none(), "points"_a.none() = nb::none(),
           "point_xi"_a.none() = nb::none(), "point_offsets"_a.none() = nb::none(),
           "world_from_tracker"_a.none() = nb::none(), "previous"_a.none() = nb::none(), "position_sigma"_a = 2e-4,
           "rotation_sigma"_a = 0.2 * 3.14159265358979323846 / 180, "max_residual"_a = 3.0, "max_iterations"_a = 60,
           "check"_a = "raise",
           nb::sig(("def estimate_shape(self, frames: " + array_like + " | None = None, *, frame_xi: " + array_like +
                    " | None = None, frame_offsets: " + array_like + " | None = None, points: " + array_like +
                    " | None = None, point_xi: " + array_like + " | None = None, point_offsets: " + array_like +
                    " | None = None, world_from_tracker: " + array_like + " | None = None, previous: " + array_like +
                    " | ShapeEstimate | None = None, position_sigma: float = 0.0002, rotation_sigma: float = "
                    "0.003490658503988659, max_residual: float = 3.0, max_iterations: int = 60, check: str = "
                    "'raise') -> ShapeEstimate")
                       .c_str()),
           "Shape sensing (docs/sensing.md): the joints that explain a tracker's markers best, read through\n"
           "this arm's own model with its base mount, joint offsets and every earlier section taken into\n"
           "account, a kind of fixed length read with its length held.\n"
           "frames: (K, 4, 4) tracked rigid bodies, in the tracker's frame; frame_xi (K,) where on the arm\n"
           "each sits (at an integer k: section k's tip, before its joint offset; None: the section tips\n"
           "1 ... N, for K = N); frame_offsets (K, 4, 4): each body's frame in the arm's frame there (None:\n"
           "the same frame). points: (P, 3) single markers, m; point_xi (P,) where each sits; point_offsets\n"
           "(P, 3) its place in the arm's frame there (three on a tip disc read the section as well as a\n"
           "frame). world_from_tracker (4, 4): the tracker's frame in the world the arm's base is given in.\n"
           "previous: the last estimate (or its q) in a time series: bends past 180 degrees follow by\n"
           "continuity. position_sigma (m) and rotation_sigma (rad): the tracker's noise, one sigma.\n"
           "Returns a ShapeEstimate. One that is not ok (poor_fit: residual_rms above max_residual noise\n"
           "sigmas; ambiguous; unobservable; not_converged) raises ShapeFitError (check='raise', holding\n"
           "the estimate), warns RuntimeWarning ('warn') or is returned as it is ('none'). ValueError for\n"
           "input that cannot be used: a frame not rigid, an xi off the arm, a non-finite entry.")
      .def("calibrate", &arm_calibrate, "commands"_a, "frames"_a.none() = nb::none(), nb::kw_only(),
           "frame_xi"_a.none() = nb::none(), "frame_offsets"_a.none() = nb::none(), "points"_a.none() = nb::none(),
           "point_xi"_a.none() = nb::none(), "point_offsets"_a.none() = nb::none(),
           "world_from_tracker"_a.none() = nb::none(), "fit"_a.none() = nb::none(), "fixed"_a.none() = nb::none(),
           "position_sigma"_a = 2e-4, "rotation_sigma"_a = 0.2 * 3.14159265358979323846 / 180, "huber"_a = 2.0,
           "outlier"_a = 4.0, "reject_outliers"_a = true, "max_residual"_a = 1.5, "max_iterations"_a = 100,
           "check"_a = "raise",
           nb::sig(("def calibrate(self, commands: " + array_like + ", frames: " + array_like +
                    " | None = None, *, frame_xi: " + array_like + " | None = None, frame_offsets: " + array_like +
                    " | None = None, points: " + array_like + " | None = None, point_xi: " + array_like +
                    " | None = None, point_offsets: " + array_like +
                    " | None = None, world_from_tracker: " + array_like +
                    " | None = None, fit: collections.abc.Sequence[str] | None = None, fixed: "
                    "collections.abc.Sequence[str] | None = None, position_sigma: float = 0.0002, rotation_sigma: "
                    "float = 0.003490658503988659, huber: float = 2.0, outlier: float = 4.0, reject_outliers: bool = "
                    "True, max_residual: float = 1.5, max_iterations: int = 100, check: str = 'raise') -> Calibration")
                       .c_str()),
           "Calibration (docs/calibration.md): this arm's parameters (its sections' lengths and radii, base\n"
           "mount, joint offsets, actuator zeros) fitted to recorded samples by Levenberg-Marquardt on the\n"
           "residuals whitened by the tracker's noise, Huber's loss and outlier rejection, with parameter\n"
           "Jacobians by AutoDiff; the fit runs on the exact model, the arm returned is in this arm's.\n"
           "commands (S, n): the joints sent at each sample (a routed arm's motors). frames (S, K, 4, 4):\n"
           "what the tracker saw at each, in its frame, at frame_xi (K,) (None: the section tips, for K = N)\n"
           "with frame_offsets (K, 4, 4); points (S, P, 3) at point_xi (P,) with point_offsets (P, 3); a NaN\n"
           "entry marks one not seen in that sample. world_from_tracker (4, 4). fit: the groups to fit, of\n"
           "'geometry', 'base_mount', 'joint_offsets', 'tool_offset', 'actuator_zeros' (None: all but the\n"
           "tool offset); fixed: parameter names held nominal. huber: Huber's threshold per observation, in\n"
           "noise sigmas (0: least squares); outlier: the threshold past which an observation is set aside.\n"
           "Returns a Calibration. One that is not ok (poor_fit: residual_rms above max_residual;\n"
           "not_converged) raises CalibrationError (check='raise', holding it), warns RuntimeWarning ('warn')\n"
           "or is returned as it is ('none'). ValueError for input that cannot be used.")
      .def(
          "tip_pose",
          [](const PyArm& self, nb::handle q) {
            return pose(self, q, nb::none(), JointFrame::after_offset, 1, "raise", nb::none());
          },
          "q"_a, nb::sig(("def tip_pose(self, q: " + array_like + ") -> " + ndarray).c_str()),
          "pose(q) at the tip, xi = N (after the last joint offset: a tool offset).")
      .def("within_limits", &within_limits, "q"_a,
           nb::sig(
               ("def within_limits(self, q: " + array_like + ") -> bool | numpy.typing.NDArray[numpy.bool_]").c_str()),
           "True when q (n,) is finite and within every section's feasible set; a bool array for (M, n).")
      .def("project_to_limits", &project_to_limits, "q"_a,
           nb::sig(("def project_to_limits(self, q: " + array_like + ") -> " + ndarray).c_str()),
           "q moved to the nearest feasible point of each section (a new array of q's shape); with\n"
           "limits='section_pulls', each section's own pulls clamped and the motors following.")
      .def(
          "zero_joints", [](const PyArm& self) { return from_vector(Eigen::VectorXd::Zero(self.impl->num_joints())); },
          nb::sig(("def zero_joints(self) -> " + ndarray).c_str()), "q = 0, shape (n,).")
      .def_prop_ro(
          "kind", [](const PyArm& self) { return std::string(self.impl->kind()); },
          "The section kind: 'extensors', 'extensible_bending', 'inextensible_bending', 'tendon_pairs',\n"
          "'segmented_extensors'.")
      .def_prop_ro(
          "routed", [](const PyArm& self) { return self.routed; },
          "True for tendon-pair sections commanded by motors routed through the proximal sections.")
      .def_prop_ro(
          "limits",
          [](const PyArm& self) {
            return self.routed ? nb::object(nb::str(limits_name(self.routed_limits))) : nb::none();
          },
          nb::sig("def limits(self) -> str | None"),
          "A routed arm's limits, 'motor_travel' or 'section_pulls' (Arm's `limits`); None for a chain.")
      .def_prop_ro(
          "motor_map", [](const PyArm& self) { return from_matrix(self.impl->motor_map()); },
          nb::sig(("def motor_map(self) -> " + ndarray).c_str()),
          "(n, n): a routed arm's motor pulls from its sections' own, mu = M d (unit lower-triangular: a\n"
          "distal tendon runs through the proximal sections); the identity for any other arm.")
      .def(
          "section_joints",
          [](const PyArm& self, nb::handle q) {
            return mapped(self, q, self.impl->chain_joint_map(), "section_joints");
          },
          "q"_a, nb::sig(("def section_joints(self, q: " + array_like + ") -> " + ndarray).c_str()),
          "The sections' own joints d = M^-1 q of joints q, (n,) or (M, n): for a routed arm its motor pulls\n"
          "mapped to each section's tendon pulls (what Dynamics and the section kind see); q itself otherwise.")
      .def(
          "motor_joints",
          [](const PyArm& self, nb::handle d) { return mapped(self, d, self.impl->motor_map(), "motor_joints"); },
          "d"_a, nb::sig(("def motor_joints(self, d: " + array_like + ") -> " + ndarray).c_str()),
          "The arm's joints q = M d of its sections' own joints d, (n,) or (M, n): section_joints' inverse.")
      .def_prop_ro(
          "model", [](const PyArm& self) { return self.impl->model(); }, "The section model's name.")
      .def_rw("name", &PyArm::name, "What the arm is called, free text (an arm file's \"name\"; \"\" for none).")
      .def_prop_ro(
          "num_sections", [](const PyArm& self) { return self.impl->num_sections(); }, "N.")
      .def_prop_ro(
          "num_joints", [](const PyArm& self) { return self.impl->num_joints(); }, "n = dof * N.")
      .def_prop_ro(
          "dof", [](const PyArm& self) { return self.impl->dof(); }, "Joint variables per section.")
      .def_prop_ro(
          "box_limits", [](const PyArm& self) { return self.impl->box_limits(); },
          "True when the feasible set is the box [lower_limits, upper_limits] (else a disk of bending, or\n"
          "a routed arm's section pulls, inside it).")
      .def_prop_ro(
          "joint_names",
          [](const PyArm& self) {
            std::vector<std::string> names;
            for (int j = 0; j < self.impl->num_joints(); ++j) names.push_back(self.impl->joint_name(j));
            return names;
          },
          "What each joint variable is, e.g. 'section 2 actuator 1'.")
      .def_prop_ro(
          "lower_limits", [](const PyArm& self) { return from_vector(self.impl->lower_limits()); },
          nb::sig(("def lower_limits(self) -> " + ndarray).c_str()), "The box bounding the feasible set, (n,).")
      .def_prop_ro(
          "upper_limits", [](const PyArm& self) { return from_vector(self.impl->upper_limits()); },
          nb::sig(("def upper_limits(self) -> " + ndarray).c_str()), "The box bounding the feasible set, (n,).")
      .def_prop_ro(
          "joint_offsets",
          [](const PyArm& self) {
            const std::size_t N = static_cast<std::size_t>(self.impl->num_sections());
            OutArray out = new_array({N, 4, 4});
            for (std::size_t k = 0; k < N; ++k) {
              const Eigen::Matrix4d T = self.impl->joint_offset(static_cast<int>(k)).matrix();
              for (int i = 0; i < 4; ++i)
                for (int c = 0; c < 4; ++c) out.data()[16 * k + 4 * i + c] = T(i, c);
            }
            return out.object();
          },
          nb::sig(("def joint_offsets(self) -> " + ndarray).c_str()), "(N, 4, 4): offset k follows section k.")
      .def_prop_ro(
          "base", [](const PyArm& self) { return from_transform(self.impl->base()); },
          nb::sig(("def base(self) -> " + ndarray).c_str()), "(4, 4): the base mount.")
      .def_prop_ro("sections", &sections_list, "The sections' parameters (copies).")
      .def_static(
          "load", [](nb::handle path) { return load_arm_file(path, false); }, "path"_a,
          nb::sig("def load(path: str | os.PathLike[str]) -> Arm"),
          "The arm an arm file describes (docs/arm_file.md; its physics, if any, are Dynamics.load's).\n"
          "Raises ArmFileError (a ValueError) naming the file, line and field of what is wrong.")
      .def_static(
          "from_dict", [](nb::handle description) { return arm_from_dict(description, false); }, "description"_a,
          nb::sig("def from_dict(description: dict[str, typing.Any]) -> Arm"),
          "The arm of an arm file's content as a dict (json.load's, or to_dict()'s); errors as load().")
      .def(
          "save", [](nb::handle self, nb::handle path) { save_arm_file(self, path); }, "path"_a,
          nb::sig("def save(self, path: str | os.PathLike[str]) -> None"),
          "Writes the arm file of this arm (SI units): Arm.load reads back the same arm to the last bit.")
      .def(
          "to_dict", [](nb::handle self) { return arm_to_dict(self); },
          nb::sig("def to_dict(self) -> dict[str, typing.Any]"), "What save() writes, as a dict.")
      .def("__reduce__",
           [](const PyArm& self) {  // pickle (multiprocessing): rebuilt from its description
             const nb::object arm = nb::cast(self, nb::rv_policy::reference);
             return nb::make_tuple(
                 nb::type<PyArm>(),
                 nb::make_tuple(sections_list(self), arm.attr("joint_offsets"), arm.attr("base"), self.impl->model(),
                                self.routed, self.name, limits_name(self.routed_limits)));
           })
      .def(
          "model_accuracy", [](const PyArm& self, int grid) { return self.impl->model_accuracy(check_grid(grid)); },
          "grid"_a = 15,
          "The arm's model against the exact one over its feasible set (its own joints, motors for a routed\n"
          "arm), on `grid` points per axis: one SectionAccuracy per section. Milliseconds: call it at set-up.")
      .def("__repr__", &repr);

  nb::class_<SectionAccuracy>(m, "SectionAccuracy", "How good a section's model is over the arm's feasible set.")
      .def_ro("max_bend_degrees", &SectionAccuracy::max_bend_degrees, "largest bend within the limits, degrees")
      .def_ro("element_error_percent", &SectionAccuracy::element_error_percent,
              "worst of the nine elements, in percent of each element's range (Table 1's measure)")
      .def_ro("rotation_defect", &SectionAccuracy::rotation_defect, "max |R^T R - I| (0 for an orthonormal model)")
      .def_ro("tip_position_error", &SectionAccuracy::tip_position_error, "m: worst |p_model - p_exact| at the tip")
      .def("__repr__", [](const SectionAccuracy& a) {
        std::ostringstream s;
        s << std::setprecision(4) << "SectionAccuracy(max_bend_degrees=" << a.max_bend_degrees
          << ", element_error_percent=" << a.element_error_percent << ", rotation_defect=" << a.rotation_defect
          << ", tip_position_error=" << a.tip_position_error << ")";
        return s.str();
      });

  m.def(
      "select_order",
      [](const PyArm& arm, double max_error_percent, int grid) {
        if (!(max_error_percent > 0)) throw nb::value_error("max_error_percent must be > 0");
        return arm.impl->select_order(max_error_percent, check_grid(grid));
      },
      "arm"_a, "max_error_percent"_a = 1.0, "grid"_a = 15,
      "The smallest MSF order (1 to 15) whose elements stay within max_error_percent of their range over\n"
      "the arm's feasible set, every section; the full-precision order (38) when none does.");

  m.def(
      "prototype_arm",
      [](const std::string& model, int sections, double joint_offset_angle) {
        if (sections < 1 || sections > 1000) {
          throw nb::value_error(
              ("prototype_arm: sections = " + std::to_string(sections) + ": expected 1 to 1000").c_str());
        }
        ArmSpec spec;
        spec.joint_offsets.assign(static_cast<std::size_t>(sections),
                                  paper::prototype_joint_offset<double>(joint_offset_angle));
        const std::vector<SectionParameters<double>> s(static_cast<std::size_t>(sections),
                                                       paper::prototype_section<double>());
        PyArm arm{make_extensors_arm(model, s, spec), s, false};
        check_model_accuracy(arm);
        return arm;
      },
      "model"_a = "msf11", "sections"_a = 3, "joint_offset_angle"_a = paper::kPrototypeJointOffsetAngle,
      "The paper's prototype (section 5): identical extensor sections, L0 = 0.15 m, r = 0.0125 m,\n"
      "actuators l in [0, 0.06] m, each section followed by Rz(joint_offset_angle) (eq. 22: pi/3 rad).\n"
      "sections=4 is the whole-arm manipulation arm of section 5.5.");

  m.def("model_names", &model_names, "The section models this module was compiled with, by name.");
}

}  // namespace modalkin::python
