#pragma once
// A simulated tracker for the tests that read markers (sensing, calibration): seeded Gaussian noise on
// frames, drawn by hand from mt19937_64 (every standard library draws the same numbers), and rigid
// transforms by angle and axis.

#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include "test_support.hpp"

namespace modalkin::test {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kPositionSigma = 2e-4, kRotationSigma = 0.2 * kPi / 180;  // 0.2 mm, 0.2 degrees

inline double gaussian(std::mt19937_64& rng) {  // Box-Muller on the test's own uniform numbers
  const double u = 1.0 - uniform(rng), v = uniform(rng);
  return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * kPi * v);
}

// T seen by the tracker: 0.2 mm per axis on its position, 0.2 degrees per axis on its rotation (times
// scale: a tracker noisier than its stated sigma).
inline Eigen::Isometry3d noisy(const Eigen::Isometry3d& T, std::mt19937_64& rng, double scale = 1.0) {
  const Eigen::Vector3d dp(gaussian(rng), gaussian(rng), gaussian(rng)), w(gaussian(rng), gaussian(rng), gaussian(rng));
  Eigen::Isometry3d N = T;
  N.translation() += scale * kPositionSigma * dp;
  const Eigen::Vector3d r = scale * kRotationSigma * w;
  N.linear() = T.linear() * Eigen::AngleAxisd(r.norm(), r.normalized()).toRotationMatrix();
  return N;
}

inline Eigen::Isometry3d rigid(double angle, const Eigen::Vector3d& axis, const Eigen::Vector3d& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  T.translation() = p;
  return T;
}

}  // namespace modalkin::test
