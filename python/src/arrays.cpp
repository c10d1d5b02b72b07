#include "arrays.hpp"

#include <memory>
#include <new>
#include <sstream>
#include <stdexcept>

namespace modalkin::python {

using namespace nb::literals;

namespace {

// str(x) in Python (nb::str of an accessor would take the object as it is, not convert it).
std::string text_of(nb::handle value) { return nb::str(value).c_str(); }

std::string python_type_name(nb::handle value) { return text_of(nb::handle(value.type()).attr("__name__")); }

bool is_sequence(nb::handle value) { return nb::isinstance<nb::list>(value) || nb::isinstance<nb::tuple>(value); }

}  // namespace

InArray as_float64(nb::handle value, const char* name) {
  InArray a;
  if (nb::try_cast(value, a, /*convert=*/false)) return a;
  if (is_sequence(value)) {
    // numpy does the conversion (nested sequences, numbers of any Python type); what it cannot
    // convert is the caller's TypeError, not numpy's message about float().
    nb::object numpy = nb::module_::import_("numpy");
    nb::object converted;
    try {
      converted = numpy.attr("asarray")(value, "dtype"_a = "float64");
    } catch (const nb::python_error&) {
      throw nb::type_error((std::string(name) + ": expected numbers (a float64 array or a sequence of numbers), "
                            "got a " + python_type_name(value) + " that is not one").c_str());
    }
    if (nb::try_cast(converted, a, false)) return a;
  } else if (nb::hasattr(value, "dtype") && nb::hasattr(value, "shape")) {
    const std::string dtype = text_of(nb::object(value.attr("dtype")));
    if (dtype == "float64") {  // float64 at strides DLPack cannot express (not whole elements): copy
      nb::object copy = nb::module_::import_("numpy").attr("ascontiguousarray")(value);
      if (nb::try_cast(copy, a, false)) return a;
    }
    throw nb::type_error((std::string(name) + ": expected a float64 array, got dtype " + dtype +
                          " (convert it with .astype(numpy.float64))").c_str());
  }
  throw nb::type_error((std::string(name) + ": expected a float64 array or a sequence of numbers, got " +
                        python_type_name(value)).c_str());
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

Eigen::Vector3d to_vector3(const InArray& a, std::size_t row) {
  const BatchArray<const double> rows = batch_rows(a);
  return {rows(row, 0), rows(row, 1), rows(row, 2)};
}

namespace {
template <int N>
Eigen::Matrix<double, N, N> square(const InArray& a, std::size_t row) {
  const std::size_t d = a.ndim();
  const std::ptrdiff_t base = a.ndim() == 3 ? static_cast<std::ptrdiff_t>(row) * a.stride(0) : 0;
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

OutArray new_array(std::initializer_list<std::size_t> shape) {
  std::size_t size = 1;
  for (std::size_t n : shape) size *= n;
  std::unique_ptr<double[]> data(new double[size > 0 ? size : 1]);
  nb::capsule owner(data.get(), [](void* p) noexcept { delete[] static_cast<double*>(p); });
  double* raw = data.release();
  return OutArray(raw, shape, owner);
}

OutArray from_vector(const Eigen::VectorXd& v) {
  OutArray a = new_array({static_cast<std::size_t>(v.size())});
  for (Eigen::Index i = 0; i < v.size(); ++i) a.data()[i] = v[i];
  return a;
}

OutArray from_matrix(const Eigen::MatrixXd& m) {
  OutArray a = new_array({static_cast<std::size_t>(m.rows()), static_cast<std::size_t>(m.cols())});
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index c = 0; c < m.cols(); ++c) a.data()[i * m.cols() + c] = m(i, c);
  return a;
}

OutArray from_transform(const Eigen::Isometry3d& T) { return from_matrix(T.matrix()); }

}  // namespace modalkin::python
