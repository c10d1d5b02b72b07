#pragma once
// Arms of every kind with physical parameters for the dynamics tests: varied sections, joint offsets
// and a base mount, masses, slice inertias (a disc and a non-disc diagonal), tip bodies off their
// frame's origin, elasticity, damping, a limit penalty and tilted gravity; and states in, at and near
// the straight pose.

#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include "modalkin/dynamics/arm_dynamics.hpp"
#include "modalkin/modalkin.hpp"

namespace modalkin::test {

template <class Kind>
struct KindSample;

template <>
struct KindSample<Extensors> {
  static SectionParametersd section(int k) { return {0.15 + 0.01 * k, 0.0125 - 0.001 * k, 0.0, 0.06}; }
  static Eigen::Vector3d straight() { return Eigen::Vector3d::Constant(0.02); }
};
template <>
struct KindSample<SegmentedExtensors> {
  static SegmentedSectionParametersd section(int k) {
    return SegmentedSectionParametersd{}
        .with_rest_length(0.15 + 0.01 * k)
        .with_radius(0.0125)
        .with_limits(0, 0.06)
        .with_segments(4);
  }
  static Eigen::Vector3d straight() { return Eigen::Vector3d::Constant(0.02); }
};
template <>
struct KindSample<ExtensibleBending> {
  static ExtensibleBendingParametersd section(int k) {
    return ExtensibleBendingParametersd{}.with_max_bend(2.0 + 0.2 * k).with_length_range(0.1, 0.14 + 0.01 * k);
  }
  static Eigen::Vector3d straight() { return {0.0, 0.0, 0.12}; }
};
template <>
struct KindSample<InextensibleBending> {
  static InextensibleBendingParametersd section(int k) {
    return InextensibleBendingParametersd{}.with_length(0.12 + 0.01 * k).with_max_bend(2.5);
  }
  static Eigen::Vector2d straight() { return Eigen::Vector2d::Zero(); }
};
template <>
struct KindSample<TendonPairs> {
  static TendonPairsParametersd section(int k) {
    return TendonPairsParametersd{}.with_length(0.12 + 0.01 * k).with_radius(0.008).with_max_pull(0.012);
  }
  static Eigen::Vector2d straight() { return Eigen::Vector2d::Zero(); }
};

inline Eigen::Isometry3d random_mount(std::mt19937_64& rng, double reach) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(0.3 * n(rng), Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized()).toRotationMatrix();
  T.translation() = reach * Eigen::Vector3d(n(rng), n(rng), n(rng));
  return T;
}

template <class Model, class Kind>
Arm<double, Eigen::Dynamic, Model, Kind> sample_arm(int sections, std::mt19937_64& rng) {
  using A = Arm<double, Eigen::Dynamic, Model, Kind>;
  typename A::SectionList s;
  typename A::OffsetList o;
  for (int k = 0; k < sections; ++k) {
    s.push_back(KindSample<Kind>::section(k));
    o.push_back(random_mount(rng, 0.005));
  }
  return A(s, o, random_mount(rng, 0.1));
}

// Every energy term on, with s0 given (the brute force does not restate the default rule).
template <class A>
ArmDynamics<A> sample_dynamics(const A& arm, std::mt19937_64& rng, bool gravity_and_elasticity = true) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  typename ArmDynamics<A>::PhysicsList physics;
  typename ArmDynamics<A>::BodyList tips(static_cast<std::size_t>(arm.num_sections()));
  for (int k = 0; k < arm.num_sections(); ++k) {
    typename ArmDynamics<A>::Physics p;
    p.with_mass(0.03 + 0.1 * u(rng));
    if (k % 2 == 0) {
      p.with_disc_inertia(0.01 + 0.01 * u(rng));
    } else {
      p.with_slice_inertia(p.mass * 1e-4 * Eigen::Vector3d(2.0, 3.0, 4.0));
    }
    if (gravity_and_elasticity) {
      const auto c = A::Kind::configuration(arm.section(k), KindSample<typename A::Kind>::straight());
      p.with_bending_stiffness(0.002 + 0.01 * u(rng)).with_axial_stiffness(50 * u(rng), 0.97 * c.arc_length());
      p.joint_stiffness = 300 * Eigen::Matrix<double, A::kDof, 1>::Random().cwiseAbs();
      p.joint_damping = 5 * Eigen::Matrix<double, A::kDof, 1>::Random().cwiseAbs();
      p.with_limit_stiffness(1e4);
    } else {
      const auto c = A::Kind::configuration(arm.section(k), KindSample<typename A::Kind>::straight());
      p.rest_arc_length = c.arc_length();
    }
    physics.push_back(p);
  }
  tips[0].mass = 0.02;
  tips[0].center = Eigen::Vector3d(0.01, -0.005, 0.02);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  tips[0].inertia = R * Eigen::Vector3d(2e-6, 3e-6, 4e-6).asDiagonal() * R.transpose();
  tips.back().mass += 0.05;  // a payload at the tip
  const Eigen::Vector3d g = gravity_and_elasticity ? Eigen::Vector3d(1.0, -2.0, -9.5) : Eigen::Vector3d::Zero();
  return ArmDynamics<A>(arm, physics, tips, g);
}

// A feasible state: random joints in each section's feasible set.
template <class A>
typename A::Joints random_joints(const ArmDynamics<A>& dyn, std::mt19937_64& rng) {
  // Uniform in each section's feasible set: drawn in its box until inside (a disk of bending rejects
  // a fifth of the box), never on its boundary, where the limit penalty's stiffness jumps.
  std::uniform_real_distribution<double> u(0.0, 1.0);
  typename A::Joints q(dyn.num_joints());
  for (int k = 0; k < dyn.num_sections(); ++k) {
    typename A::SectionJoints qk;
    do {
      for (int m = 0; m < A::kDof; ++m) {
        const int j = A::kDof * k + m;
        qk[m] = dyn.lower_limits()[j] + u(rng) * (dyn.upper_limits()[j] - dyn.lower_limits()[j]);
      }
    } while (!A::Kind::feasible(dyn.arm().section(k), qk));
    q.template segment<A::kDof>(A::kDof * k) = qk;
  }
  return q;
}

template <class A>
typename A::Joints straight_joints(const ArmDynamics<A>& dyn) {
  typename A::Joints q(dyn.num_joints());
  for (int k = 0; k < dyn.num_sections(); ++k)
    q.template segment<A::kDof>(A::kDof * k) = KindSample<typename A::Kind>::straight();
  return q;
}

template <class A>
typename A::Joints random_velocity(const ArmDynamics<A>& dyn, std::mt19937_64& rng, double per_second = 3.0) {
  std::normal_distribution<double> n(0.0, 1.0);
  typename A::Joints v(dyn.num_joints());
  for (int j = 0; j < v.size(); ++j) v[j] = per_second * n(rng) * (dyn.upper_limits()[j] - dyn.lower_limits()[j]);
  return v;
}

}  // namespace modalkin::test
