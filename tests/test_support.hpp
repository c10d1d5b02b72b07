#pragma once
// Shared helpers: seeded random joints, the models under test, tolerances per scalar.

#include <random>

#include <Eigen/Core>

#include "modalkin/modalkin.hpp"

namespace modalkin::test {

template <class Scalar>
struct Tolerance;
template <>
struct Tolerance<double> {
  static constexpr double tight = 1e-12;
};
template <>
struct Tolerance<float> {
  static constexpr float tight = 2e-5f;
};

// Uniform in [lo, hi]^3, seeded: every run sees the same points.
template <class Scalar>
Vector3<Scalar> random_section_q(std::mt19937_64& rng, double lo = 0.0, double hi = 0.06) {
  std::uniform_real_distribution<double> u(lo, hi);
  return Vector3<Scalar>(Scalar(u(rng)), Scalar(u(rng)), Scalar(u(rng)));
}

template <class Arm>
typename Arm::Joints random_joints(const Arm& arm, std::mt19937_64& rng) {
  typename Arm::Joints q(arm.num_joints());
  for (int j = 0; j < arm.num_joints(); ++j) {
    const auto& s = arm.sections()[static_cast<std::size_t>(j / 3)];
    std::uniform_real_distribution<double> u(double(s.l_min), double(s.l_max));
    q[j] = typename Arm::Scalar(u(rng));
  }
  return q;
}

// Uniform in any kind's feasible set: uniform in its box of limits, rejecting points outside (a disk
// of bending fills pi/4 of its square).
template <class Arm>
typename Arm::Joints random_feasible(const Arm& arm, std::mt19937_64& rng) {
  const typename Arm::Joints lo = arm.lower_limits(), hi = arm.upper_limits();
  typename Arm::Joints q(arm.num_joints());
  std::uniform_real_distribution<double> u(0.0, 1.0);
  do {
    for (int j = 0; j < arm.num_joints(); ++j) q[j] = lo[j] + typename Arm::Scalar(u(rng)) * (hi[j] - lo[j]);
  } while (!arm.within_limits(q));
  return q;
}

// Distance of q from the nearest straight pose l1 = l2 = l3 (the CP singularity), u of eq. (2).
template <class Scalar>
double bend_measure(const Vector3<Scalar>& q) {
  const double a = double(q[0]), b = double(q[1]), c = double(q[2]);
  return std::sqrt(std::max(0.0, a * a + b * b + c * c - a * b - a * c - b * c));
}

}  // namespace modalkin::test
