// Arm files (io/arm_file.hpp): every kind, routing and physics written and read back rebuild the same
// arm and dynamics to the last bit; the shipped prototype is the paper's; every mistake a file can
// make is an ArmFileError naming the field and its line.
#include <cstdio>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "dynamics_arms.hpp"
#include "modalkin/dynamics/dynamics.hpp"
#include "modalkin/io/arm_file.hpp"
#include "modalkin/paper/prototype.hpp"
#include "modalkin/paper/prototype_dynamics.hpp"
#include "test_support.hpp"

namespace mk = modalkin;
namespace io = modalkin::io;

namespace {

// Bit for bit: == on every entry, at random joints (in and beyond the limits) and points along the arm.
template <class A>
void expect_same_poses(const A& a, const A& b, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    typename A::Joints q = a.zero_joints();
    for (int j = 0; j < q.size(); ++j) q[j] = 0.02 * (u(rng) - 0.3);
    const double xi = trial == 0 ? a.num_sections() : u(rng) * a.num_sections();
    const Eigen::Matrix4d Ta = mk::pose(a, q, xi).matrix(), Tb = mk::pose(b, q, xi).matrix();
    ASSERT_TRUE((Ta.array() == Tb.array()).all()) << "xi = " << xi << "\n" << Ta << "\n" << Tb;
  }
}

template <class A>
Eigen::MatrixXd mass_matrix_at(const mk::ArmDynamics<A>& dyn, const typename A::Joints& q) {
  mk::DynamicsWorkspace<A> ws(dyn);
  typename mk::DynamicsWorkspace<A>::MassMatrix M;
  EXPECT_EQ(mk::try_mass_matrix(dyn, ws, q, M), mk::Status::ok);
  return M;
}

template <class A>
Eigen::VectorXd bias_at(const mk::ArmDynamics<A>& dyn, const typename A::Joints& q, const typename A::Joints& v) {
  mk::DynamicsWorkspace<A> ws(dyn);
  typename A::Joints h;
  EXPECT_EQ(mk::try_bias_forces(dyn, ws, q, v, h), mk::Status::ok);
  return h;
}

template <class A>
void expect_same_dynamics(const mk::ArmDynamics<A>& a, const mk::ArmDynamics<A>& b, std::mt19937_64& rng) {
  for (int trial = 0; trial < 5; ++trial) {
    const auto q = mk::test::random_joints(a, rng);
    const auto v = mk::test::random_velocity(a, rng);
    ASSERT_TRUE((mass_matrix_at(a, q).array() == mass_matrix_at(b, q).array()).all());
    ASSERT_TRUE((bias_at(a, q, v).array() == bias_at(b, q, v).array()).all());
  }
}

template <class Kind>
class ArmFileRoundTrip : public ::testing::Test {};
using Kinds = ::testing::Types<mk::Extensors, mk::ExtensibleBending, mk::InextensibleBending, mk::TendonPairs,
                               mk::SegmentedExtensors>;
TYPED_TEST_SUITE(ArmFileRoundTrip, Kinds);

TYPED_TEST(ArmFileRoundTrip, GeometryAndPhysicsComeBackToTheLastBit) {
  using Kind = TypeParam;
  using A = mk::Arm<double, Eigen::Dynamic, mk::Exact, Kind>;
  std::mt19937_64 rng(25);
  const A arm = mk::test::sample_arm<mk::Exact, Kind>(3, rng);
  const mk::ArmDynamics<A> dyn = mk::test::sample_dynamics(arm, rng);

  const std::string text = io::arm_description_json(io::describe(dyn));
  const io::ArmDescription read = io::parse_arm_description(text, "round_trip.json");
  EXPECT_STREQ(read.kind(), Kind::name());
  EXPECT_EQ(read.model, "exact");
  ASSERT_TRUE(read.has_physics);
  const A again = io::make_arm<A>(read);
  expect_same_poses(arm, again, rng);
  expect_same_dynamics(dyn, io::make_dynamics(again, read), rng);
  // Written again, the same text: nothing is lost or reformatted on the way.
  EXPECT_EQ(io::arm_description_json(read), text);

  // A fixed section count and another model read the same description's geometry.
  using Fixed = mk::Arm<double, 3, mk::Modal<11>, Kind>;
  io::ArmDescription as_msf = io::describe(arm);
  as_msf.model = "msf11";
  const io::ArmDescription back = io::parse_arm_description(io::arm_description_json(as_msf));
  EXPECT_FALSE(back.has_physics);
  const Fixed fixed = io::make_arm<Fixed>(back);
  for (int k = 0; k < 3; ++k) {
    EXPECT_TRUE(fixed.joint_offsets()[k].matrix() == arm.joint_offsets()[k].matrix());
  }
  EXPECT_TRUE(fixed.base().matrix() == arm.base().matrix());
}

TEST(ArmFile, RoutedTendonArmsKeepTheirRouting) {
  using Chain = mk::Arm<double, Eigen::Dynamic, mk::Exact, mk::TendonPairs>;
  using Routed = mk::RoutedArm<Chain>;
  std::mt19937_64 rng(7);
  Chain::SectionList s;
  Chain::OffsetList o;
  for (int k = 0; k < 2; ++k) {
    s.push_back(mk::test::KindSample<mk::TendonPairs>::section(k));
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(0.4 + k, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    o.push_back(T);
  }
  const Routed routed{Chain(s, o, mk::test::random_mount(rng, 0.1))};
  const io::ArmDescription d = io::parse_arm_description(io::arm_description_json(io::describe(routed)));
  EXPECT_TRUE(d.routed);
  const Routed again = io::make_arm<Routed>(d);
  expect_same_poses(routed, again, rng);
  EXPECT_THROW(io::make_arm<Chain>(d), std::invalid_argument);  // a routed file is not a plain chain
  EXPECT_EQ(again.limits(), mk::RoutedLimits::motor_travel);    // a file without "limits"
  EXPECT_EQ(io::arm_description_json(d).find("\"limits\""), std::string::npos);

  // Section pulls as the limits: written, read back, and the arm made with them.
  const Routed bench(routed.chain(), mk::RoutedLimits::section_pulls);
  const std::string text = io::arm_description_json(io::describe(bench));
  EXPECT_NE(text.find("\"limits\": \"section_pulls\""), std::string::npos) << text;
  const Routed read = io::make_arm<Routed>(io::parse_arm_description(text));
  EXPECT_EQ(read.limits(), mk::RoutedLimits::section_pulls);
  expect_same_poses(bench, read, rng);
}

// The file in arms/ is the paper's prototype: the arm of paper/prototype.hpp and the physics of
// paper/prototype_dynamics.hpp, to the last bit.
TEST(ArmFile, ThePrototypeFileIsThePapersArm) {
  using A = mk::Arm<double, 3, mk::ModalPaper>;
  const io::ArmDescription d = io::read_arm_file(MODALKIN_ARMS_DIR "/paper_prototype.json");
  const A from_file = io::make_arm<A>(d);
  const A paper = mk::paper::prototype_arm<double, mk::ModalPaper>();
  std::mt19937_64 rng(2015);
  expect_same_poses(paper, from_file, rng);
  expect_same_dynamics(mk::paper::prototype_dynamics(paper), io::make_dynamics(from_file, d), rng);
}

// The arm a new user brought (arms/ceiling_tendon_arm.json: three routed tendon-pair sections hung
// 500 mm up, base turned 180 degrees about x, a 30 g gripper), end to end in C++: it hangs straight
// down from its own base; a bent pose's holding forces, as least tendon tensions, hold it in forward
// statics and in a 3 s simulation; written back, it is routed still.
TEST(ArmFile, TheCeilingTendonArmHangsFromItsOwnBaseAndHoldsAPoseByTendons) {
  using Chain = mk::Arm<double, 3, mk::Exact, mk::TendonPairs>;
  const io::ArmDescription d = io::read_arm_file(MODALKIN_ARMS_DIR "/ceiling_tendon_arm.json");
  const auto arm = io::make_arm<mk::RoutedArm<Chain>>(d);
  const auto dyn = io::make_dynamics(arm, d);
  mk::DynamicsWorkspace<Chain> ws(dyn);
  // Straight, hanging: gravity along the backbone bends nothing; the tip 370 mm below the ceiling mount.
  Chain::Joints q = Chain::Joints::Zero();
  ASSERT_EQ(mk::try_equilibrium(dyn, ws, Chain::Joints::Zero().eval(), q), mk::StaticsStatus::converged);
  EXPECT_LT(q.cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((mk::tip_pose(arm.chain(), q).translation() - Eigen::Vector3d(0, 0, 0.5 - 0.37)).norm(), 1e-12);
  EXPECT_LT((mk::tip_pose(arm.chain(), q).linear() - d.base.linear()).norm(), 1e-12);

  // A bent pose held by tendons: the tensions' joint forces hold it, statically and in time.
  const Chain::Joints motors = (Chain::Joints() << 0.006, -0.003, 0.009, -0.001, 0.011, 0.004).finished();
  ASSERT_TRUE(mk::within_limits(arm, motors));
  const Chain::Joints target = arm.section_joints(motors);
  Chain::Joints hold(6), tau(6);
  ASSERT_EQ(mk::try_holding_forces(dyn, ws, target, hold), mk::Status::ok);
  mk::TendonDrive<Chain> drive(arm.chain());
  mk::TendonDrive<Chain>::Tensions t;
  ASSERT_EQ(drive.try_least_tensions(hold, t), mk::TensionStatus::ok);
  EXPECT_GE(t.minCoeff(), 0.0);
  ASSERT_EQ(drive.try_joint_forces(t, tau), mk::Status::ok);
  EXPECT_LT((tau - hold).cwiseAbs().maxCoeff(), 1e-12 * hold.cwiseAbs().maxCoeff());
  q.setZero();
  ASSERT_EQ(mk::try_equilibrium(dyn, ws, tau, q), mk::StaticsStatus::converged);
  EXPECT_LT((q - target).cwiseAbs().maxCoeff(), 1e-9);
  const auto run = mk::simulate(dyn, Chain::Joints::Zero().eval(), Chain::Joints::Zero().eval(), 3.0, 1e-3,
                                [&](double, const Chain::Joints&, const Chain::Joints&, Chain::Joints& f) { f = tau; });
  EXPECT_EQ(run.status, mk::StepStatus::ok);
  EXPECT_LT((run.q.back() - target).cwiseAbs().maxCoeff(), 1e-5);  // settled: 6 mm to 0.6 um in 3 s
  EXPECT_LT(run.v.back().cwiseAbs().maxCoeff(), 1e-4);

  const io::ArmDescription again = io::parse_arm_description(io::arm_description_json(io::describe(arm, dyn)));
  EXPECT_TRUE(again.routed);
  EXPECT_TRUE(again.has_physics);
  std::mt19937_64 rng(46);
  expect_same_dynamics(dyn, io::make_dynamics(io::make_arm<mk::RoutedArm<Chain>>(again), again), rng);
}

TEST(ArmFile, MillimetresAndDegreesReadAsMetresAndRadians) {
  const std::string si = R"({"modalkin_arm": 1, "kind": "inextensible_bending",
    "sections": [{"length": 0.15, "max_bend": 1.5707963267948966,
                  "joint_offset": {"translation": [0.0, 0.0, 0.012], "rotation": {"axis": [0, 0, 1], "angle": 0.5235987755982988}}}]})";
  const std::string mm =
      R"({"modalkin_arm": 1, "units": {"length": "mm", "angle": "deg"}, "kind": "inextensible_bending",
    "sections": [{"length": 150, "max_bend": 90,
                  "joint_offset": {"translation": [0, 0, 12], "rotation": {"axis": [0, 0, 1], "angle": 30}}}]})";
  const io::ArmDescription a = io::parse_arm_description(si), b = io::parse_arm_description(mm);
  const auto& pa = std::get<std::vector<mk::InextensibleBendingParameters<double>>>(a.sections)[0];
  const auto& pb = std::get<std::vector<mk::InextensibleBendingParameters<double>>>(b.sections)[0];
  EXPECT_EQ(pa.length, pb.length);  // divided, so exact
  EXPECT_NEAR(pa.max_bend, pb.max_bend, 1e-15);
  EXPECT_TRUE(a.joint_offsets[0].matrix().isApprox(b.joint_offsets[0].matrix(), 1e-15));
}

// A file written by hand as a user writes one: rotations as matrices given by rows (not symmetric, so
// a matrix read by columns would show), a tip body and every physical field. The judge is the same arm
// and dynamics built here in code from the numbers the file means: Rz(30 deg) Rx(20 deg) for the base,
// Ry(25 deg) Rz(-40 deg) for the joint offset, each from Eigen's AngleAxis.
TEST(ArmFile, AHandWrittenFileIsTheArmAndDynamicsItDescribes) {
  const std::string text = R"({
  "modalkin_arm": 1,
  "kind": "extensors",
  "model": "exact",
  "base": {"translation": [0.1, -0.05, 0.6],
           "rotation": [[0.8660254037844387, -0.46984631039295416, 0.17101007166283433],
                        [0.49999999999999994, 0.8137976813493738, -0.29619813272602386],
                        [0.0, 0.3420201433256687, 0.9396926207859084]]},
  "sections": [
    {"rest_length": 0.2, "radius": 0.015, "l_min": -0.01, "l_max": 0.05,
     "joint_offset": {"translation": [0.002, -0.003, 0.012],
                      "rotation": [[0.6942720440148838, 0.5825634160695853, 0.42261826174069944],
                                   [-0.6427876096865393, 0.766044443118978, 0.0],
                                   [-0.3237443709670646, -0.2716537822741844, 0.9063077870366499]]},
     "physics": {"mass": 0.12, "slice_inertia": [2e-4, 2.5e-4, 3e-4], "bending_stiffness": 0.03,
                 "axial_stiffness": 900, "rest_arc_length": 0.205, "joint_stiffness": [10, 20, 30],
                 "joint_damping": 4, "limit_stiffness": 5000, "limit_tolerance": 0.1}},
    {"rest_length": 0.15, "radius": 0.012, "l_min": 0.0, "l_max": 0.04,
     "physics": {"mass": 0.08, "disc_radius": 0.012, "bending_stiffness": 0.02,
                 "joint_damping": [1, 2, 3], "limit_restitution": 0.75},
     "tip_body": {"mass": 0.03, "center": [0.004, -0.002, 0.015],
                  "inertia": [2e-5, 3e-7, -4e-7, 3e-7, 2.2e-5, 5e-7, -4e-7, 5e-7, 1.5e-5]}}
  ],
  "dynamics": {"gravity": [0.5, -0.2, -9.7], "quadrature_nodes": 7}
})";
  using A = mk::Arm<double, Eigen::Dynamic, mk::Exact, mk::Extensors>;
  const io::ArmDescription d = io::parse_arm_description(text, "hand_written.json");
  const A from_file = io::make_arm<A>(d);
  const auto dyn_file = io::make_dynamics(from_file, d);

  const double deg = 3.14159265358979323846 / 180;
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity(), offset = Eigen::Isometry3d::Identity();
  base.linear() =
      (Eigen::AngleAxisd(30 * deg, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(20 * deg, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  base.translation() = Eigen::Vector3d(0.1, -0.05, 0.6);
  offset.linear() =
      (Eigen::AngleAxisd(25 * deg, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(-40 * deg, Eigen::Vector3d::UnitZ()))
          .toRotationMatrix();
  offset.translation() = Eigen::Vector3d(0.002, -0.003, 0.012);
  const A in_code({mk::SectionParametersd{}.with_rest_length(0.2).with_radius(0.015).with_limits(-0.01, 0.05),
                   mk::SectionParametersd{}.with_rest_length(0.15).with_radius(0.012).with_limits(0.0, 0.04)},
                  {offset, Eigen::Isometry3d::Identity()}, base);
  using Dyn = mk::ArmDynamics<A>;
  typename Dyn::Physics p1, p2;
  p1.with_mass(0.12).with_slice_inertia(Eigen::Vector3d(2e-4, 2.5e-4, 3e-4));
  p1.bending_stiffness = 0.03;
  p1.axial_stiffness = 900;
  p1.rest_arc_length = 0.205;
  p1.joint_stiffness = Eigen::Vector3d(10, 20, 30);
  p1.joint_damping = Eigen::Vector3d::Constant(4);
  p1.limit_stiffness = 5000;
  p1.limit_tolerance = 0.1;
  p2.with_mass(0.08).with_disc_inertia(0.012);
  p2.bending_stiffness = 0.02;
  p2.joint_damping = Eigen::Vector3d(1, 2, 3);
  p2.with_rigid_limits(0.75);
  typename Dyn::Body tip;
  tip.mass = 0.03;
  tip.center = Eigen::Vector3d(0.004, -0.002, 0.015);
  tip.inertia << 2e-5, 3e-7, -4e-7, 3e-7, 2.2e-5, 5e-7, -4e-7, 5e-7, 1.5e-5;
  const Dyn dyn_code(in_code, {p1, p2}, {typename Dyn::Body{}, tip}, Eigen::Vector3d(0.5, -0.2, -9.7), 7);

  EXPECT_LT((from_file.base().matrix() - base.matrix()).norm(), 1e-15);
  EXPECT_LT((from_file.joint_offset(0).matrix() - offset.matrix()).norm(), 1e-15);
  EXPECT_EQ(dyn_file.num_nodes(), 7);
  EXPECT_EQ(dyn_file.gravity(), Eigen::Vector3d(0.5, -0.2, -9.7));
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(dyn_file.rest_arc_length(k), dyn_code.rest_arc_length(k)) << k;
    EXPECT_EQ(dyn_file.physics(k).joint_stiffness, dyn_code.physics(k).joint_stiffness) << k;
    EXPECT_EQ(dyn_file.physics(k).limit_stiffness, dyn_code.physics(k).limit_stiffness) << k;
    EXPECT_EQ(dyn_file.physics(k).limit_tolerance, dyn_code.physics(k).limit_tolerance) << k;
    EXPECT_EQ(dyn_file.physics(k).has_rigid_limits(), k == 1) << k;
  }
  EXPECT_EQ(dyn_file.physics(1).limit_restitution, 0.75);
  const auto written_and_read = io::make_dynamics(from_file, io::parse_arm_description(io::arm_description_json(d)));
  EXPECT_FALSE(written_and_read.physics(0).has_rigid_limits());
  EXPECT_EQ(written_and_read.physics(1).limit_restitution, 0.75);
  std::mt19937_64 rng(30);
  for (int trial = 0; trial < 10; ++trial) {
    const A::Joints q = mk::test::random_joints(dyn_file, rng), v = mk::test::random_velocity(dyn_file, rng);
    for (const double xi : {0.7, 1.0, 1.6, 2.0})
      EXPECT_LT((mk::pose(from_file, q, xi).matrix() - mk::pose(in_code, q, xi).matrix()).norm(), 1e-14) << xi;
    const Eigen::MatrixXd M_file = mass_matrix_at(dyn_file, q), M_code = mass_matrix_at(dyn_code, q);
    EXPECT_LT((M_file - M_code).norm(), 1e-12 * M_code.norm());
    const Eigen::VectorXd h_file = bias_at(dyn_file, q, v), h_code = bias_at(dyn_code, q, v);
    EXPECT_LT((h_file - h_code).norm(), 1e-12 * h_code.norm());
  }
  // Beyond the limits the penalty's stiffness and the stiffnesses of the joints and the axis count too.
  const A::Joints beyond = (A::Joints(6) << 0.07, 0.02, -0.03, 0.01, 0.05, 0.0).finished();
  const Eigen::VectorXd h_file = bias_at(dyn_file, beyond, A::Joints::Zero(6)),
                        h_code = bias_at(dyn_code, beyond, A::Joints::Zero(6));
  EXPECT_LT((h_file - h_code).norm(), 1e-12 * h_code.norm());
}

struct BadFile {
  const char* what;
  std::string text;
  std::string field;
  int line;
  std::string says;
};

TEST(ArmFile, EveryMistakeNamesTheFieldAndItsLine) {
  const std::string ok_section = R"({"rest_length": 0.15, "radius": 0.0125, "l_min": 0.0, "l_max": 0.06})";
  const std::string head = "{\n\"modalkin_arm\": 1,\n\"kind\": \"extensors\",\n";  // lines 1-3
  const std::vector<BadFile> cases = {
      {"not an arm file", "{\"kind\": \"extensors\"}", "/", 1, "missing field 'modalkin_arm'"},
      {"a newer schema", "{\n\"modalkin_arm\": 2\n}", "/modalkin_arm", 2, "schema version 2"},
      {"the version as text", "{\"modalkin_arm\": \"1\"}", "/modalkin_arm", 1, "expected an integer"},
      {"an unknown kind", "{\n\"modalkin_arm\": 1,\n\"kind\": \"extensor\"\n}", "/kind", 3, "unknown kind 'extensor'"},
      {"a wrong unit word", "{\n\"modalkin_arm\": 1,\n\"units\": {\n\"length\": \"metres\"}}", "/units/length", 4,
       "unknown unit 'metres'"},
      {"no sections", head + "\"model\": \"msf11\"\n}", "/sections", 1, "missing field 'sections'"},
      {"a missing field",
       head + "\"sections\": [\n" + ok_section + ",\n{\"rest_length\": 0.15,\n\"l_min\": 0, \"l_max\": 0.06}]}",
       "/sections/1/radius", 6, "missing field 'radius'"},
      {"a string for a number",
       head + "\"sections\": [\n{\"rest_length\": 0.15,\n\"radius\": \"12.5 mm\", \"l_min\": 0, \"l_max\": 0.06}]}",
       "/sections/0/radius", 6, "expected a number (length), got a string"},
      {"a misspelt field",
       head +
           "\"sections\": [\n{\"rest_length\": 0.15, \"radius\": 0.0125, \"l_min\": 0,\n\"l_max\": "
           "0.06,\n\"segmnets\": 4}]}",
       "/sections/0/segmnets", 7, "unknown field 'segmnets'"},
      {"an invalid parameter",
       head + "\"sections\": [\n{\"rest_length\": 0.15,\n\"radius\": -0.01, \"l_min\": 0, \"l_max\": 0.06}]}",
       "/sections/0/radius", 6, "radius must be > 0"},
      {"not a rotation",
       head + "\"sections\": [\n" + ok_section.substr(0, ok_section.size() - 1) +
           ",\n\"joint_offset\": {\"rotation\": [[1, 0, 0], [0, 1, 0], [0, 0, 2]]}}]}",
       "/sections/0/joint_offset/rotation", 6, "not a rotation matrix"},
      {"a broken rotation row",
       head + "\"sections\": [\n" + ok_section.substr(0, ok_section.size() - 1) +
           ",\n\"joint_offset\": {\"rotation\": [[1, 0, 0], [0, \"1\", 0], [0, 0, 1]]}}]}",
       "/sections/0/joint_offset/rotation/1/1", 6, "expected a number, got a string"},
      {"physics on some sections only",
       head + "\"sections\": [\n" + ok_section +
           ",\n{\"rest_length\": 0.15, \"radius\": 0.0125, \"l_min\": 0, \"l_max\": 0.06,\n\"physics\": {\"mass\": "
           "0.05, \"disc_radius\": 0.0125}}]}",
       "/sections/1", 6, "every section or for none"},
      {"a physics value",
       head +
           "\"sections\": [{\"rest_length\": 0.15, \"radius\": 0.0125, \"l_min\": 0, \"l_max\": 0.06,\n\"physics\": "
           "{\n\"mass\": -1, \"disc_radius\": 0.0125}}]}",
       "/sections/0/physics", 5, "mass"},
      {"a restitution above 1",
       head +
           "\"sections\": [{\"rest_length\": 0.15, \"radius\": 0.0125, \"l_min\": 0, \"l_max\": 0.06,\n\"physics\": "
           "{\n\"mass\": 0.05, \"disc_radius\": 0.0125, \"limit_restitution\": 1.5}}]}",
       "/sections/0/physics", 5, "limit_restitution must be in [0, 1]"},
      {"routing on extensors", head + "\"routed\": true,\n\"sections\": [" + ok_section + "]}", "/routed", 4,
       "routing is for tendon_pairs"},
      {"limits on a chain", head + "\"limits\": \"section_pulls\",\n\"sections\": [" + ok_section + "]}", "/limits", 4,
       "this one is not routed"},
      {"unknown limits",
       "{\n\"modalkin_arm\": 1,\n\"kind\": \"tendon_pairs\",\n\"routed\": true,\n\"limits\": \"sections\",\n"
       "\"sections\": [{\"length\": 0.12, \"radius\": 0.008, \"max_pull\": 0.012}]}",
       "/limits", 5, "unknown limits 'sections': expected motor_travel or section_pulls"},
      {"a syntax error", head + "\"sections\": [\n" + ok_section + ",,\n]}", "", 5, "not valid JSON"},
  };
  for (const BadFile& c : cases) {
    SCOPED_TRACE(c.what);
    try {
      io::parse_arm_description(c.text, "my_arm.json");
      ADD_FAILURE() << "no error for:\n" << c.text;
    } catch (const io::ArmFileError& e) {
      const std::string what = e.what();
      EXPECT_EQ(e.source(), "my_arm.json");
      EXPECT_EQ(e.field(), c.field) << what;
      EXPECT_EQ(e.line(), c.line) << what;
      EXPECT_NE(what.find(c.says), std::string::npos) << what;
      EXPECT_EQ(what.rfind("my_arm.json:" + std::to_string(c.line) + ": ", 0), 0u) << what;
    }
  }
}

TEST(ArmFile, DescriptionsMustMatchTheArmType) {
  const io::ArmDescription d = io::read_arm_file(MODALKIN_ARMS_DIR "/paper_prototype.json");
  EXPECT_THROW((io::make_arm<mk::Arm<double, 3, mk::Exact>>(d)), std::invalid_argument);       // model
  EXPECT_THROW((io::make_arm<mk::Arm<double, 2, mk::ModalPaper>>(d)), std::invalid_argument);  // count
  EXPECT_THROW((io::make_arm<mk::Arm<double, 3, mk::ModalPaper, mk::TendonPairs>>(d)), std::invalid_argument);
  io::ArmDescription no_physics = d;
  no_physics.has_physics = false;
  EXPECT_THROW(io::make_dynamics(io::make_arm<mk::Arm<double, 3, mk::ModalPaper>>(no_physics), no_physics),
               std::invalid_argument);
}

TEST(ArmFile, FilesAreWrittenAndReadBackAndMissingOnesSaySo) {
  const io::ArmDescription d = io::read_arm_file(MODALKIN_ARMS_DIR "/paper_prototype.json");
  const std::string path = ::testing::TempDir() + "modalkin_arm_file_test.json";
  io::write_arm_file(d, path);
  EXPECT_EQ(io::arm_description_json(io::read_arm_file(path)), io::arm_description_json(d));
  std::remove(path.c_str());
  try {
    io::read_arm_file(path);
    ADD_FAILURE() << "no error for a missing file";
  } catch (const io::ArmFileError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": cannot be opened");
  }
  io::ArmDescription bad = d;
  std::get<0>(bad.sections)[0].radius = std::nan("");
  EXPECT_THROW(io::arm_description_json(bad), std::invalid_argument);  // never a file that cannot be read
}

}  // namespace
