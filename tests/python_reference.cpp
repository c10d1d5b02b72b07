// The C++ results the Python tests compare with (python/tests/test_cpp_reference.py): for arms of every
// kind, the prototype at its compile-time size among them, each arm's description, poses, Jacobians and
// solves at fixed configurations, as JSON on stdout (17 significant digits: every double exactly).
// With --scenarios: the paper's scenarios (modalkin/paper/scenarios.hpp) for python/modalkin/paper.py.
// With --dynamics: for arms of every kind with physical parameters (dynamics_arms.hpp), the dynamics'
// results at fixed states, statics, and rollouts (python/tests/test_dynamics_reference.py).
#include <cstdio>
#include <string>
#include <vector>

#include <random>

#include <modalkin/dynamics/dynamics.hpp>
#include <modalkin/ik/pose.hpp>
#include <modalkin/modalkin.hpp>
#include <modalkin/paper/prototype.hpp>
#include <modalkin/paper/scenarios.hpp>

#include "dynamics_arms.hpp"
#include "untimed.hpp"

namespace mk = modalkin;

namespace {

void print_numbers(const double* x, int n) {
  std::printf("[");
  for (int i = 0; i < n; ++i) std::printf("%s%.17g", i ? ", " : "", x[i]);
  std::printf("]");
}

template <class Matrix>
void print_rows(const Matrix& A) {  // row-major, as numpy's C order
  std::vector<double> v;
  for (Eigen::Index i = 0; i < A.rows(); ++i)
    for (Eigen::Index j = 0; j < A.cols(); ++j) v.push_back(A(i, j));
  print_numbers(v.data(), static_cast<int>(v.size()));
}

void print_fields(const mk::SectionParameters<double>& p) {
  std::printf("{\"rest_length\": %.17g, \"radius\": %.17g, \"l_min\": %.17g, \"l_max\": %.17g}", p.rest_length,
              p.radius, p.l_min, p.l_max);
}
void print_fields(const mk::ExtensibleBendingParameters<double>& p) {
  std::printf("{\"max_bend\": %.17g, \"min_length\": %.17g, \"max_length\": %.17g}", p.max_bend, p.min_length,
              p.max_length);
}
void print_fields(const mk::InextensibleBendingParameters<double>& p) {
  std::printf("{\"length\": %.17g, \"max_bend\": %.17g}", p.length, p.max_bend);
}
void print_fields(const mk::TendonPairsParameters<double>& p) {
  std::printf("{\"length\": %.17g, \"radius\": %.17g, \"max_pull\": %.17g}", p.length, p.radius, p.max_pull);
}
void print_fields(const mk::SegmentedSectionParameters<double>& p) {
  std::printf("{\"rest_length\": %.17g, \"radius\": %.17g, \"l_min\": %.17g, \"l_max\": %.17g, \"segments\": %d}",
              p.rest_length, p.radius, p.l_min, p.l_max, p.segments);
}

// Configurations spread over the box of limits (projected into the feasible set): the same on every run.
template <class Arm>
typename Arm::Joints joints(const Arm& arm, int sample) {
  const typename Arm::Joints lo = mk::lower_limits(arm), hi = mk::upper_limits(arm);
  typename Arm::Joints q = lo;
  for (int j = 0; j < arm.num_joints(); ++j) {
    const double u = 0.5 + 0.5 * std::sin(1.7 * (j + 1) + 2.3 * sample);
    q[j] = lo[j] + u * (hi[j] - lo[j]);
  }
  mk::project_to_limits(arm, q);
  return q;
}

bool first_case = true;

// Arm: what is evaluated; Plain: the arm of sections (a RoutedArm's own) for its description.
template <class Arm, class Plain>
void print_case(const char* kind, const char* model, bool routed, const Arm& arm, const Plain& plain) {
  std::printf("%s\n{\"kind\": \"%s\", \"model\": \"%s\", \"routed\": %s, \"sections\": [", first_case ? "" : ",", kind,
              model, routed ? "true" : "false");
  first_case = false;
  for (int k = 0; k < plain.num_sections(); ++k) {
    if (k) std::printf(", ");
    print_fields(plain.sections()[static_cast<std::size_t>(k)]);
  }
  std::printf("],\n \"joint_offsets\": [");
  for (int k = 0; k < plain.num_sections(); ++k) {
    if (k) std::printf(", ");
    print_rows(plain.joint_offset(k).matrix());
  }
  std::printf("],\n \"base\": ");
  print_rows(plain.base().matrix());
  std::printf(",\n \"evaluations\": [");
  const double N = arm.num_sections();
  const double xis[] = {0.0, 0.35, 1.0, N - 0.6, N};
  int e = 0;
  for (int sample = 0; sample < 3; ++sample) {
    for (double xi : xis) {
      const typename Arm::Joints q = joints(arm, sample);
      std::printf("%s\n  {\"q\": ", e++ ? "," : "");
      print_numbers(q.data(), arm.num_joints());
      std::printf(", \"xi\": %.17g, \"pose\": ", xi);
      print_rows(mk::pose(arm, q, xi).matrix());
      std::printf(", \"jacobian\": ");
      print_rows(mk::jacobian(arm, q, xi));
      std::printf("}");
    }
  }
  std::printf("],\n \"solves\": [");
  for (int sample = 0; sample < 3; ++sample) {
    const Eigen::Vector3d target = mk::pose(arm, joints(arm, sample + 10), N).translation();
    const auto r = mk::solve_position(arm, target, arm.zero_joints());
    std::printf("%s\n  {\"target\": ", sample ? "," : "");
    print_numbers(target.data(), 3);
    std::printf(", \"q\": ");
    print_numbers(r.q.data(), arm.num_joints());
    std::printf(", \"status\": \"%s\", \"iterations\": %d, \"restarts\": %d}", mk::to_string(r.status), r.iterations,
                r.restarts);
  }
  // Pose and orientation solves from q = 0, untimed (the outcome must not hang on the machine's load).
  std::printf("],\n \"pose_solves\": [");
  for (int sample = 0; sample < 2; ++sample) {
    const auto target = mk::pose(arm, joints(arm, sample + 20), N);
    const Eigen::Vector3d p = target.translation();
    const Eigen::Matrix3d R = target.linear();
    const auto pose = mk::solve_pose(arm, p, R, arm.zero_joints(), mk::test::untimed());
    const auto orientation = mk::solve_orientation(arm, R, arm.zero_joints(), mk::test::untimed());
    std::printf("%s\n  {\"position\": ", sample ? "," : "");
    print_numbers(p.data(), 3);
    std::printf(", \"rotation\": ");
    print_rows(R);
    std::printf(", \"pose_q\": ");
    print_numbers(pose.q.data(), arm.num_joints());
    std::printf(", \"pose_status\": \"%s\", \"orientation_q\": ", mk::to_string(pose.status));
    print_numbers(orientation.q.data(), arm.num_joints());
    std::printf(", \"orientation_status\": \"%s\"}", mk::to_string(orientation.status));
  }
  std::printf("]}");
}

template <class Arm>
void print_case(const char* kind, const char* model, const Arm& arm) {
  print_case(kind, model, false, arm, arm);
}

template <class Model, class Kind>
using Dynamic = mk::Arm<double, Eigen::Dynamic, Model, Kind>;

// Offsets that rotate about every axis and translate, and a base mount.
Eigen::Isometry3d rigid(double rx, double ry, double rz, Eigen::Vector3d p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(rz, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(ry, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rx, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = p;
  return T;
}

template <class Arm>
typename Arm::OffsetList tilted(int n) {
  typename Arm::OffsetList o;
  for (int k = 0; k < n; ++k) o.push_back(rigid(0.1 * (k + 1), -0.07 * k, 0.3 + k, {0.002 * k, -0.001, 0.003}));
  return o;
}

// Z-rotations only: tendons are routed through offsets that do not tilt the backbone.
template <class Arm>
typename Arm::OffsetList twisted(int n) {
  typename Arm::OffsetList o;
  for (int k = 0; k < n; ++k) o.push_back(rigid(0, 0, 0.4 * (k + 1), {0, 0, 0.001 * k}));
  return o;
}

}  // namespace

// The paper's scenarios at 7 points each.
void print_scenarios() {
  const auto series = [](const char* name, Eigen::Vector3d (*point)(double), bool last = false) {
    std::printf("  \"%s\": [", name);
    int i = 0;
    for (double t : mk::paper::samples(7)) {
      std::printf("%s", i++ ? ", " : "");
      print_numbers(point(t).data(), 3);
    }
    std::printf("]%s\n", last ? "" : ",");
  };
  std::printf("{\n");
  series("spiral", &mk::paper::spiral_point);
  series("arc", &mk::paper::arc_point);
  series("line", &mk::paper::line_point);
  series("sweep_orientations", &mk::paper::sweep_orientation);
  std::printf("  \"line_orientations\": [");
  int i = 0;
  for (const Eigen::Vector3d& o : mk::paper::line_orientations()) {
    std::printf("%s", i++ ? ", " : "");
    print_numbers(o.data(), 3);
  }
  std::printf("],\n  \"sweep_position\": ");
  print_numbers(mk::paper::sweep_position().data(), 3);
  std::printf("\n}");
}

namespace {

void print_vector(const char* name, const Eigen::VectorXd& v, const char* after = ", ") {
  std::printf("\"%s\": ", name);
  print_numbers(v.data(), static_cast<int>(v.size()));
  std::printf("%s", after);
}

template <class A>
void print_dynamics_case(const char* kind, const char* model, const mk::ArmDynamics<A>& dyn) {
  constexpr bool tendons = std::is_same_v<typename A::Kind, mk::TendonPairs>;
  const A& arm = dyn.arm();
  std::printf("%s\n{\"kind\": \"%s\", \"model\": \"%s\", \"sections\": [", first_case ? "" : ",", kind, model);
  first_case = false;
  for (int k = 0; k < arm.num_sections(); ++k) {
    if (k) std::printf(", ");
    print_fields(arm.sections()[static_cast<std::size_t>(k)]);
  }
  std::printf("],\n \"joint_offsets\": [");
  for (int k = 0; k < arm.num_sections(); ++k) {
    if (k) std::printf(", ");
    print_rows(arm.joint_offset(k).matrix());
  }
  std::printf("],\n \"base\": ");
  print_rows(arm.base().matrix());
  std::printf(",\n \"physics\": [");
  for (int k = 0; k < arm.num_sections(); ++k) {
    const auto& p = dyn.physics(k);
    std::printf("%s{\"mass\": %.17g, ", k ? ", " : "", p.mass);
    print_vector("slice_inertia", p.slice_inertia);
    std::printf("\"bending_stiffness\": %.17g, \"axial_stiffness\": %.17g, \"rest_arc_length\": %.17g, ",
                p.bending_stiffness, p.axial_stiffness, dyn.rest_arc_length(k));
    print_vector("joint_stiffness", p.joint_stiffness);
    print_vector("joint_damping", p.joint_damping);
    std::printf("\"limit_stiffness\": %.17g, \"limit_tolerance\": %.17g}", p.limit_stiffness, p.limit_tolerance);
  }
  std::printf("],\n \"tips\": [");
  for (int k = 0; k < arm.num_sections(); ++k) {
    const auto& b = dyn.tip_body(k);
    std::printf("%s{\"mass\": %.17g, ", k ? ", " : "", b.mass);
    print_vector("center", b.center);
    std::printf("\"inertia\": ");
    print_rows(b.inertia);
    std::printf("}");
  }
  std::printf("],\n ");
  print_vector("gravity", dyn.gravity());
  std::printf("\"nodes\": %d,\n \"states\": [", dyn.num_nodes());
  std::mt19937_64 rng(7);
  for (int i = 0; i < 3; ++i) {
    const typename A::Joints q = mk::test::random_joints(dyn, rng), v = mk::test::random_velocity(dyn, rng),
                             a = mk::test::random_velocity(dyn, rng, 20.0);
    const typename A::Joints tau = mk::inverse_dynamics(dyn, q, v, a);
    std::printf("%s\n  {", i ? "," : "");
    print_vector("q", q);
    print_vector("v", v);
    print_vector("a", a);
    std::printf("\"M\": ");
    print_rows(mk::mass_matrix(dyn, q));
    std::printf(", ");
    print_vector("h", mk::bias_forces(dyn, q, v));
    print_vector("tau", tau);
    print_vector("forward", mk::forward_dynamics(dyn, q, v, tau));
    const auto e = mk::energies(dyn, q, v);
    std::printf("\"energies\": [%.17g, %.17g, %.17g], ", e.kinetic, e.gravity, e.elastic);
    mk::DynamicsWorkspace<A> ws(dyn);
    typename A::Joints hold(dyn.num_joints());
    mk::try_holding_forces(dyn, ws, q, hold);
    print_vector("holding", hold, tendons ? ", " : "}");
    if constexpr (tendons) {
      mk::TendonDrive<A> drive(arm);
      typename mk::TendonDrive<A>::Tensions t(drive.num_tendons());
      drive.try_least_tensions(tau, t, 0.5);
      print_vector("tensions", t);
      typename A::Joints from_tensions(dyn.num_joints());
      drive.try_joint_forces(t, from_tensions);
      print_vector("joint_forces", from_tensions);
      // Elastic tendons (2 kN/m) whose motors take in 3 mm past each tendon's pull at q: some slack.
      mk::TendonDrive<A> elastic(arm, 2000.0);
      typename mk::TendonDrive<A>::Tensions pulls(drive.num_tendons()), motors(drive.num_tendons());
      elastic.pulls(q, pulls);
      for (int c = 0; c < motors.size(); ++c) motors[c] = pulls[c] + (c % 3 == 0 ? -0.002 : 0.003);
      typename mk::TendonDrive<A>::Tensions elastic_t(drive.num_tendons());
      elastic.try_tensions(motors, q, elastic_t);
      print_vector("motors", motors);
      print_vector("elastic_tensions", elastic_t, "}");
    }
  }
  std::printf("],\n \"equilibrium\": {");
  typename A::Joints q = mk::test::straight_joints(dyn), tau = A::Joints::Zero(dyn.num_joints());
  mk::DynamicsWorkspace<A> ws(dyn);
  const mk::StaticsStatus statics = mk::try_equilibrium(dyn, ws, tau, q);
  print_vector("q0", mk::test::straight_joints(dyn));
  print_vector("q", q);
  std::printf("\"status\": \"%s\"},\n \"rollouts\": [", mk::to_string(statics));
  // RK4 where its step resolves the stiffest mode (the sample arms' limit penalty).
  const mk::Integrator integrators[] = {mk::Integrator::semi_implicit_euler, mk::Integrator::rk4,
                                        mk::Integrator::implicit_midpoint};
  const double kDt[] = {1e-3, 2e-5, 1e-3}, kDuration[] = {0.05, 0.002, 0.05};
  for (int i = 0; i < 3; ++i) {
    const typename A::Joints q0 = mk::test::straight_joints(dyn);
    const typename A::Joints force = 0.01 * dyn.upper_limits().cwiseAbs();  // a small constant push
    const auto run = mk::simulate(
        dyn, q0, A::Joints::Zero(dyn.num_joints()).eval(), kDuration[i], kDt[i],
        [&](double, const typename A::Joints&, const typename A::Joints&, typename A::Joints& t) { t = force; },
        integrators[i], 25);
    std::printf("%s\n  {\"integrator\": \"%s\", \"dt\": %.17g, \"duration\": %.17g, \"record_every\": 25, ",
                i ? "," : "", mk::to_string(integrators[i]), kDt[i], kDuration[i]);
    print_vector("q0", q0);
    print_vector("force", force);
    std::printf("\"t\": ");
    print_numbers(run.t.data(), static_cast<int>(run.t.size()));
    std::printf(", \"q\": [");
    for (std::size_t j = 0; j < run.q.size(); ++j) {
      std::printf("%s", j ? ", " : "");
      print_numbers(run.q[j].data(), dyn.num_joints());
    }
    std::printf("], \"status\": \"%s\"}", mk::to_string(run.status));
  }
  std::printf("]}");
}

template <class Model, class Kind>
void print_dynamics_case(const char* kind, const char* model, int sections, unsigned seed) {
  std::mt19937_64 rng(seed);
  using A = Dynamic<Model, Kind>;
  A arm = mk::test::sample_arm<Model, Kind>(sections, rng);
  if constexpr (std::is_same_v<Kind, mk::TendonPairs>) {  // tendons route only through untilted offsets
    arm = A(arm.sections(), twisted<A>(sections), arm.base());
  }
  print_dynamics_case(kind, model, mk::test::sample_dynamics(arm, rng));
}

void print_dynamics() {
  std::printf("[");
  print_dynamics_case<mk::Modal<11>, mk::Extensors>("extensors", "msf11", 3, 1);
  print_dynamics_case<mk::Exact, mk::ExtensibleBending>("extensible_bending", "exact", 2, 2);
  print_dynamics_case<mk::Modal<11>, mk::InextensibleBending>("inextensible_bending", "msf11", 3, 3);
  print_dynamics_case<mk::Exact, mk::TendonPairs>("tendon_pairs", "exact", 2, 4);
  print_dynamics_case<mk::Modal<11>, mk::SegmentedExtensors>("segmented_extensors", "msf11", 2, 5);
  print_dynamics_case<mk::Exact, mk::Extensors>("extensors", "exact", 2, 6);
  std::printf("\n]\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "--scenarios") {
    print_scenarios();
    return 0;
  }
  if (argc > 1 && std::string(argv[1]) == "--dynamics") {
    print_dynamics();
    return 0;
  }
  std::printf("[");
  // The prototype at its compile-time size: Python's runtime-sized arm must give the same numbers.
  print_case("extensors", "msf11", mk::paper::prototype_arm<double, mk::Modal<11>>());
  print_case("extensors", "exact", mk::paper::prototype_arm<double, mk::Exact>());
  print_case("extensors", "cp", mk::paper::prototype_arm<double, mk::CurveParametric>());
  print_case("extensors", "msf38", mk::paper::prototype_arm<double, mk::ModalFull>());
  print_case("extensors", "msf4", mk::paper::prototype_arm<double, mk::Modal<4>>());
  const Eigen::Isometry3d base = rigid(0.2, -0.1, 0.5, {0.1, -0.2, 0.3});
  {
    using A = Dynamic<mk::Modal<11>, mk::ExtensibleBending>;
    print_case("extensible_bending", "msf11", A(A::SectionList(3, {2.5, 0.1, 0.2}), tilted<A>(3), base));
  }
  {
    using A = Dynamic<mk::Exact, mk::InextensibleBending>;
    print_case("inextensible_bending", "exact", A(A::SectionList(2, {0.12, 3.0}), tilted<A>(2)));
  }
  {
    using A = Dynamic<mk::ModalFull, mk::TendonPairs>;
    print_case("tendon_pairs", "msf38", A(A::SectionList(2, {0.2, 0.01, 0.012}), tilted<A>(2), base));
  }
  {
    using A = Dynamic<mk::Modal<11>, mk::SegmentedExtensors>;
    mk::SegmentedSectionParameters<double> s;
    s.with_rest_length(0.15).with_radius(0.0125).with_limits(0.0, 0.06).with_segments(5);
    print_case("segmented_extensors", "msf11", A(A::SectionList(3, s), tilted<A>(3)));
  }
  {
    using A = Dynamic<mk::Exact, mk::TendonPairs>;
    const mk::RoutedArm<A> routed(A(A::SectionList(3, {0.2, 0.01, 0.012}), twisted<A>(3), base));
    print_case("tendon_pairs", "exact", true, routed, routed.chain());
  }
  std::printf("\n]\n");
  return 0;
}
