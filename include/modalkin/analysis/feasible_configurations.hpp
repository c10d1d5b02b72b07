#pragma once
// The configurations each section of an arm takes over its feasible set, on a grid: what the
// accuracy analyses (model_accuracy.hpp, order_selection.hpp) evaluate the models on. For a chain,
// each section's own box of joint limits, grid points per axis (corners included), keeping the
// feasible points (a bending disk is not its box); for a joint-mapped arm (RoutedArm), the box of its
// own joints (motors), mapped to the chain's, since a section's bend there depends on every motor whose
// tendon runs through it. Offline: allocates.

#include <algorithm>
#include <cmath>
#include <vector>

#include "modalkin/arm/arm_traits.hpp"
#include "modalkin/arm/feasible_set.hpp"
#include "modalkin/core/configuration.hpp"

namespace modalkin::analysis {

// The grid points per axis that keep a box of `dims` axes within about `budget` points (at least 3).
inline int points_per_axis(int requested, int dims, double budget = 2e5) {
  const int affordable = static_cast<int>(std::floor(std::pow(budget, 1.0 / std::max(1, dims)) + 1e-9));
  return std::max(3, std::min(requested, affordable));
}

// f(x) for every point of a grid over the box [lower, upper] (points per axis each).
template <class Vector, class F>
void for_each_box_point(const Vector& lower, const Vector& upper, int points, F&& f) {
  const int dims = static_cast<int>(lower.size());
  std::vector<int> index(static_cast<std::size_t>(dims), 0);
  Vector x = lower;
  while (true) {
    for (int d = 0; d < dims; ++d) {
      const double t = points > 1 ? double(index[static_cast<std::size_t>(d)]) / (points - 1) : 0.0;
      x[d] = lower[d] + t * (upper[d] - lower[d]);
    }
    f(x);
    int d = 0;
    while (d < dims && ++index[static_cast<std::size_t>(d)] == points) index[static_cast<std::size_t>(d++)] = 0;
    if (d == dims) return;
  }
}

template <class Scalar>
Configuration<double> in_double(const Configuration<Scalar>& c) {
  return {double(c.bx), double(c.by), double(c.s_rest), double(c.s_extension)};
}

// One list per section, in order.
template <class A>
std::vector<std::vector<Configuration<double>>> feasible_configurations(const A& arm, int grid) {
  using Kind = typename A::Kind;
  constexpr int kDof = A::kDof;
  const auto& chain = chain_of(arm);
  std::vector<std::vector<Configuration<double>>> out(static_cast<std::size_t>(arm.num_sections()));
  if constexpr (kMapsJoints<A>) {
    if (!arm.box_limits()) return feasible_configurations(chain, grid);  // each section's pull in its box
    const typename A::Joints lower = lower_limits(arm), upper = upper_limits(arm);
    typename A::Joints q(arm.num_joints());
    for_each_box_point(lower, upper, points_per_axis(grid, arm.num_joints()), [&](const typename A::Joints& mu) {
      arm.chain_joints(mu, q);
      for (int k = 0; k < arm.num_sections(); ++k) {
        const typename A::SectionJoints qk = q.template segment<kDof>(kDof * k);
        out[static_cast<std::size_t>(k)].push_back(in_double(Kind::configuration(chain.configuration_map(k), qk)));
      }
    });
  } else {
    for (int k = 0; k < arm.num_sections(); ++k) {
      typename A::SectionJoints lower, upper;
      section_limits(arm, k, lower, upper);
      const auto& section = chain.sections()[static_cast<std::size_t>(k)];
      for_each_box_point(lower, upper, grid, [&](const typename A::SectionJoints& qk) {
        if (Kind::feasible(section, qk)) {
          out[static_cast<std::size_t>(k)].push_back(in_double(Kind::configuration(chain.configuration_map(k), qk)));
        }
      });
    }
  }
  return out;
}

}  // namespace modalkin::analysis
