#pragma once
// How good an arm's model is over its own actuator limits: per section, the largest bend, the worst
// normalised element error (Table 1's measure), how far its rotations are from orthonormal, and the
// worst single-section tip position error, each against the exact model on a grid over the actuator
// box. A Modal<N> arm built for bends beyond what N is accurate for shows it here (docs/kinds_and_models.md, "Which
// model"). Offline: milliseconds per section; call it at set-up, not in a loop.

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "modalkin/models/exact.hpp"
#include "modalkin/analysis/order_selection.hpp"
#include "modalkin/core/section_elements.hpp"
#include "modalkin/kinds/section_parameters.hpp"

namespace modalkin {

struct SectionAccuracy {
  double max_bend_degrees = 0;       // largest bending angle within the limits (l1 = l_min, l2 = l3 = l_max)
  double element_error_percent = 0;  // worst of the nine elements, normalised by each element's range
  double rotation_defect = 0;        // max |R^T R - I| over the grid (0 up to rounding for orthonormal models)
  double tip_position_error = 0;     // m, max |p_model - p_exact| at the section's tip
};

// Over a grid x grid x grid lattice of the actuator box, at the section's tip. A model that returns a
// non-finite value somewhere (CP at the straight pose) reports infinite errors.
template <class Model>
SectionAccuracy section_accuracy(const SectionParameters<double>& s, int grid = 15) {
  SectionAccuracy a;
  a.max_bend_degrees = max_bending_angle(s) * 180.0 / EIGEN_PI;
  const auto errors = element_errors<Model>(s, grid);
  for (double e : errors) a.element_error_percent = std::max(a.element_error_percent, std::isnan(e) ? INFINITY : e);
  ElementVector<double> exact, model;
  detail::for_each_grid_point(s, grid, [&](const Vector3<double>& q) {
    evaluate_extensor_section<Exact>(s, q, 1.0, exact);
    evaluate_extensor_section<Model>(s, q, 1.0, model);
    if (!model.allFinite()) {
      a.rotation_defect = a.tip_position_error = a.element_error_percent = INFINITY;
      return false;
    }
    const Matrix3<double> R = rotation_from_elements(model);
    a.rotation_defect =
        std::max(a.rotation_defect, (R.transpose() * R - Matrix3<double>::Identity()).cwiseAbs().maxCoeff());
    a.tip_position_error =
        std::max(a.tip_position_error, (translation_from_elements(model) - translation_from_elements(exact)).norm());
    return true;
  });
  return a;
}

// One entry per section of the arm, in order.
template <class Arm>
std::vector<SectionAccuracy> model_accuracy(const Arm& arm, int grid = 15) {
  std::vector<SectionAccuracy> report;
  for (int i = 0; i < arm.num_sections(); ++i) {
    report.push_back(section_accuracy<typename Arm::Model>(
        arm.sections()[static_cast<std::size_t>(i)].template cast<double>(), grid));
  }
  return report;
}

}  // namespace modalkin
