#pragma once
// A brute-force Lagrangian of any arm, written from docs/dynamics.md's energies alone and sharing
// nothing with include/modalkin/dynamics/ but the physical parameters' fields: the kinetic energy
// summed over many slices by Simpson's rule, each slice's velocity by Eigen's AutoDiff through the
// library's pose; M by polarisation of that energy (exact for a quadratic form); h by seven-point
// central differences of the Lagrangian. What the recursive dynamics is tested against.

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "modalkin/dynamics/arm_dynamics.hpp"
#include "modalkin/kinematics/pose.hpp"

namespace modalkin::test {

template <class A>
class BruteForceLagrangian {
 public:
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;
  using Joints = Eigen::VectorXd;
  using Matrix = Eigen::MatrixXd;
  using Matrix4 = Eigen::Matrix4d;

  BruteForceLagrangian(const ArmDynamics<A>& dyn, int slices = 400)
      : dyn_(dyn), arm_ad_(dyn.arm().template cast<AD>()), slices_(slices) {}

  // T(q, v) = 1/2 sum of tr(G_dot J G_dot^T) over slices and tip bodies.
  double kinetic(const Joints& q, const Joints& v) const {
    double T = 0;
    for (int k = 0; k < dyn_.num_sections(); ++k) {
      const auto& p = dyn_.physics(k);
      const Eigen::Vector3d& I = p.slice_inertia;  // second moments: Sx = (Iy + Iz - Ix) / 2, ...
      const Eigen::Vector4d J((I[1] + I[2] - I[0]) / 2, (I[0] + I[2] - I[1]) / 2, (I[0] + I[1] - I[2]) / 2, p.mass);
      for (int i = 0; i <= slices_; ++i) {
        const double w = simpson_weight(i);
        const Matrix4 Gd = point_velocity(q, v, k, double(i) / slices_);
        T += 0.5 * w * (Gd * J.asDiagonal() * Gd.transpose()).trace();
      }
      const auto& b = dyn_.tip_body(k);
      if (b.mass > 0) {
        const Matrix4 Gd = frame_velocity(q, v, double(k + 1), JointFrame::after_offset);
        // Body: integral over its mass of |d/dt (R x + p)|^2, x = c + y, y about c with second moments
        // Sigma_b = tr(I)/2 - I: the energy of [R p] acting on (x, 1).
        Eigen::Matrix4d Jb = Eigen::Matrix4d::Zero();
        Jb.topLeftCorner<3, 3>() =
            b.inertia.trace() / 2 * Eigen::Matrix3d::Identity() - b.inertia + b.mass * b.center * b.center.transpose();
        Jb.topRightCorner<3, 1>() = b.mass * b.center;
        Jb.bottomLeftCorner<1, 3>() = b.mass * b.center.transpose();
        Jb(3, 3) = b.mass;
        T += 0.5 * (Gd * Jb * Gd.transpose()).trace();
      }
    }
    return T;
  }

  // V(q) = gravity (sum of -m g . p) + elasticity on (b, s) + joint springs + limit penalty.
  double potential(const Joints& q) const {
    double V = 0;
    const Eigen::Vector3d g = dyn_.gravity();
    const Eigen::VectorXd zero_v = Eigen::VectorXd::Zero(q.size());
    for (int k = 0; k < dyn_.num_sections(); ++k) {
      const auto& p = dyn_.physics(k);
      for (int i = 0; i <= slices_; ++i) {
        const Eigen::Vector3d x = point_position(q, k, double(i) / slices_);
        V -= simpson_weight(i) * p.mass * g.dot(x);
      }
      const auto& b = dyn_.tip_body(k);
      if (b.mass > 0) {
        const auto T = modalkin::pose(dyn_.arm(), typename A::Joints(q), double(k + 1), JointFrame::after_offset);
        V -= b.mass * g.dot(T * b.center);
      }
      const typename A::SectionJoints qk = q.template segment<A::kDof>(A::kDof * k);
      const auto c = A::Kind::configuration(dyn_.arm().section(k), qk);
      const double s = c.s_rest + c.s_extension, b2 = c.bx * c.bx + c.by * c.by;
      const double s0 = p.rest_arc_length;  // the tests give it
      V += 0.5 * p.bending_stiffness * b2 / s + 0.5 * p.axial_stiffness * (s - s0) * (s - s0);
      typename A::SectionJoints lo, hi;
      A::Kind::limits(dyn_.arm().section(k), lo, hi);
      // The penalty on the distance to the feasible set: a box, or for the bending kinds the disk
      // |b| <= max_bend (the box's first two corners) times the box of what follows.
      const int first_boxed = A::Kind::kBoxLimits ? 0 : 2;
      if (!A::Kind::kBoxLimits) {
        const double over = std::max(0.0, std::hypot(qk[0], qk[1]) - hi[0]);
        V += 0.5 * p.limit_stiffness * over * over;
      }
      for (int m = 0; m < A::kDof; ++m) {
        V += 0.5 * p.joint_stiffness[m] * qk[m] * qk[m];
        if (m < first_boxed) continue;
        const double over = qk[m] > hi[m] ? qk[m] - hi[m] : (qk[m] < lo[m] ? qk[m] - lo[m] : 0.0);
        V += 0.5 * p.limit_stiffness * over * over;
      }
    }
    return V;
  }

  Matrix mass_matrix(const Joints& q) const {
    const int n = static_cast<int>(q.size());
    Matrix M(n, n);
    std::vector<double> diag(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) diag[static_cast<std::size_t>(i)] = kinetic(q, unit(n, i));
    for (int i = 0; i < n; ++i) {
      M(i, i) = 2 * diag[static_cast<std::size_t>(i)];
      for (int j = 0; j < i; ++j) {
        M(i, j) = M(j, i) =
            kinetic(q, unit(n, i) + unit(n, j)) - diag[static_cast<std::size_t>(i)] - diag[static_cast<std::size_t>(j)];
      }
    }
    return M;
  }

  // dT/dv = M v, by polarisation: T is quadratic in v, so dT/dv_i = (T(v + e_i) - T(v - e_i)) / 2.
  Joints momentum(const Joints& q, const Joints& v) const {
    Joints p(q.size());
    for (int i = 0; i < q.size(); ++i) {
      const Joints e = unit(static_cast<int>(q.size()), i);
      p[i] = (kinetic(q, v + e) - kinetic(q, v - e)) / 2;
    }
    return p;
  }

  // h = d/dt(dT/dv) - dT/dq + dV/dq + D v at zero acceleration; step[j] is joint j's difference step.
  Joints bias_forces(const Joints& q, const Joints& v, const Joints& step) const {
    const int n = static_cast<int>(q.size());
    const double fastest = v.cwiseAbs().cwiseQuotient(step).maxCoeff();  // along v, no joint past its step
    Joints h =
        fastest > 0 ? derivative([&](double t) { return momentum(q + t * v, v); }, 1.0 / fastest) : Joints::Zero(n);
    for (int i = 0; i < n; ++i) {
      const Joints e = unit(n, i) * step[i];
      h[i] -= derivative([&](double t) { return Joints::Constant(1, kinetic(q + t * e, v)); }, 1.0)[0] / step[i];
      h[i] += derivative([&](double t) { return Joints::Constant(1, potential(q + t * e)); }, 1.0)[0] / step[i];
      h[i] += dyn_.physics(i / A::kDof).joint_damping[i % A::kDof] * v[i];
    }
    return h;
  }

 private:
  double simpson_weight(int i) const {
    const double h = 1.0 / slices_;
    return (i == 0 || i == slices_) ? h / 3 : (i % 2 == 1 ? 4 * h / 3 : 2 * h / 3);
  }
  static Joints unit(int n, int i) { return Joints::Unit(n, i); }

  // f'(0) by the seven-point central difference with step h (error h^6 f^(7) / 140).
  template <class F>
  static Joints derivative(F&& f, double h) {
    return (-f(-3 * h) + 9 * f(-2 * h) - 45 * f(-h) + 45 * f(h) - 9 * f(2 * h) + f(3 * h)) / (60 * h);
  }

  // A point of section k at local xi: inside, at its base (after the previous offset), at its tip
  // (before its own offset).
  static std::pair<double, JointFrame> location(int k, double local) {
    if (local >= 1.0) return {double(k + 1), JointFrame::before_offset};
    return {k + local, JointFrame::after_offset};
  }

  Matrix4 frame_velocity(const Joints& q, const Joints& v, double xi, JointFrame frame) const {
    typename decltype(arm_ad_)::Joints q_ad(q.size());
    for (int j = 0; j < q.size(); ++j) q_ad[j] = AD(q[j], Eigen::Matrix<double, 1, 1>(v[j]));
    const auto T = modalkin::pose(arm_ad_, q_ad, AD(xi), frame);
    Matrix4 Gd = Matrix4::Zero();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c) Gd(r, c) = T.matrix()(r, c).derivatives()[0];
    }
    return Gd;
  }
  Matrix4 point_velocity(const Joints& q, const Joints& v, int k, double local) const {
    const auto [xi, frame] = location(k, local);
    return frame_velocity(q, v, xi, frame);
  }
  Eigen::Vector3d point_position(const Joints& q, int k, double local) const {
    const auto [xi, frame] = location(k, local);
    return modalkin::pose(dyn_.arm(), typename A::Joints(q), xi, frame).translation();
  }

  const ArmDynamics<A>& dyn_;
  decltype(std::declval<const A&>().template cast<AD>()) arm_ad_;
  int slices_;
};

}  // namespace modalkin::test
