#pragma once
// The paper's simulation scenarios (sections 5.2-5.4): trajectories and target orientations, in the
// paper's frames (base frame {O}, z up the unactuated arm, ZXZ angles of eq. 14). Used by the tests,
// the benchmarks and the examples.

#include <cmath>
#include <vector>

#include <Eigen/Core>

namespace modalkin::paper {

inline constexpr double kPi = 3.14159265358979323846;

// Section 5.3. The paper's text names them the other way round; these are its formulas. Both end
// at t = 1 in the all-l_max straight pose (0, 0, 0.63), where the CP model is singular.
inline Eigen::Vector3d spiral_point(double t) {
  return {0.35 * std::sin(kPi * t) * std::cos(5 * t), 0.35 * std::sin(kPi * t) * std::sin(5 * t), 0.83 * t - 0.2};
}
inline Eigen::Vector3d arc_point(double t) { return {0.25 * std::sin(kPi * t), 0.0, -0.2 + 0.83 * t}; }

// Section 5.4: a line tracked at three fixed ZXZ orientations, and a sweep of orientations at a point.
inline Eigen::Vector3d line_point(double t) { return {0.3 - 0.2 * t, 0.1, 0.2 + 0.25 * t}; }
inline std::vector<Eigen::Vector3d> line_orientations() {
  return {{-kPi / 3, -kPi / 6, kPi / 3}, {-kPi / 2, kPi / 3, 0}, {0, -kPi / 3, kPi / 3}};
}
inline Eigen::Vector3d sweep_position() { return {0.0, -0.2, 0.3}; }
inline Eigen::Vector3d sweep_orientation(double t) { return {kPi / 2 * (2 - t), 0, 0}; }

// n points t = 0 .. 1.
inline std::vector<double> samples(int n) {
  std::vector<double> t(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) t[static_cast<std::size_t>(i)] = n > 1 ? double(i) / (n - 1) : 0.0;
  return t;
}

}  // namespace modalkin::paper
