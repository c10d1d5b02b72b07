// The solvers: solve_position, solve_pose, solve_orientation, solve_aim, each for one target or a batch
// of M, with the C++ options as keyword arguments and results that keep the best point found.
//
// Invalid options raise ValueError (they are the caller's mistake, the same for every row); a target
// or start that is not finite is the solve's status invalid_input, row by row, as in C++.
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include <nanobind/stl/string.h>

#include "core/arrays.hpp"
#include "bindings.hpp"
#include "dynamics/dynamics_object.hpp"

namespace modalkin::python {

using namespace nb::literals;

namespace {

constexpr const char* kArrayLike = "numpy.typing.ArrayLike";

struct PySolveResult {
  Eigen::VectorXd q;
  SolveStatus status = SolveStatus::invalid_input;
  double position_error = INFINITY;
  double orientation_error = INFINITY;
  int iterations = 0;
  int restarts = 0;
  double seconds = 0;
  std::string detail;
};

PySolveResult to_python(const Result& r) {
  return {r.q, r.status, r.position_error, r.orientation_error, r.iterations, r.restarts, r.seconds, r.detail};
}

// The rows of a batch solve, as numpy arrays.
struct PyBatchSolveResult {
  nb::object q, status, position_error, orientation_error, iterations, restarts;
  std::size_t size = 0;
  std::vector<const char*> details;  // static strings, as SolveResult::detail
};

template <class T>
struct Column {
  OutArray array;
  Column(std::size_t rows, DType dtype) : array(new_array({rows}, dtype)) {}
  T& operator[](std::size_t r) const noexcept { return array.data_as<T>()[r]; }
};

struct BatchColumns {
  explicit BatchColumns(std::size_t M)
      : status(M, DType::uint8),
        position_error(M, DType::float64),
        orientation_error(M, DType::float64),
        iterations(M, DType::int32),
        restarts(M, DType::int32),
        details(M, "") {}
  Column<std::uint8_t> status;
  Column<double> position_error, orientation_error;
  Column<std::int32_t> iterations, restarts;
  std::vector<const char*> details;
  void set(std::size_t r, const Result& result) noexcept {
    details[r] = result.detail;
    status[r] = static_cast<std::uint8_t>(result.status);
    position_error[r] = result.position_error;
    orientation_error[r] = result.orientation_error;
    iterations[r] = result.iterations;
    restarts[r] = result.restarts;
  }
  PyBatchSolveResult finish(OutArray q, std::size_t M) {
    return {q.object(),
            status.array.object(),
            position_error.array.object(),
            orientation_error.array.object(),
            iterations.array.object(),
            restarts.array.object(),
            M,
            std::move(details)};
  }
};

// The start: None (q = 0, clamped into the limits by the solver), one (n,) for every row, or (M, n).
// A batch row as a SolveResult without q (BatchColumns takes q from the batch's array).
Result to_result(const BatchSolution& s) {
  Result result;
  result.status = s.status;
  result.position_error = s.position_error;
  result.orientation_error = s.orientation_error;
  result.iterations = s.iterations;
  result.restarts = s.restarts;
  result.detail = s.detail;
  return result;
}

struct Starts {
  InArray array;
  Eigen::VectorXd zero;
  BatchArray<const double> rows;
  Eigen::VectorXd row(std::size_t r, int n) const {
    Eigen::VectorXd q(n);
    for (int j = 0; j < n; ++j) q[j] = rows(r, static_cast<std::size_t>(j));
    return q;
  }
};

Starts starts(const AnyArm& arm, nb::handle q0, std::size_t M, bool batch) {
  Starts s;
  const long n = arm.num_joints();
  s.zero = Eigen::VectorXd::Zero(n);
  if (q0.is_none()) {
    s.rows = {s.zero.data(), 0, 1};
    return s;
  }
  s.array = as_float64(q0, "q0");
  if (batch && s.array.ndim() == 2) {
    require_shape(s.array, "q0", {static_cast<long>(M), n});
  } else {
    require_shape(s.array, "q0", {n});
  }
  s.rows = batch_rows(s.array);
  return s;
}

double xi_option(nb::handle xi) {
  if (xi.is_none()) return -1.0;
  double value;
  if (nb::isinstance<nb::bool_>(xi) || !nb::try_cast(xi, value, true))
    throw nb::type_error("xi must be a number or None (the tip)");
  if (!(value >= 0)) {
    throw nb::value_error(("xi = " + std::to_string(value) +
                           ": expected a point along the arm, 0 <= xi <= N "
                           "(or None for the tip)")
                              .c_str());
  }
  return value;
}

void check(const char* invalid) {
  if (invalid != nullptr) throw nb::value_error(invalid);
}

// Targets: (d,) for one, (M, d) for a batch; returns true for a batch.
bool targets(const InArray& a, const char* name, long d) {
  if (a.ndim() == 2) {
    require_shape(a, name, {-1, d});
    return true;
  }
  require_shape(a, name, {d});
  return false;
}

nb::object solve_position(const PyArm& self, nb::handle target, nb::handle q0, double tolerance, int max_iterations,
                          double gain, PositionMethod method, double max_step, int restarts, double max_time,
                          nb::handle xi, JointFrame frame, int threads) {
  const AnyArm& arm = *self.impl;
  PositionOptions options;
  options.tolerance = tolerance;
  options.max_iterations = max_iterations;
  options.gain = gain;
  options.method = method;
  options.max_step = max_step;
  options.restarts = restarts;
  options.max_time = max_time;
  options.xi = xi_option(xi);
  options.frame = frame;
  check(option_error(options));
  if (options.xi > arm.num_sections()) throw nb::value_error("xi must be <= the section count");
  const InArray T = as_float64(target, "target");
  const bool batch = targets(T, "target", 3);
  const std::size_t M = batch ? T.shape(0) : 1;
  const Starts start = starts(arm, q0, M, batch);
  if (!batch) return nb::cast(to_python(arm.solve_position(to_vector3(T), start.row(0, arm.num_joints()), options)));
  Workers* workers = thread_pool(threads);
  const std::size_t n = static_cast<std::size_t>(arm.num_joints());
  OutArray Q = new_array({M, n});
  std::vector<BatchSolution> solutions(M);
  {
    nb::gil_scoped_release released;
    arm.batch_solve_position(workers, batch_rows(T), M, start.rows, Q.data(), solutions.data(), options);
  }
  BatchColumns columns(M);
  for (std::size_t r = 0; r < M; ++r) columns.set(r, to_result(solutions[r]));
  return nb::cast(columns.finish(Q, M));
}

PySolveResult solve_position_least_effort(const PyDynamics& dyn, nb::handle target, nb::handle q0, int starts_count,
                                          int max_evaluations, double tolerance, int restarts, nb::handle xi) {
  const PyArm& given = nb::cast<const PyArm&>(dyn.arm);
  const AnyArm& arm = *given.impl;
  LeastEffortOptions options;
  options.starts = starts_count;
  options.max_evaluations = max_evaluations;
  options.position.tolerance = tolerance;
  options.position.restarts = restarts;
  options.position.xi = xi_option(xi);
  check(option_error(options.position));
  if (options.starts < 1) throw nb::value_error("starts must be >= 1");
  if (options.max_evaluations < 1) throw nb::value_error("max_evaluations must be >= 1");
  if (options.position.xi > arm.num_sections()) throw nb::value_error("xi must be <= the section count");
  if (!arm.box_limits() && !given.routed) {  // a routed arm's section pulls are its chain's box
    throw nb::value_error(("solve_position_least_effort: box-limited kinds only, not " + std::string(arm.kind()) +
                           " (a bending disk is not a box)")
                              .c_str());
  }
  const InArray T = as_float64(target, "target");
  require_shape(T, "target", {3});
  const Starts start = starts(arm, q0, 1, false);
  const Eigen::Vector3d p = to_vector3(T);
  const Eigen::VectorXd x0 = start.row(0, arm.num_joints());
  SolveResult<Eigen::VectorXd, double> r;
  {
    nb::gil_scoped_release released;
    r = dyn.impl->solve_position_least_effort(p, x0, options, given.routed, given.routed_limits);
  }
  return to_python(r);
}

// The pose solvers' shared body: one task, targets as position rows and rotation rows.
nb::object solve_pose_task(const AnyArm& arm, PoseTask task, const InArray* position, const InArray* rotation,
                           std::size_t M, bool batch, nb::handle q0, const PoseOptions& options, int threads) {
  check(option_error(options));
  if (options.xi > arm.num_sections()) throw nb::value_error("xi must be <= the section count");
  const Starts start = starts(arm, q0, M, batch);
  const auto target_position = [&](std::size_t r) {
    return position != nullptr ? to_vector3(*position, position->ndim() == 2 ? r : 0) : Eigen::Vector3d::Zero().eval();
  };
  const auto target_rotation = [&](std::size_t r) {
    return rotation != nullptr ? to_matrix3(*rotation, rotation->ndim() == 3 ? r : 0)
                               : Eigen::Matrix3d::Identity().eval();
  };
  const int n = arm.num_joints();
  if (!batch) {
    return nb::cast(to_python(arm.solve_pose(task, target_position(0), target_rotation(0), start.row(0, n), options)));
  }
  // Read every target while the GIL is held; the C++ batch solve then runs without it.
  std::vector<double> positions(3 * M), rotations(9 * M);
  for (std::size_t r = 0; r < M; ++r) {
    const Eigen::Vector3d p = target_position(r);
    const Eigen::Matrix3d R = target_rotation(r);
    for (std::size_t i = 0; i < 3; ++i) {
      positions[3 * r + i] = p[static_cast<Eigen::Index>(i)];
      for (std::size_t c = 0; c < 3; ++c)
        rotations[9 * r + 3 * i + c] = R(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(c));
    }
  }
  Workers* workers = thread_pool(threads);
  OutArray Q = new_array({M, static_cast<std::size_t>(n)});
  std::vector<BatchSolution> solutions(M);
  {
    nb::gil_scoped_release released;
    arm.batch_solve_pose(workers, task, BatchArray<const double>::rows(positions.data(), 3),
                         BatchArray<const double>::rows(rotations.data(), 9), M, start.rows, Q.data(), solutions.data(),
                         options);
  }
  BatchColumns columns(M);
  for (std::size_t r = 0; r < M; ++r) columns.set(r, to_result(solutions[r]));
  return nb::cast(columns.finish(Q, M));
}

PoseOptions pose_options(double position_tolerance, double orientation_tolerance, double orientation_weight,
                         PoseAlgorithm algorithm, int max_evaluations, int lm_iterations, double max_time, int restarts,
                         nb::handle xi, JointFrame frame) {
  PoseOptions o;
  o.position_tolerance = position_tolerance;
  o.orientation_tolerance = orientation_tolerance;
  o.orientation_weight = orientation_weight;
  o.algorithm = algorithm;
  o.max_evaluations = max_evaluations;
  o.lm_iterations = lm_iterations;
  o.max_time = max_time;
  o.restarts = restarts;
  o.xi = xi_option(xi);
  o.frame = frame;
  return o;
}

// A rotation argument: (3, 3) for every row, or (M, 3, 3) for a batch of M.
void require_rotations(const InArray& R, const char* name, bool batch, std::size_t M) {
  if (R.ndim() == 3) {
    if (!batch && R.shape(0) != 1) require_shape(R, name, {3, 3});
    require_shape(R, name, {static_cast<long>(batch ? M : 1), 3, 3});
  } else {
    require_shape(R, name, {3, 3});
  }
}

std::string repr(const PySolveResult& r) {
  std::ostringstream s;
  s.precision(3);
  s << "SolveResult(status=" << to_string(r.status) << ", position_error=" << r.position_error
    << " m, orientation_error=" << r.orientation_error << " rad, iterations=" << r.iterations
    << ", restarts=" << r.restarts;
  if (!r.detail.empty()) s << ", detail='" << r.detail << "'";
  s << ")";
  return s.str();
}

}  // namespace

void bind_solvers(nb::module_& m) {
  const std::string array_like = kArrayLike, ndarray = "numpy.typing.NDArray[numpy.float64]";
  nb::class_<PySolveResult>(m, "SolveResult",
                            "The best point a solver found, whatever the status: q is always within the limits.")
      .def_prop_ro(
          "q", [](const PySolveResult& r) { return from_vector(r.q); }, nb::sig(("def q(self) -> " + ndarray).c_str()),
          "(n,): the joint variables")
      .def_ro("status", &PySolveResult::status, "How the solve ended (SolveStatus).")
      .def_ro("position_error", &PySolveResult::position_error, "m: |p(q) - target| (0 when not asked for)")
      .def_ro("orientation_error", &PySolveResult::orientation_error,
              "rad: angle of R_target^T R(q) (0 when not asked for)")
      .def_ro("iterations", &PySolveResult::iterations, "over all attempts")
      .def_ro("restarts", &PySolveResult::restarts, "attempts after the first")
      .def_ro("seconds", &PySolveResult::seconds, "wall time the solve took, s (0 for a batch row)")
      .def_ro("detail", &PySolveResult::detail, "unless converged: why the solve ended, or the input at fault")
      .def_prop_ro(
          "ok", [](const PySolveResult& r) { return r.status == SolveStatus::converged; }, "status == converged")
      .def("__bool__", [](const PySolveResult& r) { return r.status == SolveStatus::converged; })
      .def("__repr__", &repr);

  nb::class_<PyBatchSolveResult>(m, "BatchSolveResult", "The rows of a batch solve, as arrays over the leading axis M.")
      .def_prop_ro(
          "q", [](const PyBatchSolveResult& r) { return r.q; }, nb::sig(("def q(self) -> " + ndarray).c_str()),
          "(M, n): each row's best q, within the limits")
      .def_prop_ro(
          "status", [](const PyBatchSolveResult& r) { return r.status; },
          nb::sig("def status(self) -> numpy.typing.NDArray[numpy.uint8]"),
          "(M,) uint8: SolveStatus values (SolveStatus(int(s)) names one)")
      .def_prop_ro(
          "position_error", [](const PyBatchSolveResult& r) { return r.position_error; },
          nb::sig(("def position_error(self) -> " + ndarray).c_str()), "(M,), m")
      .def_prop_ro(
          "orientation_error", [](const PyBatchSolveResult& r) { return r.orientation_error; },
          nb::sig(("def orientation_error(self) -> " + ndarray).c_str()), "(M,), rad")
      .def_prop_ro(
          "iterations", [](const PyBatchSolveResult& r) { return r.iterations; },
          nb::sig("def iterations(self) -> numpy.typing.NDArray[numpy.int32]"), "(M,)")
      .def_prop_ro(
          "restarts", [](const PyBatchSolveResult& r) { return r.restarts; },
          nb::sig("def restarts(self) -> numpy.typing.NDArray[numpy.int32]"), "(M,)")
      .def_prop_ro(
          "detail",
          [](const PyBatchSolveResult& r) {
            nb::list out;
            for (const char* d : r.details) out.append(nb::str(d));
            return out;
          },
          nb::sig("def detail(self) -> list[str]"), "(M,) unless a row converged: why it ended, or its input at fault")
      .def_prop_ro(
          "ok",
          [](const PyBatchSolveResult& r) { return r.status.attr("__eq__")(static_cast<int>(SolveStatus::converged)); },
          nb::sig("def ok(self) -> numpy.typing.NDArray[numpy.bool_]"), "(M,) bool: status == converged")
      .def("__len__", [](const PyBatchSolveResult& r) { return r.size; })
      .def(
          "__getitem__",
          [](const PyBatchSolveResult& r, long i) {
            const long M = static_cast<long>(r.size);
            if (i < 0) i += M;
            if (i < 0 || i >= M) throw nb::index_error("BatchSolveResult index out of range");
            PySolveResult row;
            row.q = to_vector(as_float64(r.q, "q"), static_cast<std::size_t>(i));
            row.status = static_cast<SolveStatus>(nb::cast<int>(r.status[i]));
            row.position_error = nb::cast<double>(r.position_error[i]);
            row.orientation_error = nb::cast<double>(r.orientation_error[i]);
            row.iterations = nb::cast<int>(r.iterations[i]);
            row.restarts = nb::cast<int>(r.restarts[i]);
            row.detail = r.details[static_cast<std::size_t>(i)];
            return row;
          },
          "i"_a, "Row i as a SolveResult.")
      .def("__repr__", [](const PyBatchSolveResult& r) {
        std::ostringstream s;
        s << "BatchSolveResult(M=" << r.size;
        for (SolveStatus st : {SolveStatus::converged, SolveStatus::iteration_limit, SolveStatus::time_limit,
                               SolveStatus::search_exhausted, SolveStatus::unreachable, SolveStatus::invalid_input}) {
          const long count = nb::cast<long>(r.status.attr("__eq__")(static_cast<int>(st)).attr("sum")());
          if (count > 0) s << ", " << to_string(st) << "=" << count;
        }
        s << ")";
        return s.str();
      });

  const PositionOptions po;
  m.def("solve_position", &solve_position, "arm"_a, "target"_a, "q0"_a.none() = nb::none(), nb::kw_only(),
        "tolerance"_a = po.tolerance, "max_iterations"_a = po.max_iterations, "gain"_a = po.gain,
        "method"_a = po.method, "max_step"_a = po.max_step, "restarts"_a = po.restarts, "max_time"_a = po.max_time,
        "xi"_a.none() = nb::none(), "frame"_a = po.frame, "threads"_a = 1,
        nb::sig(
            ("def solve_position(arm: Arm, target: " + array_like + ", q0: " + array_like +
             " | None = None, *, tolerance: float = 1e-09, max_iterations: int = 100, gain: float = 1.0, "
             "method: PositionMethod = modalkin._modalkin.PositionMethod.damped_least_squares, max_step: float = 0.01, "
             "restarts: int = 8, max_time: float = float('inf'), xi: float | None = None, frame: JointFrame = "
             "modalkin._modalkin.JointFrame.after_offset, "
             "threads: int = 1) -> SolveResult | BatchSolveResult")
                .c_str()),
        "Position IK (Newton-Raphson within the limits): the point at xi (None: the tip) at target (m).\n"
        "target (3,) gives a SolveResult; (M, 3) a BatchSolveResult, solved by the C++ batch function on\n"
        "`threads` threads with the GIL released. q0: the start (n,), or (M, n) one per row; None is q = 0\n"
        "clamped into the limits. tolerance (m) on |p(q) - target|; max_step (m) per damped step; max_time (s)\n"
        "bounds the whole solve (checked every few iterations).");

  m.def("solve_position_least_effort", &solve_position_least_effort, "dynamics"_a, "target"_a,
        "q0"_a.none() = nb::none(), nb::kw_only(), "starts"_a = 8, "max_evaluations"_a = 400, "tolerance"_a = 1e-9,
        "restarts"_a = 8, "xi"_a.none() = nb::none(),
        nb::sig(("def solve_position_least_effort(dynamics: Dynamics, target: " + array_like + ", q0: " + array_like +
                 " | None = None, *, starts: int = 8, max_evaluations: int = 400, tolerance: float = 1e-09, restarts: "
                 "int = 8, xi: float | None = None) -> SolveResult")
                    .c_str()),
        "Position IK with the least holding effort: of the joints of the arm the Dynamics was built from\n"
        "(for a routed arm its motors, within its limits) that put the tip (or xi) at target, those held\n"
        "against gravity and elasticity with the least actuator force |f| (a routed tendon arm's: the norm\n"
        "of the least tendon tensions). SLSQP from `starts` reaching starts (solve_position's answers\n"
        "from q0, then Halton points), polished onto the target (tolerance, m). q0 and result.q are in\n"
        "that arm's joints, as solve_position's: dynamics.routed_arm.section_joints(result.q) is the\n"
        "dynamics' state. Box-limited kinds (ValueError for a bending disk). The GIL is released.");

  const PoseOptions pp;
  const std::string pose_kwargs =
      "*, position_tolerance: float = 1e-07, orientation_tolerance: float = 1e-06, orientation_weight: float = 0.1, "
      "algorithm: PoseAlgorithm = modalkin._modalkin.PoseAlgorithm.lbfgs, max_evaluations: int = 300, lm_iterations: "
      "int = 50, "
      "max_time: float = 0.05, "
      "restarts: int = 20, xi: float | None = None, frame: JointFrame = modalkin._modalkin.JointFrame.after_offset, "
      "threads: int = 1";
  const char* pose_doc_tail =
      "\nOptions: tolerances in m and rad; orientation_weight (m per rad) weighs a radian against a metre;\n"
      "each attempt runs lm_iterations of Levenberg-Marquardt, then NLopt's `algorithm` for up to\n"
      "max_evaluations; max_time (s) for the whole solve; restarts from deterministic Halton points. A batch (M "
      "targets) runs on `threads` threads with the GIL released and returns\n"
      "a BatchSolveResult.";

  m.def(
      "solve_pose",
      [=](const PyArm& self, nb::handle position, nb::handle rotation, nb::handle q0, double position_tolerance,
          double orientation_tolerance, double orientation_weight, PoseAlgorithm algorithm, int max_evaluations,
          int lm_iterations, double max_time, int restarts, nb::handle xi, JointFrame frame, int threads) {
        const PoseOptions o = pose_options(position_tolerance, orientation_tolerance, orientation_weight, algorithm,
                                           max_evaluations, lm_iterations, max_time, restarts, xi, frame);
        const InArray P = as_float64(position, "position");
        if (rotation.is_none()) {  // position is the target transform, (4, 4) or (M, 4, 4)
          if (P.ndim() == 3) {
            require_shape(P, "target", {-1, 4, 4});
          } else {
            require_shape(P, "target", {4, 4});
          }
          const bool batch = P.ndim() == 3;
          const std::size_t M = batch ? P.shape(0) : 1;
          // Rows 0-2 of each transform: the position is column 3, the rotation the 3 x 3 block.
          std::vector<double> p(3 * M), R(9 * M);
          for (std::size_t r = 0; r < M; ++r) {
            const Eigen::Isometry3d T = to_transform(P, r);
            for (int i = 0; i < 3; ++i) {
              p[3 * r + static_cast<std::size_t>(i)] = T(i, 3);
              for (int c = 0; c < 3; ++c) R[9 * r + static_cast<std::size_t>(3 * i + c)] = T(i, c);
            }
          }
          const InArray Pv = batch ? InArray::contiguous(p.data(), {M, 3}) : InArray::contiguous(p.data(), {3});
          const InArray Rv = batch ? InArray::contiguous(R.data(), {M, 3, 3}) : InArray::contiguous(R.data(), {3, 3});
          return solve_pose_task(*self.impl, PoseTask::pose, &Pv, &Rv, M, batch, q0, o, threads);
        }
        const bool batch = targets(P, "position", 3);
        const std::size_t M = batch ? P.shape(0) : 1;
        const InArray R = as_float64(rotation, "rotation");
        require_rotations(R, "rotation", batch, M);
        return solve_pose_task(*self.impl, PoseTask::pose, &P, &R, M, batch, q0, o, threads);
      },
      "arm"_a, "position"_a, "rotation"_a.none() = nb::none(), "q0"_a.none() = nb::none(), nb::kw_only(),
      "position_tolerance"_a = pp.position_tolerance, "orientation_tolerance"_a = pp.orientation_tolerance,
      "orientation_weight"_a = pp.orientation_weight, "algorithm"_a = pp.algorithm,
      "max_evaluations"_a = pp.max_evaluations, "lm_iterations"_a = pp.lm_iterations, "max_time"_a = pp.max_time,
      "restarts"_a = pp.restarts, "xi"_a.none() = nb::none(), "frame"_a = pp.frame, "threads"_a = 1,
      nb::sig(("def solve_pose(arm: Arm, position: " + array_like + ", rotation: " + array_like +
               " | None = None, q0: " + array_like + " | None = None, " + pose_kwargs +
               ") -> SolveResult | BatchSolveResult")
                  .c_str()),
      (std::string("Pose IK (NLopt, within the limits): the frame at xi at position (3,) m with rotation (3, 3);\n"
                   "or position a (4, 4) target transform and rotation None. Batches: (M, 3) positions with\n"
                   "(3, 3) or (M, 3, 3) rotations, or (M, 4, 4) transforms.") +
       pose_doc_tail)
          .c_str());

  m.def(
      "solve_orientation",
      [=](const PyArm& self, nb::handle rotation, nb::handle q0, double position_tolerance,
          double orientation_tolerance, double orientation_weight, PoseAlgorithm algorithm, int max_evaluations,
          int lm_iterations, double max_time, int restarts, nb::handle xi, JointFrame frame, int threads) {
        const PoseOptions o = pose_options(position_tolerance, orientation_tolerance, orientation_weight, algorithm,
                                           max_evaluations, lm_iterations, max_time, restarts, xi, frame);
        const InArray R = as_float64(rotation, "rotation");
        const bool batch = R.ndim() == 3;
        const std::size_t M = batch ? R.shape(0) : 1;
        require_rotations(R, "rotation", batch, M);
        return solve_pose_task(*self.impl, PoseTask::orientation, nullptr, &R, M, batch, q0, o, threads);
      },
      "arm"_a, "rotation"_a, "q0"_a.none() = nb::none(), nb::kw_only(), "position_tolerance"_a = pp.position_tolerance,
      "orientation_tolerance"_a = pp.orientation_tolerance, "orientation_weight"_a = pp.orientation_weight,
      "algorithm"_a = pp.algorithm, "max_evaluations"_a = pp.max_evaluations, "lm_iterations"_a = pp.lm_iterations,
      "max_time"_a = pp.max_time, "restarts"_a = pp.restarts, "xi"_a.none() = nb::none(), "frame"_a = pp.frame,
      "threads"_a = 1,
      nb::sig(("def solve_orientation(arm: Arm, rotation: " + array_like + ", q0: " + array_like + " | None = None, " +
               pose_kwargs + ") -> SolveResult | BatchSolveResult")
                  .c_str()),
      (std::string("Orientation IK: the frame at xi with rotation (3, 3), the position left free (section 5.4);\n"
                   "(M, 3, 3) for a batch.") +
       pose_doc_tail)
          .c_str());

  m.def(
      "solve_aim",
      [=](const PyArm& self, nb::handle position, nb::handle direction, nb::handle q0, double position_tolerance,
          double orientation_tolerance, double orientation_weight, PoseAlgorithm algorithm, int max_evaluations,
          int lm_iterations, double max_time, int restarts, nb::handle xi, JointFrame frame, int threads) {
        const PoseOptions o = pose_options(position_tolerance, orientation_tolerance, orientation_weight, algorithm,
                                           max_evaluations, lm_iterations, max_time, restarts, xi, frame);
        const InArray P = as_float64(position, "position");
        const bool batch = targets(P, "position", 3);
        const std::size_t M = batch ? P.shape(0) : 1;
        const InArray D = as_float64(direction, "direction");
        if (D.ndim() == 2) {
          require_shape(D, "direction", {static_cast<long>(M), 3});
        } else {
          require_shape(D, "direction", {3});
        }
        // The direction as the third column of a frame (what the C++ solve_aim builds): columns 0-1 unused.
        std::vector<double> R(9 * M, 0.0);
        for (std::size_t r = 0; r < M; ++r) {
          const Eigen::Vector3d d = to_vector3(D, D.ndim() == 2 ? r : 0);
          for (int i = 0; i < 3; ++i) R[9 * r + static_cast<std::size_t>(3 * i + 2)] = d[i];
        }
        const InArray Rv = batch ? InArray::contiguous(R.data(), {M, 3, 3}) : InArray::contiguous(R.data(), {3, 3});
        return solve_pose_task(*self.impl, PoseTask::aim, &P, &Rv, M, batch, q0, o, threads);
      },
      "arm"_a, "position"_a, "direction"_a, "q0"_a.none() = nb::none(), nb::kw_only(),
      "position_tolerance"_a = pp.position_tolerance, "orientation_tolerance"_a = pp.orientation_tolerance,
      "orientation_weight"_a = pp.orientation_weight, "algorithm"_a = pp.algorithm,
      "max_evaluations"_a = pp.max_evaluations, "lm_iterations"_a = pp.lm_iterations, "max_time"_a = pp.max_time,
      "restarts"_a = pp.restarts, "xi"_a.none() = nb::none(), "frame"_a = pp.frame, "threads"_a = 1,
      nb::sig(("def solve_aim(arm: Arm, position: " + array_like + ", direction: " + array_like +
               ", q0: " + array_like + " | None = None, " + pose_kwargs + ") -> SolveResult | BatchSolveResult")
                  .c_str()),
      (std::string("Aim IK: the frame at xi at position (3,) m with its z axis along direction (3,) (any\n"
                   "length > 0), the rotation about it free: a camera or a tool (section 5.5). (M, 3) for both in\n"
                   "a batch (or one direction for all).") +
       pose_doc_tail)
          .c_str());
}

}  // namespace modalkin::python
