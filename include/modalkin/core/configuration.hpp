#pragma once
// A section's shape in configuration coordinates: what every section kind maps its joint variables to,
// and the only input of the section models (models/*.hpp).
//
//   b = (bx, by) = theta_bend * (cos phi, sin phi), rad: the bending vector, the tip tangent's tilt
//   s = s_rest + s_extension, m: arc length of the backbone
//
// b is singularity-free at the straight pose, where (kappa, phi) is not (conversions.hpp); the split
// of s is for the paper's MSF truncation: the extension counts as one degree, the rest length as none
// (codegen/generate.py). A configuration-space kind passes its whole length as s_rest.

#include <type_traits>
#include <utility>

#include <Eigen/Core>

namespace modalkin {

template <class Scalar>
struct Configuration {
  Scalar bx;           // rad
  Scalar by;           // rad
  Scalar s_rest;       // m
  Scalar s_extension;  // m

  Scalar arc_length() const { return s_rest + s_extension; }
};

namespace detail {
// The value type of a kind's joints: a scalar, or a SIMD lane type (the batch functions run the
// linear kinds' maps, written once for both, on lanes).
template <class Joints>
using JointValue = std::decay_t<decltype(std::declval<const Joints&>()[0])>;
}  // namespace detail

// d(bx, by, s_rest, s_extension)/dq: row per configuration coordinate, column per joint variable.
template <class Scalar, int Dof>
using ConfigurationJacobian = Eigen::Matrix<Scalar, 4, Dof>;

}  // namespace modalkin
