#pragma once
// How good an arm's model is over its own feasible set: per section, the largest bend, the worst
// normalised element error (Table 1's measure), how far its rotations are from orthonormal, and the
// worst single-section tip position error, each against the exact model on a grid over the feasible
// set (analysis/feasible_configurations.hpp), for every kind and for a joint-mapped arm over its own
// joints. A Modal<N> arm built for bends beyond what N is accurate for shows it here
// (docs/kinds_and_models.md, "Which model"); first_inaccurate_section() is the check the Python
// package warns with, select_order(arm, percent) the smallest order that clears a bar. Offline: milliseconds per section; call it at set-up, not in a loop.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "modalkin/analysis/feasible_configurations.hpp"
#include "modalkin/analysis/order_selection.hpp"
#include "modalkin/core/section_elements.hpp"
#include "modalkin/kinds/section_parameters.hpp"
#include "modalkin/models/exact.hpp"
#include "modalkin/models/modal.hpp"

namespace modalkin {

struct SectionAccuracy {
  double max_bend_degrees = 0;       // largest bending angle |b| over the feasible set
  double element_error_percent = 0;  // worst of the nine elements, normalised by each element's range
  double rotation_defect = 0;        // max |R^T R - I| over the grid (0 up to rounding for orthonormal models)
  double tip_position_error = 0;     // m, max |p_model - p_exact| at the section's tip
};

// Over the given configurations, at the section's tip. A model that returns a non-finite value
// somewhere (CP at the straight pose) reports infinite errors.
template <class Model>
SectionAccuracy accuracy_over(const std::vector<Configuration<double>>& configurations) {
  SectionAccuracy a;
  std::array<double, 9> lo, hi, err;
  lo.fill(INFINITY);
  hi.fill(-INFINITY);
  err.fill(0.0);
  ElementVector<double> exact, model;
  for (const auto& c : configurations) {
    a.max_bend_degrees = std::max(a.max_bend_degrees, std::hypot(c.bx, c.by) * (180.0 / 3.14159265358979323846));
    Exact::evaluate(c, 1.0, exact);
    Model::evaluate(c, 1.0, model);
    if (!model.allFinite()) {
      a.rotation_defect = a.tip_position_error = a.element_error_percent = INFINITY;
      return a;
    }
    for (int e = 0; e < 9; ++e) {
      lo[e] = std::min(lo[e], exact[e]);
      hi[e] = std::max(hi[e], exact[e]);
      err[e] = std::max(err[e], std::abs(model[e] - exact[e]));
    }
    const Matrix3<double> R = rotation_from_elements(model);
    a.rotation_defect =
        std::max(a.rotation_defect, (R.transpose() * R - Matrix3<double>::Identity()).cwiseAbs().maxCoeff());
    a.tip_position_error =
        std::max(a.tip_position_error, (translation_from_elements(model) - translation_from_elements(exact)).norm());
  }
  for (int e = 0; e < 9; ++e) {
    const double range = hi[e] - lo[e];
    const double percent = range > 0 ? 100.0 * err[e] / range : (err[e] > 0 ? INFINITY : 0.0);
    a.element_error_percent = std::max(a.element_error_percent, percent);
  }
  return a;
}

// One extensor section over a grid x grid x grid lattice of its actuator box.
template <class Model>
SectionAccuracy section_accuracy(const SectionParameters<double>& s, int grid = 15) {
  std::vector<Configuration<double>> configurations;
  detail::for_each_grid_point(s, grid, [&](const Vector3<double>& q) {
    configurations.push_back(Extensors::configuration(s, q));
    return true;
  });
  SectionAccuracy a = accuracy_over<Model>(configurations);
  a.max_bend_degrees = max_bending_angle(s) * 180.0 / EIGEN_PI;
  return a;
}

// One entry per section of the arm, in order: any kind, a chain or a joint-mapped arm.
template <class Arm>
std::vector<SectionAccuracy> model_accuracy(const Arm& arm, int grid = 15) {
  std::vector<SectionAccuracy> report;
  for (const auto& configurations : analysis::feasible_configurations(arm, grid)) {
    report.push_back(accuracy_over<typename Arm::Model>(configurations));
  }
  return report;
}

// The bar a truncated model must clear over the feasible set for the library to call it accurate:
// every element within 1 % of its range (the paper's criterion for choosing the order, section 3.2).
inline constexpr double kAccurateElementErrorPercent = 1.0;

// Index of the first section whose model misses that bar, or -1 when every section clears it.
template <class Arm>
int first_inaccurate_section(const Arm& arm, int grid = 15) {
  const auto report = model_accuracy(arm, grid);
  for (std::size_t k = 0; k < report.size(); ++k) {
    if (!(report[k].element_error_percent <= kAccurateElementErrorPercent)) return static_cast<int>(k);
  }
  return -1;
}

namespace detail {
template <int... Orders>
int smallest_order_over(const std::vector<std::vector<Configuration<double>>>& sections, double percent,
                        std::integer_sequence<int, Orders...>) {
  const auto worst = [&](auto model) {
    double e = 0;
    for (const auto& c : sections) e = std::max(e, accuracy_over<decltype(model)>(c).element_error_percent);
    return e;
  };
  int found = 0;
  ((found == 0 && worst(Modal<Orders + 1>{}) <= percent ? (found = Orders + 1) : 0), ...);
  return found;
}
}  // namespace detail

// Smallest order in [1, 15] whose worst element error over every section's feasible set is at most
// max_error_percent; the full-precision order when none is. Any kind, a chain or a joint-mapped arm.
template <class Arm>
int select_order(const Arm& arm, double max_error_percent, int grid = 15) {
  const auto sections = analysis::feasible_configurations(arm, grid);
  const int found = detail::smallest_order_over(sections, max_error_percent,
                                                std::make_integer_sequence<int, generated::msf_highest_paper_order>{});
  return found != 0 ? found : generated::msf_full_precision_order;
}

}  // namespace modalkin
