// libFuzzer target: arbitrary bytes become q, xi and an IK target for the prototype arm (modal and
// exact models). The contract's invariants are checked; a violation aborts, which libFuzzer reports.
// Build and run: bash scripts/fuzz.sh [seconds]
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "modalkin/modalkin.hpp"
#include "modalkin/paper/prototype.hpp"

namespace mk = modalkin;

namespace {

template <class Model>
void check(const double* v) {
  static const auto arm = mk::paper::prototype_arm<double, Model>();
  using Arm = mk::Arm<double, 3, Model>;
  typename Arm::Joints q;
  for (int j = 0; j < 9; ++j) q[j] = v[j];
  const double xi = v[9];
  typename Arm::Transform T = Arm::Transform::Identity();
  typename Arm::Jacobian J;
  const mk::Status sp = mk::try_pose(arm, q, xi, T);
  const mk::Status sj = mk::try_jacobian(arm, q, xi, J);
  const bool valid_in = q.allFinite() && xi >= 0 && xi <= 3;
  if (!valid_in && (sp == mk::Status::ok || sj == mk::Status::ok)) std::abort();  // accepted bad input
  if (sp == mk::Status::ok && !T.matrix().allFinite()) std::abort();              // NaN out of finite in
  if (sj == mk::Status::ok && !J.allFinite()) std::abort();
  if (sp != mk::Status::ok && sj == mk::Status::ok) std::abort();  // J without a pose
  mk::PositionOptions options;
  options.max_iterations = 30;
  options.restarts = 1;
  const auto r = mk::solve_position(arm, Eigen::Vector3d(v[10], v[11], v[12]), q, options);
  if (!mk::within_limits(arm, r.q)) std::abort();  // unrealizable answer
  if (static_cast<int>(r.status) > 4) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  double v[13] = {0.03, 0.03, 0.03, 0.03, 0.03, 0.03, 0.03, 0.03, 0.03, 3.0, 0.1, 0.1, 0.3};
  std::memcpy(v, data, size < sizeof v ? size : sizeof v);
  check<mk::Modal<11>>(v);
  check<mk::Exact>(v);
  return 0;
}
