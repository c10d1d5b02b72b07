// Batch evaluation (batch/batch.hpp): each row equals the scalar function (1e-15 of the result's scale), for
// every model, kinds with a linear and a nonlinear map, a base mount, a runtime-sized arm, batch sizes
// that are not a multiple of the lane count (and 0 and 1), misaligned and element-major storage, per
// row xi; bad rows get their own status and spoil no other row; threads change no bit. Every lane
// width the kernels take (1, 2, 4, 8: SSE2, AVX2 and AVX-512 registers, or several of them) runs
// whatever the build targets; test_batch_native runs them again compiled for this CPU.
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include <gtest/gtest.h>

#include "modalkin/batch/batch.hpp"
#include "test_support.hpp"

namespace mk = modalkin;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Rows of random feasible joints, C order, starting `offset` doubles into the returned buffer (an
// offset of 1 misaligns every row).
template <class Arm>
std::vector<double> random_rows(const Arm& arm, std::size_t M, std::mt19937_64& rng, std::size_t offset = 0) {
  const std::size_t n = static_cast<std::size_t>(arm.num_joints());
  std::vector<double> Q(offset + n * M);
  for (std::size_t r = 0; r < M; ++r) {
    const auto q = mk::test::random_feasible(arm, rng);
    for (std::size_t j = 0; j < n; ++j) Q[offset + n * r + j] = q[static_cast<Eigen::Index>(j)];
  }
  return Q;
}

template <class Arm>
typename Arm::Joints row(const Arm& arm, const double* Q, std::size_t r) {
  typename Arm::Joints q = arm.zero_joints();
  for (int j = 0; j < arm.num_joints(); ++j)
    q[j] = Q[static_cast<std::size_t>(arm.num_joints()) * r + static_cast<std::size_t>(j)];
  return q;
}

// max |a - b| <= 2e-15 max(1, max |b|): the same numbers up to the rounding of a*b+c contracted or not
// (measured: 1.4e-15 for ModalFull's Jacobians compiled for AVX-512 with FMA).
template <class A, class B>
void expect_same(const A& batch, const B& scalar, const std::string& what) {
  const double scale = std::max(1.0, scalar.cwiseAbs().maxCoeff());
  EXPECT_LE((batch - scalar).cwiseAbs().maxCoeff(), 2e-15 * scale) << what << "\nbatch\n"
                                                                   << batch << "\nscalar\n"
                                                                   << scalar;
}

// Every row of batch_pose and batch_jacobian (with its poses), on W lanes, against try_pose and try_jacobian.
template <int W, class Arm>
void expect_rows_match(const Arm& arm, std::size_t M, unsigned seed, std::size_t offset = 0,
                       mk::JointFrame frame = mk::JointFrame::after_offset) {
  std::mt19937_64 rng(seed);
  const std::size_t n = static_cast<std::size_t>(arm.num_joints());
  const std::vector<double> buffer = random_rows(arm, M, rng, offset);
  const double* Q = buffer.data() + offset;
  std::vector<double> xi(M);
  const mk::test::Uniform along(0.0, double(arm.num_sections()));
  for (std::size_t r = 0; r < M; ++r)
    xi[r] = r % 3 == 0 ? double(arm.num_sections()) : (r % 3 == 1 ? along(rng) : std::floor(along(rng)));
  std::vector<double> poses(offset + 16 * M), jacobians(offset + 6 * n * M), jacobian_poses(offset + 16 * M);
  std::vector<mk::Status> pose_status(M, mk::Status::invalid_input), jacobian_status(M, mk::Status::invalid_input);
  EXPECT_EQ(mk::batch_pose<W>(arm, Q, M, xi.data(), poses.data() + offset, pose_status.data(), frame), M);
  EXPECT_EQ(mk::batch_jacobian<W>(arm, Q, M, xi.data(), jacobians.data() + offset, jacobian_status.data(),
                                  jacobian_poses.data() + offset, frame),
            M);
  for (std::size_t r = 0; r < M; ++r) {
    const auto q = row(arm, Q, r);
    const std::string where =
        "row " + std::to_string(r) + " of " + std::to_string(M) + ", xi = " + std::to_string(xi[r]);
    ASSERT_EQ(pose_status[r], mk::Status::ok) << where;
    ASSERT_EQ(jacobian_status[r], mk::Status::ok) << where;
    const Eigen::Matrix4d T = mk::pose(arm, q, xi[r], frame).matrix();
    expect_same(Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(poses.data() + offset + 16 * r), T,
                "pose, " + where);
    expect_same(Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(jacobian_poses.data() + offset + 16 * r),
                T, "pose with the Jacobian, " + where);
    const Eigen::MatrixXd J = mk::jacobian(arm, q, xi[r], frame);
    const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> Jb(
        jacobians.data() + offset + 6 * n * r, 6, static_cast<Eigen::Index>(n));
    expect_same(Jb, J, "Jacobian, " + where);
  }
}

constexpr double kPi = 3.14159265358979323846;

mk::Arm<double, 3, mk::Modal<11>>::Transform tilted_base() {
  mk::Arm<double, 3, mk::Modal<11>>::Transform B = mk::Arm<double, 3, mk::Modal<11>>::Transform::Identity();
  B.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  B.translation() = Eigen::Vector3d(0.1, -0.2, 0.3);
  return B;
}

// The lane count as a type, so that each width is a test of its own (BatchLanes/1, /2, /4, /8).
template <class Width>
class BatchLanes : public ::testing::Test {};
using Widths = ::testing::Types<std::integral_constant<int, 1>, std::integral_constant<int, 2>,
                                std::integral_constant<int, 4>, std::integral_constant<int, 8>>;
struct WidthName {
  template <class Width>
  static std::string GetName(int) {
    return std::to_string(Width::value) + "_lanes";
  }
};
TYPED_TEST_SUITE(BatchLanes, Widths, WidthName);

TYPED_TEST(BatchLanes, EveryModelMatchesTheScalarArm) {
  constexpr int W = TypeParam::value;
  for (std::size_t M :
       {std::size_t(1), std::size_t(2), std::size_t(7), std::size_t(17), std::size_t(64), std::size_t(101)}) {
    expect_rows_match<W>(mk::paper::prototype_arm<double, mk::Modal<11>>(), M, 1);
    expect_rows_match<W>(mk::paper::prototype_arm<double, mk::ModalFull>(), M, 2);
    expect_rows_match<W>(mk::paper::prototype_arm<double, mk::Modal<4>>(), M, 3);
    // Plumbing only: the exact model has no lane kernels, so its batch is the scalar call per row, the
    // same call these rows are compared with (strides, statuses and threads are what it checks).
    expect_rows_match<W>(mk::paper::prototype_arm<double, mk::Exact>(), M, 4);
  }
  // CP: its NaN at the straight pose is the scalar path's too (Status::ok, as the paper has it). Plumbing
  // only, as for the exact model: CP's batch is the scalar call per row.
  expect_rows_match<W>(mk::paper::prototype_arm<double, mk::CurveParametric>(), 33, 5);
}

TYPED_TEST(BatchLanes, OffsetsBaseMountRuntimeSizeAndKinds) {
  constexpr int W = TypeParam::value;
  // Joint offsets that translate and tilt, and a base mount.
  using Arm3 = mk::Arm<double, 3, mk::Modal<11>>;
  Arm3::OffsetList offsets{};
  for (int k = 0; k < 3; ++k) {
    offsets[static_cast<std::size_t>(k)] = Arm3::Transform::Identity();
    offsets[static_cast<std::size_t>(k)].linear() =
        Eigen::AngleAxisd(0.3 * (k + 1), Eigen::Vector3d(0.2, 0.1, 1).normalized()).toRotationMatrix();
    offsets[static_cast<std::size_t>(k)].translation() = Eigen::Vector3d(0.001 * k, 0.0, 0.01);
  }
  const auto s = mk::paper::prototype_section<double>();
  expect_rows_match<W>(Arm3({s, s, s}, offsets, tilted_base()), 37, 6);
  expect_rows_match<W>(Arm3({s, s, s}, offsets, tilted_base()), 37, 6, 0, mk::JointFrame::before_offset);
  // A section count chosen at run time.
  using Dyn = mk::Arm<double, Eigen::Dynamic, mk::Modal<11>>;
  expect_rows_match<W>(Dyn(Dyn::SectionList{s, s, s, s}), 29, 7);
  // Kinds with a linear map (on the lanes) and a nonlinear one (lane by lane).
  const auto e = mk::ExtensibleBendingParametersd{}.with_max_bend(kPi / 2).with_length_range(0.1, 0.14);
  const auto t = mk::TendonPairsParametersd{}.with_length(0.12).with_radius(0.008).with_max_pull(0.012);
  const auto g =
      mk::SegmentedSectionParametersd{}.with_rest_length(0.15).with_radius(0.0125).with_limits(0, 0.06).with_segments(
          3);
  expect_rows_match<W>(mk::Arm<double, 2, mk::Modal<11>, mk::ExtensibleBending>({e, e}), 23, 8);
  expect_rows_match<W>(mk::Arm<double, 2, mk::ModalFull, mk::TendonPairs>({t, t}), 23, 9);
  expect_rows_match<W>(mk::Arm<double, 2, mk::Modal<11>, mk::TendonPairs>({t, t}), 23, 9);
  expect_rows_match<W>(mk::Arm<double, 2, mk::Modal<11>, mk::SegmentedExtensors>({g, g}), 23, 10);
  const auto i = mk::InextensibleBendingParametersd{}.with_length(0.12).with_max_bend(kPi / 2);
  expect_rows_match<W>(mk::Arm<double, 3, mk::Modal<11>, mk::InextensibleBending>({i, i, i}), 23, 16);
}

TEST(Batch, RoutedArmsGoRowByRow) {
  // A RoutedArm is not an Arm: the lane kernels cannot read its prepared sections, so its MSF
  // batches take the row-by-row path (they did not compile before; the Python package batches them).
  // Plumbing only: each row is the scalar call it is compared with.
  using Tendons = mk::Arm<double, 2, mk::Modal<11>, mk::TendonPairs>;
  const auto t = mk::TendonPairsParametersd{}.with_length(0.12).with_radius(0.008).with_max_pull(0.012);
  Tendons::OffsetList twist{};
  for (auto& T : twist) T = Eigen::Isometry3d(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()));
  expect_rows_match<mk::simd::kDefaultLanes>(mk::RoutedArm<Tendons>(Tendons({t, t}, twist, tilted_base())), 19, 11);
  static_assert(!mk::detail::kBatchOnLanes<mk::RoutedArm<Tendons>> && mk::detail::kBatchOnLanes<Tendons>);
}

TYPED_TEST(BatchLanes, EmptyBatchesMisalignedAndElementMajorStorage) {
  constexpr int W = TypeParam::value;
  const auto arm = mk::paper::prototype_arm<double, mk::Modal<11>>();
  EXPECT_EQ(mk::batch_pose<W>(arm, static_cast<const double*>(nullptr), 0, 3.0, nullptr), 0u);
  EXPECT_EQ(mk::batch_jacobian<W>(arm, static_cast<const double*>(nullptr), 0, 3.0, nullptr), 0u);
  mk::Workers workers(2);
  EXPECT_EQ(mk::batch_pose<W>(workers, arm, static_cast<const double*>(nullptr), 0, 3.0, nullptr), 0u);
  // Every row one double off its natural alignment.
  expect_rows_match<W>(arm, 19, 11, 1);
  // Element-major storage gives the row-major result, bit for bit.
  std::mt19937_64 rng(12);
  const std::size_t M = 21;
  const std::vector<double> Q = random_rows(arm, M, rng);
  std::vector<double> Qt(Q.size());
  for (std::size_t r = 0; r < M; ++r)
    for (std::size_t j = 0; j < 9; ++j) Qt[M * j + r] = Q[9 * r + j];
  std::vector<double> rows(16 * M), elements(16 * M), J_rows(54 * M), J_elements(54 * M);
  mk::batch_pose<W>(arm, Q.data(), M, 2.5, rows.data());
  mk::batch_pose<W>(arm, mk::BatchArray<const double>::elements(Qt.data(), M), M, 2.5,
                    mk::BatchArray<double>::elements(elements.data(), M));
  mk::batch_jacobian<W>(arm, Q.data(), M, 2.5, J_rows.data());
  mk::batch_jacobian<W>(arm, mk::BatchArray<const double>::elements(Qt.data(), M), M, 2.5,
                        mk::BatchArray<double>::elements(J_elements.data(), M));
  // A plain integer reads as one xi for every row (0 too: not a null pointer).
  std::vector<double> at_three(16 * M), at_zero(16 * M), at_zero_double(16 * M);
  mk::batch_pose<W>(arm, Q.data(), M, 3, at_three.data());
  mk::batch_pose<W>(arm, Q.data(), M, 0, at_zero.data());
  mk::batch_pose<W>(arm, Q.data(), M, 0.0, at_zero_double.data());
  EXPECT_EQ(at_zero, at_zero_double);
  EXPECT_NE(at_three, at_zero);
  for (std::size_t r = 0; r < M; ++r) {
    for (std::size_t k = 0; k < 16; ++k) EXPECT_EQ(rows[16 * r + k], elements[M * k + r]) << r << " " << k;
    for (std::size_t k = 0; k < 54; ++k) EXPECT_EQ(J_rows[54 * r + k], J_elements[M * k + r]) << r << " " << k;
  }
}

TYPED_TEST(BatchLanes, BadRowsGetTheirOwnStatus) {
  constexpr int W = TypeParam::value;
  const auto arm = mk::paper::prototype_arm<double, mk::Modal<11>>();
  std::mt19937_64 rng(13);
  const std::size_t M = 27;
  std::vector<double> Q = random_rows(arm, M, rng);
  std::vector<double> xi(M, 3.0);
  Q[9 * 2 + 4] = kNaN;                                     // a NaN joint
  Q[9 * 5 + 0] = std::numeric_limits<double>::infinity();  // an infinite one
  Q[9 * 8 + 8] = 1e300;                                    // finite, but the polynomials overflow
  xi[11] = 3.5;                                            // beyond the tip
  xi[12] = -0.1;
  xi[13] = kNaN;
  const std::vector<std::size_t> bad = {2, 5, 8, 11, 12, 13};
  std::vector<double> poses(16 * M), J(54 * M);
  std::vector<mk::Status> status(M), jacobian_status(M);
  EXPECT_EQ(mk::batch_pose<W>(arm, Q.data(), M, xi.data(), poses.data(), status.data()), M - bad.size());
  EXPECT_EQ(mk::batch_jacobian<W>(arm, Q.data(), M, xi.data(), J.data(), jacobian_status.data()), M - bad.size());
  for (std::size_t r = 0; r < M; ++r) {
    const bool is_bad = std::find(bad.begin(), bad.end(), r) != bad.end();
    typename decltype(arm)::Transform T;
    const mk::Status expected = mk::try_pose(arm, row(arm, Q.data(), r), xi[r], T);
    EXPECT_EQ(expected, is_bad ? mk::Status::invalid_input : mk::Status::ok) << r;
    EXPECT_EQ(status[r], expected) << r;
    EXPECT_EQ(jacobian_status[r], expected) << r;
    if (is_bad) {
      for (std::size_t k = 0; k < 16; ++k) EXPECT_TRUE(std::isnan(poses[16 * r + k])) << r;
      for (std::size_t k = 0; k < 54; ++k) EXPECT_TRUE(std::isnan(J[54 * r + k])) << r;
    } else {
      expect_same(Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(poses.data() + 16 * r), T.matrix(),
                  "good row " + std::to_string(r) + " beside bad ones");
    }
  }
}

// A row's status is the scalar call's for every kind: a point at xi depends only on the sections up
// to it, so a distal section's joints far outside its limits (or overflowing) do not spoil a proximal
// point, in a batch as in the scalar call; at the tip they do, in both.
template <class Arm>
void expect_statuses_of_distal_junk(const Arm& arm, const char* name) {
  std::mt19937_64 rng(21);
  const std::size_t M = 12, n = static_cast<std::size_t>(arm.num_joints()), last = n - 1;
  std::vector<double> Q = random_rows(arm, M, rng), xi(M);
  for (std::size_t r = 0; r < M; ++r) {
    Q[n * r + last] = r % 3 == 0 ? 1e300 : (r % 3 == 1 ? -50.0 : Q[n * r + last]);
    xi[r] = r < M / 2 ? 0.55 : double(arm.num_sections());
  }
  std::vector<double> poses(16 * M), J(6 * n * M);
  std::vector<mk::Status> status(M), jacobian_status(M);
  mk::batch_pose(arm, Q.data(), M, xi.data(), poses.data(), status.data());
  mk::batch_jacobian(arm, Q.data(), M, xi.data(), J.data(), jacobian_status.data());
  int ok_proximal = 0;
  for (std::size_t r = 0; r < M; ++r) {
    typename Arm::Transform T;
    typename Arm::Jacobian Jr(6, arm.num_joints());
    const mk::Status scalar = mk::try_pose(arm, row(arm, Q.data(), r), xi[r], T);
    EXPECT_EQ(status[r], scalar) << name << " row " << r << " at xi " << xi[r];
    EXPECT_EQ(jacobian_status[r], mk::try_jacobian(arm, row(arm, Q.data(), r), xi[r], Jr)) << name << " row " << r;
    if (scalar != mk::Status::ok) continue;
    ok_proximal += xi[r] < 1;
    // The same numbers where the point does not see the junk (tips of junk rows reach 1e61, where SIMD's
    // contractions differ by more than the rounding of a feasible arm).
    if (!(xi[r] < 1 || r % 3 == 2)) continue;
    expect_same(Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(poses.data() + 16 * r), T.matrix(),
                std::string(name) + " row " + std::to_string(r));
    expect_same(Eigen::Map<const Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor>>(J.data() + 6 * n * r, 6,
                                                                                            arm.num_joints()),
                Jr, std::string(name) + " Jacobian row " + std::to_string(r));
  }
  EXPECT_EQ(ok_proximal, int(M / 2)) << name << ": a proximal point never depends on the distal joints";
}

TEST(Batch, RowStatusesAreTheScalarCallsForEveryKind) {
  constexpr double kPi = 3.14159265358979323846;
  const auto t = mk::TendonPairsParametersd{}.with_length(0.12).with_radius(0.008).with_max_pull(0.012);
  const auto seg =
      mk::SegmentedSectionParametersd{}.with_rest_length(0.15).with_radius(0.0125).with_limits(0, 0.06).with_segments(
          3);
  const auto ext = mk::ExtensibleBendingParametersd{}.with_max_bend(kPi / 2).with_length_range(0.1, 0.14);
  const auto inext = mk::InextensibleBendingParametersd{}.with_length(0.12).with_max_bend(kPi / 2);
  using Tendon = mk::Arm<double, 2, mk::Modal<11>, mk::TendonPairs>;
  expect_statuses_of_distal_junk(mk::paper::prototype_arm<double, mk::Modal<11>>(), "extensors / msf11");
  expect_statuses_of_distal_junk(mk::paper::prototype_arm<double, mk::Exact>(), "extensors / exact");
  expect_statuses_of_distal_junk(mk::Arm<double, 2, mk::Modal<11>, mk::ExtensibleBending>({ext, ext}), "extensible");
  expect_statuses_of_distal_junk(mk::Arm<double, 2, mk::Exact, mk::InextensibleBending>({inext, inext}),
                                 "inextensible");
  expect_statuses_of_distal_junk(Tendon({t, t}), "tendon_pairs");
  expect_statuses_of_distal_junk(mk::Arm<double, 2, mk::Modal<11>, mk::SegmentedExtensors>({seg, seg}), "segmented");
  expect_statuses_of_distal_junk(mk::Arm<double, 2, mk::Exact, mk::SegmentedExtensors>({seg, seg}),
                                 "segmented / exact");
  expect_statuses_of_distal_junk(mk::RoutedArm<Tendon>(Tendon({t, t})), "tendon_pairs routed");
}

TYPED_TEST(BatchLanes, ThreadsChangeNoBit) {
  constexpr int W = TypeParam::value;
  const auto arm = mk::paper::prototype_arm<double, mk::Modal<11>>();
  std::mt19937_64 rng(14);
  const std::size_t M = 1003;
  const std::vector<double> Q = random_rows(arm, M, rng);
  std::vector<double> xi(M);
  for (std::size_t r = 0; r < M; ++r) xi[r] = 3.0 * double(r % 97) / 96.0;
  std::vector<double> P1(16 * M), J1(54 * M);
  std::vector<mk::Status> s1(M);
  mk::batch_pose<W>(arm, Q.data(), M, xi.data(), P1.data(), s1.data());
  mk::batch_jacobian<W>(arm, Q.data(), M, xi.data(), J1.data());
  for (unsigned threads : {1u, 2u, 3u}) {
    mk::Workers workers(threads);
    ASSERT_EQ(workers.size(), threads);
    std::vector<double> P(16 * M), J(54 * M);
    std::vector<mk::Status> s(M);
    EXPECT_EQ(mk::batch_pose<W>(workers, arm, Q.data(), M, xi.data(), P.data(), s.data()), M);
    EXPECT_EQ(mk::batch_jacobian<W>(workers, arm, Q.data(), M, xi.data(), J.data()), M);
    EXPECT_EQ(std::memcmp(P.data(), P1.data(), P.size() * sizeof(double)), 0) << threads << " threads";
    EXPECT_EQ(std::memcmp(J.data(), J1.data(), J.size() * sizeof(double)), 0) << threads << " threads";
    EXPECT_EQ(s, s1);
  }
}

TEST(Batch, PositionSolvesAreTheScalarSolves) {
  const auto arm = mk::paper::prototype_arm<double, mk::Modal<11>>();
  std::mt19937_64 rng(15);
  const std::size_t M = 40;
  const std::vector<double> Qt = random_rows(arm, M, rng);
  std::vector<double> poses(16 * M), targets(3 * M);
  mk::batch_pose(arm, Qt.data(), M, 3.0, poses.data());
  for (std::size_t r = 0; r < M; ++r)
    for (std::size_t i = 0; i < 3; ++i) targets[3 * r + i] = poses[16 * r + 4 * i + 3];
  targets[3 * 7 + 1] = kNaN;  // a bad target
  targets[3 * 9 + 2] = 5.0;   // out of reach
  const std::vector<double> q0(9, 0.0);
  std::vector<double> Q(9 * M), Q2(9 * M);
  std::vector<mk::BatchSolution> solutions(M), solutions2(M);
  const std::size_t converged =
      mk::batch_solve_position(arm, targets.data(), M, q0.data(), 0, Q.data(), solutions.data());
  mk::Workers workers(2);
  EXPECT_EQ(mk::batch_solve_position(workers, arm, targets.data(), M, q0.data(), 0, Q2.data(), solutions2.data()),
            converged);
  EXPECT_EQ(converged, M - 2);
  EXPECT_EQ(std::memcmp(Q.data(), Q2.data(), Q.size() * sizeof(double)), 0);
  for (std::size_t r = 0; r < M; ++r) {
    const Eigen::Vector3d target(targets[3 * r], targets[3 * r + 1], targets[3 * r + 2]);
    const auto expected = mk::solve_position(arm, target, arm.zero_joints());
    EXPECT_EQ(solutions[r].status, expected.status) << r;
    EXPECT_EQ(solutions2[r].status, expected.status) << r;
    EXPECT_EQ(solutions[r].iterations, expected.iterations) << r;
    EXPECT_TRUE(row(arm, Q.data(), r) == expected.q) << r;
    EXPECT_TRUE(mk::within_limits(arm, row(arm, Q.data(), r))) << r;
  }
  EXPECT_EQ(solutions[7].status, mk::SolveStatus::invalid_input);
  EXPECT_EQ(solutions[9].status, mk::SolveStatus::unreachable);
}

}  // namespace
