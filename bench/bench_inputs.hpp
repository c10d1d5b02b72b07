#pragma once
// Pre-generated, seeded inputs for the benchmarks: the compiler sees opaque data, every run the same.

#include <random>
#include <vector>

#include <Eigen/Core>
#include <Eigen/StdVector>

#include "modalkin/modalkin.hpp"
#include "modalkin/paper/prototype.hpp"

namespace modalkin::bench {

inline constexpr int kInputs = 1024;  // a power of two: index with & (kInputs - 1)

inline const std::vector<Eigen::Vector3d>& section_inputs() {
  static const std::vector<Eigen::Vector3d> inputs = [] {
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> u(0.0, 0.06);
    std::vector<Eigen::Vector3d> v(kInputs);
    for (auto& q : v) q = Eigen::Vector3d(u(rng), u(rng), u(rng));
    return v;
  }();
  return inputs;
}

inline const std::vector<Eigen::Matrix<double, 9, 1>>& arm_inputs() {
  static const std::vector<Eigen::Matrix<double, 9, 1>> inputs = [] {
    std::mt19937_64 rng(2);
    std::uniform_real_distribution<double> u(0.0, 0.06);
    std::vector<Eigen::Matrix<double, 9, 1>> v(kInputs);
    for (auto& q : v)
      for (int j = 0; j < 9; ++j) q[j] = u(rng);
    return v;
  }();
  return inputs;
}

}  // namespace modalkin::bench
