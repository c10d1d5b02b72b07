#pragma once
// The batch functions' arguments (batch/batch.hpp). BatchArray: a batch function's array: M rows of K elements anywhere in memory, element k of row r
// at data[r * row_stride + k * element_stride] (strides in elements, as numpy's divided by the item
// size). Row-major storage (numpy's C order, one configuration after another) has strides (K, 1); the
// transposed, element-major storage (every row's element k together) has (1, M) and lets the batch
// functions load and store whole SIMD registers.

#include <cstddef>

namespace modalkin {

template <class T>
struct BatchArray {
  T* data = nullptr;
  std::ptrdiff_t row_stride = 0;
  std::ptrdiff_t element_stride = 1;

  T& operator()(std::size_t r, std::size_t k) const noexcept {
    return data[static_cast<std::ptrdiff_t>(r) * row_stride + static_cast<std::ptrdiff_t>(k) * element_stride];
  }
  // Rows of `width` elements one after another (C order).
  static BatchArray rows(T* data, std::size_t width) noexcept { return {data, static_cast<std::ptrdiff_t>(width), 1}; }
  // Element k of all M rows together (the transpose of C order).
  static BatchArray elements(T* data, std::size_t M) noexcept { return {data, 1, static_cast<std::ptrdiff_t>(M)}; }
  operator BatchArray<const T>() const noexcept { return {data, row_stride, element_stride}; }  // NOLINT
};

// xi for a batch: the same for every row, or one per row.
struct BatchXi {
  const double* per_row = nullptr;
  double all = 0;
  BatchXi(double same) : all(same) {}             // NOLINT: implicit, so that a plain number reads as one xi
  BatchXi(int same) : all(same) {}                // NOLINT: and 0 or 3 too (0 is not a null pointer here)
  BatchXi(const double* rows) : per_row(rows) {}  // NOLINT
  double operator()(std::size_t r) const noexcept { return per_row != nullptr ? per_row[r] : all; }
};

}  // namespace modalkin
