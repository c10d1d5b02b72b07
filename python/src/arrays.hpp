#pragma once
// numpy in and out for the bindings. In: float64 arrays at any strides are read where they lie (no
// copy); Python sequences of numbers are converted; any other dtype is a TypeError naming it (no
// silent float32 or integer conversion); a wrong shape is a ValueError naming the argument, the shape
// it has and the one wanted. Out: new C-order float64 arrays that own their storage.

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <string>

#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/string.h>  // in every file that casts std::string: one caster for all (ODR)

#include <Eigen/Geometry>

#include "modalkin/batch_array.hpp"

namespace modalkin::python {

namespace nb = nanobind;

using InArray = nb::ndarray<const double, nb::device::cpu, nb::ro>;
using OutArray = nb::ndarray<nb::numpy, double>;

// A float64 view of `value`, any dimension: the array itself, or a converted sequence.
InArray as_float64(nb::handle value, const char* name);

// "(9,)", "(100, 9)": a shape as numpy prints it.
std::string shape_text(const InArray& a);

// The array must have ndim dimensions; a dimension given as -1 may have any length.
void require_shape(const InArray& a, const char* name, std::initializer_list<long> shape);

// Row r of a 2-D (or the only row of a 1-D) array, element k, as the batch functions read it.
inline BatchArray<const double> batch_rows(const InArray& a) {
  if (a.ndim() == 1) return {a.data(), 0, static_cast<std::ptrdiff_t>(a.stride(0))};
  return {a.data(), static_cast<std::ptrdiff_t>(a.stride(0)), static_cast<std::ptrdiff_t>(a.stride(1))};
}

// A 1-D array of length n as an Eigen vector (copied: the arm's Joints).
Eigen::VectorXd to_vector(const InArray& a, std::size_t row = 0);
Eigen::Vector3d to_vector3(const InArray& a, std::size_t row = 0);
// A (3, 3), or row r of an (M, 3, 3), array.
Eigen::Matrix3d to_matrix3(const InArray& a, std::size_t row = 0);
// A (4, 4) array as a transform (the arm checks it is rigid).
Eigen::Isometry3d to_transform(const InArray& a, std::size_t row = 0);

// New C-order arrays; the storage is uninitialized until the caller writes it.
OutArray new_array(std::initializer_list<std::size_t> shape);
inline double* data_of(OutArray& a) { return a.data(); }

OutArray from_vector(const Eigen::VectorXd& v);
OutArray from_matrix(const Eigen::MatrixXd& m);
OutArray from_transform(const Eigen::Isometry3d& T);

}  // namespace modalkin::python
