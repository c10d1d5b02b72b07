#pragma once
// A start for shape sensing that needs no previous estimate: each section read in closed form from the
// tracked frame at its tip (sensing/observations.hpp), taken relative to the base that the sections
// before it, read the same way, give; sections with no tracked tip start straight. A section's tip
// frame is a FrameObservation at xi = k + 1, or three or more PointObservations there that are not
// on one line (their rigid fit: Kabsch's, through the SVD of their cross-covariance).

#include <cmath>

#include <Eigen/SVD>

#include "modalkin/kinematics/pose.hpp"
#include "modalkin/sensing/observations.hpp"
#include "modalkin/shape/conversions.hpp"

namespace modalkin::detail {

// The world-frame tip frame of the section ending at xi = tip, when the observations hold it.
template <class Scalar>
bool observed_tip_frame(const Observations<Scalar>& obs, const Scalar& tip,
                        Eigen::Transform<Scalar, 3, Eigen::Isometry>& T) {
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  for (const auto& o : obs.frames) {
    if (o.xi != tip) continue;
    T = obs.world_from_tracker * o.measured * o.offset.inverse();
    return true;
  }
  int count = 0;
  Vector3 mean_offset = Vector3::Zero(), mean_measured = Vector3::Zero();
  for (const auto& o : obs.points) {
    if (o.xi != tip) continue;
    ++count;
    mean_offset += o.offset;
    mean_measured += obs.world_from_tracker * o.measured;
  }
  if (count < 3) return false;
  mean_offset /= Scalar(count);
  mean_measured /= Scalar(count);
  Matrix3 H = Matrix3::Zero();
  for (const auto& o : obs.points) {
    if (o.xi == tip) H += (o.offset - mean_offset) * (obs.world_from_tracker * o.measured - mean_measured).transpose();
  }
  const Eigen::JacobiSVD<Matrix3> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  if (!(svd.singularValues()[1] > Scalar(1e-12) * svd.singularValues()[0])) return false;  // on one line
  Matrix3 flip = Matrix3::Identity();
  flip(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < Scalar(0) ? Scalar(-1) : Scalar(1);
  T.setIdentity();
  T.linear() = svd.matrixV() * flip * svd.matrixU().transpose();
  T.translation() = mean_measured - T.linear() * mean_offset;
  return true;
}

// Section joints q whose configuration is (b, s) (s ignored by a kind whose length is held): Gauss-
// Newton on the kind's own map from q, so that every kind, linear or not, needs no inverse written.
template <class Kind, class Map, class Joints>
void joints_for_configuration(const Map& map, const Eigen::Matrix<typename Joints::Scalar, 2, 1>& b,
                              const typename Joints::Scalar& s, Joints& q) noexcept {
  using Scalar = typename Joints::Scalar;
  constexpr int kDof = Kind::kDof;
  const Scalar length_weight = Scalar(1) / s;  // a length error in parts of the length, as radians
  for (int iteration = 0; iteration < 30; ++iteration) {
    const Configuration<Scalar> c = Kind::configuration(map, q);
    const auto D = Kind::configuration_jacobian(map, q);
    Eigen::Matrix<Scalar, 3, kDof> rows;
    rows << D.row(0), D.row(1), length_weight * (D.row(2) + D.row(3));
    const Eigen::Matrix<Scalar, 3, 1> error(c.bx - b[0], c.by - b[1], length_weight * (c.arc_length() - s));
    Eigen::Matrix<Scalar, kDof, kDof> normal = rows.transpose() * rows;
    normal.diagonal().array() += Scalar(1e-14) * (Scalar(1) + normal.diagonal().maxCoeff());
    const Eigen::Matrix<Scalar, kDof, 1> step = normal.ldlt().solve(rows.transpose() * error);
    Joints next = q - step;
    Scalar shrink(1);
    while (!std::isfinite(Kind::configuration(map, next).bx) && shrink > Scalar(1e-6)) {  // beyond the map's domain
      shrink /= Scalar(2);
      next = q - shrink * step;
    }
    if (!std::isfinite(Kind::configuration(map, next).bx)) return;
    q = next;
    if (step.norm() <= Scalar(1e-15) * (Scalar(1) + q.norm())) return;
  }
}

// Chain joints q read from the tracked section tips, section by section, a kind whose map leaves
// the length fixed reading b alone; a section with no tracked tip starts in the middle of its limits
// (straight, half extended).
template <class C>
void first_reading(const C& chain, const Observations<typename C::Scalar>& obs, typename C::Joints& q) noexcept {
  using Scalar = typename C::Scalar;
  using Kind = typename C::Kind;
  using Transform = typename C::Transform;
  for (int k = 0; k < chain.num_sections(); ++k) {
    typename C::SectionJoints lower, upper;
    Kind::limits(chain.sections()[static_cast<std::size_t>(k)], lower, upper);
    q.template segment<C::kDof>(C::kDof * k) = (lower + upper) / Scalar(2);
  }
  for (int k = 0; k < chain.num_sections(); ++k) {
    Transform tip, base;
    if (!observed_tip_frame(obs, Scalar(k + 1), tip)) continue;
    if (try_pose(chain, q, Scalar(k), base, JointFrame::after_offset) != Status::ok) return;
    const auto& map = chain.configuration_map(k);
    typename C::SectionJoints qk = q.template segment<C::kDof>(C::kDof * k);
    const bool held_length = Kind::configuration_jacobian(map, qk).template bottomRows<2>().isZero(Scalar(0));
    const Scalar length = held_length ? Kind::configuration(map, qk).arc_length() : Scalar(0);
    const SectionFit<Scalar> fit = read_section(Transform(base.inverse() * tip), length);
    if (!fit.b.allFinite() || !(fit.s > Scalar(0))) continue;
    joints_for_configuration<Kind>(map, fit.b, fit.s, qk);
    q.template segment<C::kDof>(C::kDof * k) = qk;
  }
}

}  // namespace modalkin::detail
