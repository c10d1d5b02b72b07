#include "core/arrays.hpp"

#include <cstring>
#include <sstream>
#include <utility>

// numpy's C API for this file alone (CMake gives it numpy's headers): numpy arrays in and out without
// the buffer protocol, which costs numpy a format string and a lookup per view (the dynamics' single
// calls take three arrays and return one: python/bench/bench_dynamics.py).
#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION
#include <numpy/arrayobject.h>

namespace modalkin::python {

using namespace nb::literals;

namespace {

// Leaked on purpose: Python objects must not be released after the interpreter has finalised.
struct Numpy {
  nb::handle asarray, ascontiguousarray;
  nb::handle dtypes[4];
};
Numpy* numpy = nullptr;

// str(x) in Python (nb::str of an accessor would take the object as it is, not convert it).
std::string text_of(nb::handle value) { return nb::str(value).c_str(); }

std::string python_type_name(nb::handle value) { return text_of(nb::handle(value.type()).attr("__name__")); }

bool is_sequence(nb::handle value) { return PyList_Check(value.ptr()) || PyTuple_Check(value.ptr()); }

// The buffer's items are native doubles: format "d" (or with a native byte order mark).
bool is_float64(const Py_buffer& view) {
  const char* f = view.format != nullptr ? view.format : "B";
  if (*f == '@' || *f == '=' || (*f == '<' && PY_LITTLE_ENDIAN) || (*f == '>' && !PY_LITTLE_ENDIAN)) ++f;
  return view.itemsize == 8 && f[0] == 'd' && f[1] == '\0';
}

}  // namespace

void import_numpy() {
  if (numpy != nullptr) return;
  if (_import_array() < 0) throw nb::python_error();
  nb::module_ np = nb::module_::import_("numpy");
  const auto keep = [&](const char* name) { return nb::object(np.attr(name)).release(); };
  numpy = new Numpy{
      keep("asarray"), keep("ascontiguousarray"), {keep("float64"), keep("bool_"), keep("uint8"), keep("int32")}};
}

InArray& InArray::operator=(InArray&& other) noexcept {
  if (this == &other) return *this;
  release();
  view_ = other.view_;
  holds_view_ = other.holds_view_;
  converted_ = std::move(other.converted_);
  data_ = other.data_;
  ndim_ = other.ndim_;
  std::memcpy(shape_, other.shape_, sizeof shape_);
  std::memcpy(stride_, other.stride_, sizeof stride_);
  other.holds_view_ = false;
  return *this;
}

void InArray::release() noexcept {
  if (holds_view_) PyBuffer_Release(&view_);
  holds_view_ = false;
}

InArray InArray::contiguous(const double* data, std::initializer_list<std::size_t> shape) {
  InArray a;
  a.data_ = data;
  a.ndim_ = shape.size();
  std::size_t i = 0;
  for (std::size_t n : shape) a.shape_[i++] = n;
  std::ptrdiff_t stride = 1;
  for (std::size_t k = a.ndim_; k-- > 0;) {
    a.stride_[k] = stride;
    stride *= static_cast<std::ptrdiff_t>(a.shape_[k]);
  }
  return a;
}

InArray as_float64(nb::handle value, const char* name) {
  if (PyArray_Check(value.ptr())) {  // a native-order, aligned float64 numpy array: its fields read directly
    auto* array = reinterpret_cast<PyArrayObject*>(value.ptr());
    const int ndim = PyArray_NDIM(array);
    bool direct = PyArray_TYPE(array) == NPY_DOUBLE && PyArray_ISNOTSWAPPED(array) && PyArray_ISALIGNED(array) &&
        ndim <= static_cast<int>(InArray::kMaxDims);
    for (int i = 0; direct && i < ndim; ++i) direct = PyArray_STRIDES(array)[i] % 8 == 0;
    if (direct) {
      InArray a;
      a.converted_ = nb::borrow(value);  // the view keeps the array alive, as a buffer view would
      a.data_ = static_cast<const double*>(PyArray_DATA(array));
      a.ndim_ = static_cast<std::size_t>(ndim);
      for (int i = 0; i < ndim; ++i) {
        a.shape_[i] = static_cast<std::size_t>(PyArray_DIMS(array)[i]);
        a.stride_[i] = PyArray_STRIDES(array)[i] / 8;
      }
      return a;
    }
  }
  nb::object converted;
  nb::handle source = value;
  if (is_sequence(value)) {
    // numpy does the conversion (nested sequences, numbers of any Python type); what it cannot
    // convert is the caller's TypeError, not numpy's message about float().
    try {
      converted = numpy->asarray(value, numpy->dtypes[0]);
    } catch (const nb::python_error&) {
      throw nb::type_error((std::string(name) +
                            ": expected numbers (a float64 array or a sequence of numbers), "
                            "got a " +
                            python_type_name(value) + " that is not one")
                               .c_str());
    }
    source = converted;
  } else if (!PyObject_CheckBuffer(value.ptr())) {
    throw nb::type_error(
        (std::string(name) + ": expected a float64 array or a sequence of numbers, got " + python_type_name(value))
            .c_str());
  }
  InArray a;
  if (PyObject_GetBuffer(source.ptr(), &a.view_, PyBUF_RECORDS_RO) != 0) {
    PyErr_Clear();
    throw nb::type_error((std::string(name) + ": expected a float64 array, got a " + python_type_name(value) +
                          " whose buffer cannot be read")
                             .c_str());
  }
  a.holds_view_ = true;
  if (!is_float64(a.view_)) {
    const std::string dtype = nb::hasattr(value, "dtype")
        ? text_of(nb::object(value.attr("dtype")))
        : "'" + std::string(a.view_.format ? a.view_.format : "B") + "'";
    throw nb::type_error((std::string(name) + ": expected a float64 array, got dtype " + dtype +
                          " (convert it with .astype(numpy.float64))")
                             .c_str());
  }
  if (a.view_.ndim > static_cast<int>(InArray::kMaxDims)) {
    throw nb::value_error((std::string(name) + ": " + std::to_string(a.view_.ndim) + " dimensions").c_str());
  }
  bool whole_elements = true;
  for (int i = 0; i < a.view_.ndim; ++i) whole_elements = whole_elements && a.view_.strides[i] % 8 == 0;
  if (!whole_elements) {  // float64 at strides that are not whole elements (a field of a record): copy
    a.release();
    converted = numpy->ascontiguousarray(source);
    return as_float64(converted, name);
  }
  a.converted_ = std::move(converted);
  a.data_ = static_cast<const double*>(a.view_.buf);
  a.ndim_ = static_cast<std::size_t>(a.view_.ndim);
  for (std::size_t i = 0; i < a.ndim_; ++i) {
    a.shape_[i] = static_cast<std::size_t>(a.view_.shape[i]);
    a.stride_[i] = a.view_.strides[i] / 8;
  }
  return a;
}

std::string shape_text(const InArray& a) {
  std::ostringstream s;
  s << "(";
  for (std::size_t i = 0; i < a.ndim(); ++i) s << (i > 0 ? ", " : "") << a.shape(i);
  s << (a.ndim() == 1 ? ",)" : ")");
  return s.str();
}

void require_shape(const InArray& a, const char* name, std::initializer_list<long> shape) {
  bool fits = a.ndim() == shape.size();
  std::size_t i = 0;
  for (long n : shape) {
    if (fits && n >= 0 && a.shape(i) != static_cast<std::size_t>(n)) fits = false;
    ++i;
  }
  if (fits) return;
  std::ostringstream wanted;
  wanted << "(";
  i = 0;
  for (long n : shape) {
    wanted << (i++ > 0 ? ", " : "");
    if (n >= 0) {
      wanted << n;
    } else {
      wanted << "M";
    }
  }
  wanted << (shape.size() == 1 ? ",)" : ")");
  throw nb::value_error((std::string(name) + ": expected shape " + wanted.str() + ", got " + shape_text(a)).c_str());
}

Eigen::VectorXd to_vector(const InArray& a, std::size_t row) {
  const BatchArray<const double> rows = batch_rows(a);
  const std::size_t n = a.shape(a.ndim() - 1);
  Eigen::VectorXd v(static_cast<Eigen::Index>(n));
  for (std::size_t k = 0; k < n; ++k) v[static_cast<Eigen::Index>(k)] = rows(row, k);
  return v;
}

void copy_row(const InArray& a, std::size_t row, Eigen::VectorXd& v) noexcept {
  const BatchArray<const double> rows = batch_rows(a);
  for (Eigen::Index k = 0; k < v.size(); ++k) v[k] = rows(row, static_cast<std::size_t>(k));
}

Eigen::Vector3d to_vector3(const InArray& a, std::size_t row) {
  const BatchArray<const double> rows = batch_rows(a);
  return {rows(row, 0), rows(row, 1), rows(row, 2)};
}

namespace {
template <int N>
Eigen::Matrix<double, N, N> square(const InArray& a, std::size_t row) {
  const std::size_t d = a.ndim();
  const std::ptrdiff_t base = d == 3 ? static_cast<std::ptrdiff_t>(row) * a.stride(0) : 0;
  Eigen::Matrix<double, N, N> m;
  for (int i = 0; i < N; ++i)
    for (int c = 0; c < N; ++c) m(i, c) = a.data()[base + i * a.stride(d - 2) + c * a.stride(d - 1)];
  return m;
}
}  // namespace

Eigen::Matrix3d to_matrix3(const InArray& a, std::size_t row) { return square<3>(a, row); }

Eigen::Isometry3d to_transform(const InArray& a, std::size_t row) {
  Eigen::Isometry3d T;
  T.matrix() = square<4>(a, row);
  return T;
}

OutArray new_array(std::initializer_list<std::size_t> shape, DType dtype) {
  static constexpr int kTypes[] = {NPY_DOUBLE, NPY_BOOL, NPY_UINT8, NPY_INT32};  // DType's order
  npy_intp dims[InArray::kMaxDims];
  int ndim = 0;
  for (std::size_t n : shape) dims[ndim++] = static_cast<npy_intp>(n);
  PyObject* array = PyArray_SimpleNew(ndim, dims, kTypes[static_cast<int>(dtype)]);  // C order
  if (array == nullptr) throw nb::python_error();
  // numpy's storage: it stays where it is for the array's life.
  return OutArray(nb::steal(array), PyArray_DATA(reinterpret_cast<PyArrayObject*>(array)));
}

OutArray out_array(nb::handle out, std::initializer_list<std::size_t> shape) {
  if (out.is_none()) return new_array(shape);
  Py_buffer view;
  if (!PyObject_CheckBuffer(out.ptr()) || PyObject_GetBuffer(out.ptr(), &view, PyBUF_RECORDS) != 0) {
    PyErr_Clear();
    throw nb::type_error(("out: expected a writable float64 numpy array, got " + python_type_name(out)).c_str());
  }
  const bool is_double = is_float64(view);
  bool fits = view.ndim == static_cast<int>(shape.size());
  std::ptrdiff_t stride = 8;
  for (int i = view.ndim; fits && i-- > 0;) {
    fits =
        view.shape[i] == static_cast<Py_ssize_t>(shape.begin()[i]) && (view.shape[i] < 2 || view.strides[i] == stride);
    stride *= view.shape[i];
  }
  void* data = view.buf;
  PyBuffer_Release(&view);
  if (!is_double) throw nb::type_error("out: expected a float64 array");
  if (!fits) {
    std::ostringstream wanted;
    wanted << "(";
    std::size_t i = 0;
    for (std::size_t n : shape) wanted << (i++ ? ", " : "") << n;
    wanted << (shape.size() == 1 ? ",)" : ")");
    throw nb::value_error(("out: expected a C-contiguous array of shape " + wanted.str()).c_str());
  }
  return OutArray(nb::borrow(out), data);
}

nb::object from_vector(const Eigen::VectorXd& v) {
  OutArray a = new_array({static_cast<std::size_t>(v.size())});
  for (Eigen::Index i = 0; i < v.size(); ++i) a.data()[i] = v[i];
  return a.object();
}

nb::object from_matrix(const Eigen::MatrixXd& m) {
  OutArray a = new_array({static_cast<std::size_t>(m.rows()), static_cast<std::size_t>(m.cols())});
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index c = 0; c < m.cols(); ++c) a.data()[i * m.cols() + c] = m(i, c);
  return a.object();
}

nb::object from_transform(const Eigen::Isometry3d& T) { return from_matrix(T.matrix()); }

}  // namespace modalkin::python
