#pragma once
// Choosing the MSF order (section 3.2): the paper's fitted rule, eq. (8), and a measured alternative,
// the smallest generated order whose error over the section's whole actuator box meets the request.
// Offline helpers (they allocate nothing but take milliseconds): call them at set-up, not in a loop.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

#include "modalkin/models/exact.hpp"
#include "modalkin/kinds/extensors.hpp"
#include "modalkin/models/modal.hpp"

namespace modalkin {

// Largest bending angle of a section: l1 = l_min, l2 = l3 = l_max (section 3.2), in radians.
inline double max_bending_angle(const SectionParameters<double>& s) {
  const double l1 = s.l_min, l2 = s.l_max, l3 = s.l_max;
  return 2.0 * std::sqrt(l1 * l1 + l2 * l2 + l3 * l3 - l1 * l2 - l1 * l3 - l2 * l3) / (3.0 * s.radius);
}

// Eq. (8) as printed, phi_max in radians and the error in percent. See docs/kinds_and_models.md: it does not give the
// paper's own choice of 11 for the prototype.
inline int paper_order(double phi_max, double max_error_percent) {
  const double k1 = 16.14 + 1.86 * phi_max - 0.63 * phi_max * phi_max + 0.06 * phi_max * phi_max * phi_max;
  const double k2 = -2.94 + 0.66 * phi_max - 0.05 * phi_max * phi_max;
  return static_cast<int>(std::ceil((std::log10(max_error_percent) - k1) / k2));
}

namespace detail {
// f(q) at every point of a grid x grid x grid lattice of the section's actuator box, until f returns false.
template <class F>
void for_each_grid_point(const SectionParameters<double>& s, int grid, F&& f) {
  const double step = grid > 1 ? (s.l_max - s.l_min) / (grid - 1) : 0.0;
  for (int i = 0; i < grid; ++i)
    for (int j = 0; j < grid; ++j)
      for (int k = 0; k < grid; ++k)
        if (!f(Vector3<double>(s.l_min + i * step, s.l_min + j * step, s.l_min + k * step))) return;
}
}  // namespace detail

// Normalised maximum percentage errors of Model against the exact model, element by element (the
// procedure of Table 1, footnote b): over a grid x grid x grid lattice of the actuator box at xi.
template <class Model>
std::array<double, 9> element_errors(const SectionParameters<double>& s, int grid = 31, double xi = 1.0) {
  std::array<double, 9> lo, hi, err;
  lo.fill(std::numeric_limits<double>::infinity());
  hi.fill(-std::numeric_limits<double>::infinity());
  err.fill(0.0);
  ElementVector<double> exact, model;
  detail::for_each_grid_point(s, grid, [&](const Vector3<double>& q) {
    evaluate_extensor_section<Exact>(s, q, xi, exact);
    evaluate_extensor_section<Model>(s, q, xi, model);
    for (int e = 0; e < 9; ++e) {
      lo[e] = std::min(lo[e], exact[e]);
      hi[e] = std::max(hi[e], exact[e]);
      err[e] = std::max(err[e], std::abs(model[e] - exact[e]));
    }
    return true;
  });
  for (int e = 0; e < 9; ++e) {
    const double range = hi[e] - lo[e];
    err[e] = range > 0 ? 100.0 * err[e] / range : (err[e] > 0 ? std::numeric_limits<double>::infinity() : 0.0);
  }
  return err;
}

template <class Model>
double max_element_error(const SectionParameters<double>& s, int grid = 31) {
  const auto e = element_errors<Model>(s, grid);
  return *std::max_element(e.begin(), e.end());
}

namespace detail {
template <int... Orders>
int smallest_order(const SectionParameters<double>& s, double percent, int grid,
                   std::integer_sequence<int, Orders...>) {
  int found = 0;
  // Fold in increasing order; stop at the first order that meets the request.
  ((found == 0 && max_element_error<Modal<Orders + 1>>(s, grid) <= percent ? (found = Orders + 1) : 0), ...);
  return found;
}
}  // namespace detail

// Smallest order in [1, 15] whose worst element error over the section's actuator box is at most
// max_error_percent; the full-precision order when none is; 0 never (the full order meets 1e-13 %).
inline int select_order(const SectionParameters<double>& s, double max_error_percent, int grid = 21) {
  const int found = detail::smallest_order(s, max_error_percent, grid,
                                           std::make_integer_sequence<int, generated::msf_highest_paper_order>{});
  return found != 0 ? found : generated::msf_full_precision_order;
}

}  // namespace modalkin
