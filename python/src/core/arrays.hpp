#pragma once
// numpy in and out for the bindings: numpy arrays through numpy's C API, other objects through
// Python's buffer protocol (arrays.cpp alone sees numpy's headers).
//
// In: float64 arrays at any strides are read where they lie (no copy); Python sequences of numbers
// are converted; any other dtype is a TypeError naming it (no silent float32 or integer conversion);
// a wrong shape is a ValueError naming the argument, the shape it has and the one wanted.
// Out: new C-order numpy arrays, written in place.
//
// Why by hand: nanobind's ndarray import and export, and even a buffer view, cost numpy a format
// string and a lookup per array; the dynamics' single calls take three arrays (docs/python.md).

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <string>

#include <nanobind/nanobind.h>
#include <nanobind/stl/string.h>  // in every file that casts std::string: one caster for all (ODR)

#include <Eigen/Geometry>

#include "modalkin/batch/array.hpp"

namespace modalkin::python {

namespace nb = nanobind;

// A float64 array as_float64() found or made: a read-only view that keeps its owner alive.
class InArray {
 public:
  static constexpr std::size_t kMaxDims = 8;

  InArray() = default;
  InArray(const InArray&) = delete;
  InArray& operator=(const InArray&) = delete;
  InArray(InArray&& other) noexcept { *this = std::move(other); }
  InArray& operator=(InArray&& other) noexcept;
  ~InArray() { release(); }

  // A view of caller storage in C order (it must outlive the view).
  static InArray contiguous(const double* data, std::initializer_list<std::size_t> shape);

  const double* data() const noexcept { return data_; }
  std::size_t ndim() const noexcept { return ndim_; }
  std::size_t shape(std::size_t i) const noexcept { return shape_[i]; }
  std::ptrdiff_t stride(std::size_t i) const noexcept { return stride_[i]; }  // in elements

 private:
  friend InArray as_float64(nb::handle value, const char* name);
  void release() noexcept;

  Py_buffer view_{};
  bool holds_view_ = false;
  nb::object converted_;  // a sequence converted to an array, or a copy of unaligned strides
  const double* data_ = nullptr;
  std::size_t ndim_ = 0;
  std::size_t shape_[kMaxDims] = {};
  std::ptrdiff_t stride_[kMaxDims] = {};
};

// A float64 view of `value`, any dimension: the array itself, or a converted sequence.
InArray as_float64(nb::handle value, const char* name);

// "(9,)", "(100, 9)": a shape as numpy prints it.
std::string shape_text(const InArray& a);

// The array must have ndim dimensions; a dimension given as -1 may have any length.
void require_shape(const InArray& a, const char* name, std::initializer_list<long> shape);

// Row r of a 2-D (or the only row of a 1-D) array, element k, as the batch functions read it.
inline BatchArray<const double> batch_rows(const InArray& a) {
  if (a.ndim() == 1) return {a.data(), 0, a.stride(0)};
  return {a.data(), a.stride(0), a.stride(1)};
}

// A 1-D array of length n as an Eigen vector (copied: the arm's Joints).
Eigen::VectorXd to_vector(const InArray& a, std::size_t row = 0);
// The same into v, which must have the row's length: no allocation.
void copy_row(const InArray& a, std::size_t row, Eigen::VectorXd& v) noexcept;
Eigen::Vector3d to_vector3(const InArray& a, std::size_t row = 0);
// A (3, 3), or row r of an (M, 3, 3), array.
Eigen::Matrix3d to_matrix3(const InArray& a, std::size_t row = 0);
// A (4, 4), or row r of an (M, 4, 4), array as a transform (the arm checks it is rigid).
Eigen::Isometry3d to_transform(const InArray& a, std::size_t row = 0);

// A new numpy array, C order, to be written through data() before it is returned.
class OutArray {
 public:
  OutArray() = default;
  explicit OutArray(nb::object array, void* data) : array_(std::move(array)), data_(data) {}
  double* data() const noexcept { return static_cast<double*>(data_); }
  template <class T>
  T* data_as() const noexcept {
    return static_cast<T*>(data_);
  }
  nb::object object() const { return array_; }
  bool valid() const noexcept { return array_.is_valid(); }

 private:
  nb::object array_;
  void* data_ = nullptr;
};

enum class DType { float64, boolean, uint8, int32 };
OutArray new_array(std::initializer_list<std::size_t> shape, DType dtype = DType::float64);
// The caller's `out` argument when given (a writable C-contiguous float64 array of exactly that shape:
// TypeError or ValueError otherwise), else a new array.
OutArray out_array(nb::handle out, std::initializer_list<std::size_t> shape);

nb::object from_vector(const Eigen::VectorXd& v);
nb::object from_matrix(const Eigen::MatrixXd& m);
nb::object from_transform(const Eigen::Isometry3d& T);

// Looks numpy up once (module.cpp calls it when the module loads).
void import_numpy();

}  // namespace modalkin::python
