#pragma once
// Global maximum of smooth functions over a box, for the accuracy analyses (Table 3's maximum errors
// over the 9-dimensional actuator box): a full grid, then local refinement. Link modalkin::nlopt.
//
// Method: every objective is evaluated on a grid of `points_per_axis` points per axis (corners
// included). For each objective the `refine` best grid points that are mutually non-adjacent (no two
// within one grid step in every coordinate, so that one hill does not take every seat) seed a bounded
// local maximisation with NLopt's BOBYQA. The answer is the best point found, with where it lies.
// A maximum narrower than about one grid step can be missed: choose the grid for the function.
// Offline: allocates, takes seconds for millions of grid points.

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <vector>

#include <nlopt.h>

#include <Eigen/Core>

namespace modalkin::analysis {

struct BoxSearchOptions {
  int points_per_axis = 5;     // grid resolution (>= 2)
  int refine = 16;             // local maximisations per objective
  int max_evaluations = 3000;  // per local maximisation
  double xtol = 1e-10;         // relative to each axis's extent
};

struct BoxMaximum {
  Eigen::VectorXd x;              // where the maximum lies
  double value = -INFINITY;       // the maximum found
  double grid_value = -INFINITY;  // the best grid value, before refinement
  long evaluations = 0;           // of f, grid and refinement, for this objective's refinement
};

namespace detail {

struct Seat {
  double value;
  std::vector<int> index;  // grid coordinates
};

inline bool adjacent(const std::vector<int>& a, const std::vector<int>& b) {
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::abs(a[i] - b[i]) > 1) return false;
  return true;
}

// Keeps the best `size` mutually non-adjacent seats.
inline void offer(std::vector<Seat>& seats, int size, double value, const std::vector<int>& index) {
  if (!(value > -INFINITY)) return;
  if (static_cast<int>(seats.size()) == size && value <= seats.back().value) return;  // sorted, best first
  for (const Seat& s : seats)
    if (s.value >= value && adjacent(s.index, index)) return;  // a better neighbour holds this hill
  seats.erase(std::remove_if(seats.begin(), seats.end(),
                             [&](const Seat& s) { return s.value < value && adjacent(s.index, index); }),
              seats.end());
  seats.insert(std::upper_bound(seats.begin(), seats.end(), value, [](double v, const Seat& s) { return v > s.value; }),
               Seat{value, index});
  if (static_cast<int>(seats.size()) > size) seats.pop_back();
}

template <class F>
struct Refinement {
  F& f;
  int objective;
  int count;
  Eigen::VectorXd x, values;
  long evaluations = 0;
  static double call(unsigned n, const double* x, double*, void* data) {
    auto* self = static_cast<Refinement*>(data);
    self->x = Eigen::Map<const Eigen::VectorXd>(x, n);
    self->f(self->x, self->values);
    ++self->evaluations;
    const double v = self->values[self->objective];
    return std::isfinite(v) ? v : -HUGE_VAL;
  }
};

}  // namespace detail

// Maximises each of the `count` components of f over [lower, upper]. f(const VectorXd& x, VectorXd&
// values) writes `count` values (values arrives sized). Non-finite values count as -infinity.
template <class F>
std::vector<BoxMaximum> maximize_over_box(F&& f, int count, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                                          const BoxSearchOptions& options = {}) {
  const int n = static_cast<int>(lower.size());
  const int p = std::max(2, options.points_per_axis);
  std::vector<std::vector<detail::Seat>> seats(static_cast<std::size_t>(count));
  std::vector<BoxMaximum> result(static_cast<std::size_t>(count));
  std::vector<int> index(static_cast<std::size_t>(n), 0);
  Eigen::VectorXd x(n), values(count);
  for (bool more = true; more;) {
    for (int i = 0; i < n; ++i) x[i] = lower[i] + (upper[i] - lower[i]) * index[static_cast<std::size_t>(i)] / (p - 1);
    f(x, values);
    for (int m = 0; m < count; ++m) {
      const double v = std::isfinite(values[m]) ? values[m] : -INFINITY;
      detail::offer(seats[static_cast<std::size_t>(m)], options.refine, v, index);
    }
    more = false;  // odometer over the grid
    for (int i = 0; i < n && !more; ++i) {
      if (++index[static_cast<std::size_t>(i)] < p) {
        more = true;
      } else {
        index[static_cast<std::size_t>(i)] = 0;
      }
    }
  }
  for (int m = 0; m < count; ++m) {
    BoxMaximum& best = result[static_cast<std::size_t>(m)];
    detail::Refinement<std::remove_reference_t<F>> refinement{f, m, count, Eigen::VectorXd(n), Eigen::VectorXd(count)};
    for (const detail::Seat& seat : seats[static_cast<std::size_t>(m)]) {
      Eigen::VectorXd start(n);
      for (int i = 0; i < n; ++i)
        start[i] = lower[i] + (upper[i] - lower[i]) * seat.index[static_cast<std::size_t>(i)] / (p - 1);
      if (seat.value > best.grid_value) best.grid_value = seat.value;
      if (seat.value > best.value) {
        best.value = seat.value;
        best.x = start;
      }
      nlopt_opt opt = nlopt_create(NLOPT_LN_BOBYQA, static_cast<unsigned>(n));
      if (opt == nullptr) continue;
      nlopt_set_lower_bounds(opt, lower.data());
      nlopt_set_upper_bounds(opt, upper.data());
      nlopt_set_max_objective(opt, &detail::Refinement<std::remove_reference_t<F>>::call, &refinement);
      nlopt_set_maxeval(opt, options.max_evaluations);
      Eigen::VectorXd tolerance = (upper - lower) * options.xtol, step = (upper - lower) / (2.0 * (p - 1));
      nlopt_set_xtol_abs(opt, tolerance.data());
      nlopt_set_initial_step(opt, step.data());
      double value = -HUGE_VAL;
      nlopt_optimize(opt, start.data(), &value);  // any return code: the point it holds is feasible
      nlopt_destroy(opt);
      refinement.f(start, refinement.values);  // evaluate where it ended, ourselves
      const double v = refinement.values[m];
      if (std::isfinite(v) && v > best.value) {
        best.value = v;
        best.x = start;
      }
    }
    best.evaluations = refinement.evaluations;
  }
  return result;
}

}  // namespace modalkin::analysis
