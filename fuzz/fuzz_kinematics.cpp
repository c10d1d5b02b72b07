// libFuzzer target: arbitrary bytes become an arm (every section kind, exact and msf11, a routed
// tendon arm and the paper's prototype), q, xi, a position target and a batch of four rows, some
// poisoned (NaN, infinity, huge, out of limits) beside good ones. The contract's invariants are
// checked (docs/contract.md); a violation aborts, which libFuzzer reports.
// Build and run: bash scripts/fuzz.sh [seconds]
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>

#include "modalkin/batch/batch.hpp"
#include "modalkin/modalkin.hpp"
#include "modalkin/paper/prototype.hpp"

namespace mk = modalkin;

namespace {

constexpr int kValues = 20;  // 9 joints, xi, 3 target coordinates, 4 row poisons, 3 row offsets
constexpr std::size_t kRows = 4;

// Aborts naming the invariant's line, which libFuzzer's report then shows.
#define require(invariant)                                                                      \
  do {                                                                                          \
    if (!(invariant)) {                                                                         \
      std::fprintf(stderr, "fuzz_kinematics.cpp:%d: %s does not hold\n", __LINE__, #invariant); \
      std::abort();                                                                             \
    }                                                                                           \
  } while (false)

double poison(double code, double good) {
  if (!std::isfinite(code)) return code;  // NaN or an infinity: itself the poison
  switch (static_cast<int>(std::fmod(std::fabs(code), 6.0))) {
    case 1: return std::numeric_limits<double>::quiet_NaN();
    case 2: return INFINITY;
    case 3: return 1e300;
    case 4: return -good - 1.0;  // out of its limits
    default: return good;
  }
}

template <class Arm>
void check(const Arm& arm, const double* v) {
  const int n = arm.num_joints();
  typename Arm::Joints q(n);
  for (int j = 0; j < n; ++j) q[j] = v[j % 9];
  const double xi = v[9];
  typename Arm::Transform T = Arm::Transform::Identity();
  typename Arm::Jacobian J(6, n);
  const mk::Status sp = mk::try_pose(arm, q, xi, T);
  const mk::Status sj = mk::try_jacobian(arm, q, xi, J);
  const bool valid_in = q.allFinite() && xi >= 0 && xi <= arm.num_sections();
  if (!valid_in) require(sp == mk::Status::invalid_input && sj == mk::Status::invalid_input);  // bad input accepted
  if (sp == mk::Status::ok) require(T.matrix().allFinite());                                   // NaN out
  if (sj == mk::Status::ok) require(J.allFinite() && sp == mk::Status::ok);                    // J without a pose

  // Batch rows: each row's status and pose are the scalar call's, whatever its neighbours hold.
  std::vector<double> Q(kRows * static_cast<std::size_t>(n)), poses(16 * kRows), xis(kRows);
  for (std::size_t r = 0; r < kRows; ++r) {
    for (int j = 0; j < n; ++j) Q[r * n + j] = q[j] + (r > 0 ? 1e-3 * v[17 + (r - 1) % 3] : 0.0);
    Q[r * n + (r % n)] = poison(v[13 + r], Q[r * n + (r % n)]);
    xis[r] = r == 3 ? poison(v[16], xi) : xi;
  }
  mk::Status status[kRows];
  const std::size_t good = mk::batch_pose(arm, Q.data(), kRows, xis.data(), poses.data(), status);
  std::size_t counted = 0;
  for (std::size_t r = 0; r < kRows; ++r) {
    typename Arm::Joints row(n);
    for (int j = 0; j < n; ++j) row[j] = Q[r * n + j];
    typename Arm::Transform Tr;
    const mk::Status scalar = mk::try_pose(arm, row, xis[r], Tr);
    require(status[r] == scalar);
    counted += scalar == mk::Status::ok;
    if (scalar != mk::Status::ok) continue;
    for (int i = 0; i < 16; ++i) {
      const double a = poses[16 * r + i], b = Tr.matrix()(i / 4, i % 4);  // row-major rows
      require(std::isfinite(a) && std::fabs(a - b) <= 1e-9 * (1.0 + std::fabs(b)));
    }
  }
  require(good == counted);

  // Position IK: a feasible answer, a status in range, a reason unless converged, and `unreachable`
  // only beyond the reach bound.
  mk::PositionOptions options;
  options.max_iterations = 30;
  options.restarts = 1;
  const Eigen::Vector3d target(v[10], v[11], v[12]);
  const auto r = mk::solve_position(arm, target, q, options);
  require(mk::within_limits(arm, r.q));
  require(static_cast<int>(r.status) <= static_cast<int>(mk::SolveStatus::search_exhausted));
  require(r.ok() || r.detail[0] != '\0');
  // Finite unless invalid, or the distance itself is beyond the double range (a target near 1e308).
  if (r.status != mk::SolveStatus::invalid_input && target.cwiseAbs().maxCoeff() < 1e300) {
    require(std::isfinite(r.position_error));
  }
  if (r.status == mk::SolveStatus::unreachable) {
    const mk::ReachBound bound = mk::reach_bound(arm);
    require(bound.known && (target - mk::chain_of(arm).base().translation()).norm() > bound.distance);
  }
}

template <class Model>
void check_every_kind(int which, const double* v) {
  constexpr double kPi = 3.14159265358979323846;
  static const mk::Arm<double, 3, Model, mk::Extensors> extensors = mk::paper::prototype_arm<double, Model>();
  static const auto extensible = mk::Arm<double, 2, Model, mk::ExtensibleBending>(
      {mk::ExtensibleBendingParametersd{}.with_max_bend(kPi / 2).with_length_range(0.1, 0.14),
       mk::ExtensibleBendingParametersd{}.with_max_bend(kPi / 2).with_length_range(0.1, 0.14)});
  static const auto inextensible = mk::Arm<double, 3, Model, mk::InextensibleBending>(
      {mk::InextensibleBendingParametersd{}.with_length(0.12).with_max_bend(kPi / 2),
       mk::InextensibleBendingParametersd{}.with_length(0.12).with_max_bend(kPi / 2),
       mk::InextensibleBendingParametersd{}.with_length(0.12).with_max_bend(kPi / 2)});
  static const auto t = mk::TendonPairsParametersd{}.with_length(0.12).with_radius(0.008).with_max_pull(0.012);
  using Tendon = mk::Arm<double, 2, Model, mk::TendonPairs>;
  static const Tendon tendon({t, t});
  static const mk::RoutedArm<Tendon> routed(tendon);
  static const auto s =
      mk::SegmentedSectionParametersd{}.with_rest_length(0.15).with_radius(0.0125).with_limits(0, 0.06).with_segments(
          3);
  static const auto segmented = mk::Arm<double, 2, Model, mk::SegmentedExtensors>({s, s});
  static const auto runtime =
      mk::Arm<double, Eigen::Dynamic, Model, mk::TendonPairs>(std::vector<mk::TendonPairsParametersd>{t, t, t});
  switch (which % 7) {
    case 0: check(extensors, v); break;
    case 1: check(extensible, v); break;
    case 2: check(inextensible, v); break;
    case 3: check(tendon, v); break;
    case 4: check(routed, v); break;
    case 5: check(segmented, v); break;
    default: check(runtime, v); break;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  double v[kValues] = {0.03, 0.03, 0.03, 0.03, 0.03, 0.03, 0.03, 0.03, 0.03, 3.0,
                       0.1,  0.1,  0.3,  0,    0,    0,    0,    1,    -1,   0.5};
  std::memcpy(v, data + 1, size - 1 < sizeof v ? size - 1 : sizeof v);
  if (data[0] & 0x80) {
    check_every_kind<mk::Modal<11>>(data[0], v);
  } else {
    check_every_kind<mk::Exact>(data[0], v);
  }
  return 0;
}
