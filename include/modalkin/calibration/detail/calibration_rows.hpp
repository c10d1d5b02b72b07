#pragma once
// Every observation's whitened residual at parameters theta and its Jacobian d r / d theta, by forward
// AutoDiff through the arm built in an autodiff scalar (parameter_set.hpp): the same kinematics the
// arm runs, so the derivative is exact for any kind, model and parameter. theta is seeded in chunks of
// kChunk (one arm per chunk, every sample through each), so that one fixed-size scalar type serves any
// number of parameters without a heap allocation per operation.
//
// Residuals as in shape sensing (docs/sensing.md): (p - p_measured) / position_sigma, and for a frame
// e / rotation_sigma with e = Log(R_measured^T R); de = Jl^-1(e) R_measured^T omega, omega = vee(dR R^T).
// Each observation's block is weighed by Huber's loss on its norm d, and the Gauss-Newton normal
// equations are accumulated block by block: no matrix grows with the sample count.

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <vector>

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "modalkin/calibration/detail/parameter_set.hpp"
#include "modalkin/kinematics/kinematics.hpp"

namespace modalkin::detail {

inline constexpr int kChunk = 8;
using ChunkScalar = Eigen::AutoDiffScalar<Eigen::Matrix<double, kChunk, 1>>;

inline double value_of(double x) noexcept { return x; }
inline double value_of(const ChunkScalar& x) noexcept { return x.value(); }

// One observation's residual rows (the first `rows` of r: 6 for a frame, 3 for a point) at `arm`, and
// with S the chunk scalar, its derivative columns [first, first + width) of J.
template <class ArmS>
int observation_rows(const ArmS& arm, const typename ArmS::Joints& q, double xi, const Eigen::Isometry3d& offset,
                     bool frame, const Eigen::Isometry3d& measured, const CalibrationOptions& options,
                     Eigen::Matrix<double, 6, 1>& r, Eigen::MatrixXd* J = nullptr, int first = 0, int width = 0) {
  using S = typename ArmS::Scalar;
  using Vector3S = Eigen::Matrix<S, 3, 1>;
  using Matrix3S = Eigen::Matrix<S, 3, 3>;
  const auto T = pose(arm, q, S(xi), JointFrame::before_offset);
  const Vector3S p = T.translation() + T.linear() * offset.translation().cast<S>();
  const Matrix3S R = T.linear() * offset.linear().cast<S>();
  Eigen::Vector3d p_value;
  Eigen::Matrix3d R_value;
  for (int i = 0; i < 3; ++i) {
    p_value[i] = value_of(p[i]);
    for (int c = 0; c < 3; ++c) R_value(i, c) = value_of(R(i, c));
  }
  const double wp = 1.0 / options.position_sigma, wr = 1.0 / options.rotation_sigma;
  r.head<3>() = wp * (p_value - measured.translation());
  const Eigen::Matrix3d Rm = measured.linear();
  Eigen::Vector3d e = Eigen::Vector3d::Zero();
  if (frame) {
    e = rotation_log<double>(Rm.transpose() * R_value);
    r.tail<3>() = wr * e;
  }
  if constexpr (!std::is_same_v<S, double>) {
    if (J != nullptr) {
      const Eigen::Matrix3d rotation_rows = wr * inverse_left_jacobian(e) * Rm.transpose();
      for (int c = 0; c < width; ++c) {
        Eigen::Matrix3d dR;
        for (int i = 0; i < 3; ++i) {
          (*J)(i, first + c) = wp * p[i].derivatives()[c];
          for (int k = 0; k < 3; ++k) dR(i, k) = R(i, k).derivatives()[c];
        }
        if (!frame) continue;
        const Eigen::Matrix3d W = dR * R_value.transpose();
        const Eigen::Vector3d omega(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1));
        J->block<3, 1>(3, first + c) = rotation_rows * (0.5 * omega);
      }
    }
  }
  return frame ? 6 : 3;
}

// One observation at the solution or on the way there.
struct BlockResidual {
  double norm = 0;       // d = |r|, whitened
  double position2 = 0;  // |p - p_measured|^2, m^2
  double rotation2 = 0;  // |e|^2, rad^2
  int rows = 0;
};

// Huber's loss rho(d^2) and its weight rho'(d^2): d^2 up to k, 2 k d - k^2 beyond.
inline double huber_loss(double d, double k) noexcept { return k <= 0 || d <= k ? d * d : 2 * k * d - k * k; }
inline double huber_weight(double d, double k) noexcept { return k <= 0 || d <= k ? 1.0 : k / d; }

struct Accumulated {
  double cost = 0;                    // sum of Huber losses
  Eigen::MatrixXd normal;             // sum of w J^T J
  Eigen::VectorXd gradient;           // sum of w J^T r
  std::vector<BlockResidual> blocks;  // sample by sample, frames then points
};

// Visits every observation of every sample: f(sample, frame, xi, offset, measured in world).
template <class F>
void for_each_observation(const CalibrationSamples<double>& samples, F&& f) {
  for (std::size_t s = 0; s < samples.size(); ++s) {
    const auto& obs = samples[s].observations;
    for (const auto& o : obs.frames) f(s, true, o.xi, o.offset, Eigen::Isometry3d(obs.world_from_tracker * o.measured));
    for (const auto& o : obs.points) {
      Eigen::Isometry3d offset = Eigen::Isometry3d::Identity(), measured = Eigen::Isometry3d::Identity();
      offset.translation() = o.offset;
      measured.translation() = obs.world_from_tracker * o.measured;
      f(s, false, o.xi, offset, measured);
    }
  }
}

// The residuals at theta and, with `jacobian`, the weighed normal equations. Throws
// std::invalid_argument when theta is no valid arm.
// Blocks flagged in `excluded` (set aside as outliers) are evaluated but weigh nothing.
template <class A>
Accumulated accumulate(const A& nominal, const ParameterSet<A>& set, const std::vector<double>& theta,
                       const CalibrationSamples<double>& samples, const CalibrationOptions& options, bool jacobian,
                       const std::vector<bool>* excluded = nullptr) {
  const int n = set.size();
  Accumulated out;
  const auto arm = set.template arm<double>(nominal, theta);
  using ArmD = std::decay_t<decltype(arm)>;
  using ArmAD = RebindScalar_t<A, ChunkScalar>;
  // Chunk c seeds theta[c kChunk ...] as the derivative directions of one arm.
  const int chunks = jacobian ? (n + kChunk - 1) / kChunk : 0;
  std::vector<std::vector<ChunkScalar>> seeded(static_cast<std::size_t>(chunks));
  std::vector<ArmAD> chunk_arms;
  for (int c = 0; c < chunks; ++c) {
    auto& theta_c = seeded[static_cast<std::size_t>(c)];
    theta_c.assign(theta.begin(), theta.end());
    for (int j = c * kChunk; j < std::min(n, (c + 1) * kChunk); ++j)
      theta_c[static_cast<std::size_t>(j)] = ChunkScalar(theta[static_cast<std::size_t>(j)], kChunk, j - c * kChunk);
    chunk_arms.push_back(set.template arm<ChunkScalar>(nominal, theta_c));
  }
  if (jacobian) {
    out.normal = Eigen::MatrixXd::Zero(n, n);
    out.gradient = Eigen::VectorXd::Zero(n);
  }
  typename ArmD::Joints q(arm.num_joints());
  typename ArmAD::Joints q_ad(arm.num_joints());
  Eigen::MatrixXd J(6, n);
  Eigen::Matrix<double, 6, 1> r;
  std::size_t joints_of = samples.size();
  for_each_observation(
      samples,
      [&](std::size_t s, bool frame, double xi, const Eigen::Isometry3d& offset, const Eigen::Isometry3d& measured) {
        if (joints_of != s) {
          set.joints(samples[s].command, theta, q);
          joints_of = s;
        }
        const int rows = observation_rows(arm, q, xi, offset, frame, measured, options, r);
        BlockResidual b;
        b.rows = rows;
        b.norm = r.head(rows).norm();
        b.position2 = r.head<3>().squaredNorm() * options.position_sigma * options.position_sigma;
        b.rotation2 = frame ? r.tail<3>().squaredNorm() * options.rotation_sigma * options.rotation_sigma : 0.0;
        const double k = options.huber * std::sqrt(double(rows));
        const bool counted = excluded == nullptr || !(*excluded)[out.blocks.size()];
        out.blocks.push_back(b);
        if (!counted) return;
        out.cost += huber_loss(b.norm, k);
        if (!jacobian) return;
        for (int c = 0; c < chunks; ++c) {
          set.joints(samples[s].command, seeded[static_cast<std::size_t>(c)], q_ad);
          Eigen::Matrix<double, 6, 1> unused;
          observation_rows(chunk_arms[static_cast<std::size_t>(c)], q_ad, xi, offset, frame, measured, options, unused,
                           &J, c * kChunk, std::min(kChunk, n - c * kChunk));
        }
        const double w = huber_weight(b.norm, k);
        out.normal.noalias() += w * J.topRows(rows).transpose() * J.topRows(rows);
        out.gradient.noalias() += w * J.topRows(rows).transpose() * r.head(rows);
      });
  return out;
}

}  // namespace modalkin::detail
