#pragma once
// Arguments for the generated MSFs (generated/msf_order_NN.hpp) when only the elements are wanted:
// no derivative columns, so the column loop (for m < dc.cols()) compiles away. Any scalar works,
// Eigen's or a lane type's (core/lanes.hpp), since neither goes through an Eigen matrix.

namespace modalkin::detail {

template <class Scalar>
struct NoColumns {
  static constexpr int cols() noexcept { return 0; }
  Scalar operator()(int, int) const noexcept { return Scalar(0); }
};

struct NoPartials {
  struct Discard {
    template <class Value>
    void operator=(const Value&) const noexcept {}
  };
  Discard operator()(int, int) const noexcept { return {}; }
};

}  // namespace modalkin::detail
