#pragma once
// The parameters a calibration fits, as a flat vector theta (0 at the nominal arm), and the arm they
// describe, built in any scalar (an autodiff one for the parameter Jacobian).
//
// A geometry parameter adds to its section's field; a base or joint offset correction (x, y, z, rx,
// ry, rz) right-multiplies the nominal transform by [Exp(r), t], so that it is in the nominal frame's
// own axes; an actuator zero adds to the command. A routed arm's offsets between sections keep z and
// rz only: a tilt there would cross its tendons' routing (arm/routed_arm.hpp).

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "modalkin/arm/arm.hpp"
#include "modalkin/arm/arm_traits.hpp"
#include "modalkin/arm/routed_arm.hpp"
#include "modalkin/calibration/calibration_options.hpp"
#include "modalkin/core/detail/so3.hpp"

namespace modalkin::detail {

// The arm type A with another scalar.
template <class A, class S>
struct RebindScalar;
template <class D, int N, class M, class K, class S>
struct RebindScalar<Arm<D, N, M, K>, S> {
  using type = Arm<S, N, M, K>;
};
template <class C, class S>
struct RebindScalar<RoutedArm<C>, S> {
  using type = RoutedArm<typename RebindScalar<C, S>::type>;
};
template <class A, class S>
using RebindScalar_t = typename RebindScalar<A, S>::type;

struct ParameterSlot {
  ParameterGroup group;
  int index;      // the section (geometry, offsets) or joint (zeros), from 0
  int component;  // the kind's geometry field, or 0-5 for x y z rx ry rz
};

inline std::string slot_name(const ParameterSlot& s, const char* geometry_name) {
  static const char* const axes[] = {"x", "y", "z", "rx", "ry", "rz"};
  const std::string i = std::to_string(s.index + 1);
  switch (s.group) {
    case ParameterGroup::geometry: return "section" + i + "." + geometry_name;
    case ParameterGroup::base_mount: return std::string("base.") + axes[s.component];
    case ParameterGroup::actuator_zero: return "zero.q" + i;
    default: return "offset" + i + "." + axes[s.component];
  }
}

template <class A>
struct ParameterSet {
  using Chain = std::decay_t<decltype(chain_of(std::declval<const A&>()))>;
  using Kind = typename Chain::Kind;

  std::vector<ParameterSlot> slots;
  std::vector<std::string> names;
  std::vector<double> nominal;

  // Throws std::invalid_argument for a name in options.fixed that is no parameter of this arm.
  ParameterSet(const A& arm, const CalibrationOptions& options) {
    const Chain& chain = chain_of(arm);
    const int n = chain.num_sections();
    std::vector<ParameterSlot> all;
    if (options.geometry)
      for (int k = 0; k < n; ++k)
        for (int i = 0; i < static_cast<int>(Kind::kGeometry.size()); ++i)
          all.push_back({ParameterGroup::geometry, k, i});
    if (options.base_mount)
      for (int c = 0; c < 6; ++c) all.push_back({ParameterGroup::base_mount, 0, c});
    if (options.joint_offsets)
      for (int k = 0; k + 1 < n; ++k)
        for (int c = 0; c < 6; ++c)
          if (!kMapsJoints<A> || c == 2 || c == 5) all.push_back({ParameterGroup::joint_offset, k, c});
    if (options.tool_offset)
      for (int c = 0; c < 6; ++c) all.push_back({ParameterGroup::tool_offset, n - 1, c});
    if (options.actuator_zeros)
      for (int j = 0; j < arm.num_joints(); ++j) all.push_back({ParameterGroup::actuator_zero, j, 0});
    std::vector<std::string> all_names;
    for (const auto& s : all)
      all_names.push_back(slot_name(s, s.group == ParameterGroup::geometry ? Kind::kGeometry[s.component] : ""));
    for (const auto& f : options.fixed) {
      if (std::find(all_names.begin(), all_names.end(), f) == all_names.end()) {
        throw std::invalid_argument("modalkin: calibrate: fixed parameter '" + f +
                                    "' is none of this arm's fitted parameters (the names are as in the result)");
      }
    }
    for (std::size_t p = 0; p < all.size(); ++p) {
      if (std::find(options.fixed.begin(), options.fixed.end(), all_names[p]) != options.fixed.end()) continue;
      slots.push_back(all[p]);
      names.push_back(all_names[p]);
      double value = 0.0;
      if (all[p].group == ParameterGroup::geometry) {
        auto section = chain.sections()[static_cast<std::size_t>(all[p].index)];
        value = double(Kind::geometry(section, all[p].component));
      }
      nominal.push_back(value);
    }
  }

  int size() const noexcept { return static_cast<int>(slots.size()); }

  // The arm theta describes, in scalar S; throws std::invalid_argument if it is no valid arm.
  template <class S>
  RebindScalar_t<A, S> arm(const A& nominal_arm, const std::vector<S>& theta) const {
    const Chain& chain = chain_of(nominal_arm);
    using ChainS = RebindScalar_t<Chain, S>;
    typename ChainS::SectionList sections{};
    typename ChainS::OffsetList offsets{};
    if constexpr (Chain::kSections == Eigen::Dynamic) {
      sections.resize(chain.sections().size());
      offsets.resize(chain.joint_offsets().size());
    }
    for (std::size_t k = 0; k < sections.size(); ++k) {
      sections[k] = chain.sections()[k].template cast<S>();
      offsets[k] = chain.joint_offsets()[k].template cast<S>();
    }
    typename ChainS::Transform base = chain.base().template cast<S>();
    Eigen::Matrix<S, 6, 1> base_twist = Eigen::Matrix<S, 6, 1>::Constant(S(0));
    std::vector<Eigen::Matrix<S, 6, 1>, Eigen::aligned_allocator<Eigen::Matrix<S, 6, 1>>> twists(
        sections.size(), Eigen::Matrix<S, 6, 1>::Constant(S(0)));
    for (int p = 0; p < size(); ++p) {
      const ParameterSlot& s = slots[static_cast<std::size_t>(p)];
      const S& value = theta[static_cast<std::size_t>(p)];
      if (s.group == ParameterGroup::geometry) {
        auto& field = Kind::geometry(sections[static_cast<std::size_t>(s.index)], s.component);
        field = field + (value - S(nominal[static_cast<std::size_t>(p)]));
      } else if (s.group == ParameterGroup::base_mount) {
        base_twist[s.component] = value;
      } else if (s.group != ParameterGroup::actuator_zero) {
        twists[static_cast<std::size_t>(s.index)][s.component] = value;
      }
    }
    base = base * correction(base_twist);
    for (std::size_t k = 0; k < offsets.size(); ++k) offsets[k] = offsets[k] * correction(twists[k]);
    ChainS chain_s(sections, offsets, base);
    if constexpr (kMapsJoints<A>) {
      return RebindScalar_t<A, S>(std::move(chain_s), nominal_arm.limits());
    } else {
      return chain_s;
    }
  }

  // The joints at a command: command + zeros.
  template <class S, class Joints>
  void joints(const Eigen::Matrix<double, Eigen::Dynamic, 1>& command, const std::vector<S>& theta, Joints& q) const {
    for (int j = 0; j < command.size(); ++j) q[j] = S(command[j]);
    for (int p = 0; p < size(); ++p) {
      const ParameterSlot& s = slots[static_cast<std::size_t>(p)];
      if (s.group == ParameterGroup::actuator_zero) q[s.index] += theta[static_cast<std::size_t>(p)];
    }
  }

 private:
  template <class S>
  static Eigen::Transform<S, 3, Eigen::Isometry> correction(const Eigen::Matrix<S, 6, 1>& twist) {
    Eigen::Transform<S, 3, Eigen::Isometry> T = Eigen::Transform<S, 3, Eigen::Isometry>::Identity();
    T.linear() = rotation_exp<S>(twist.template tail<3>());
    T.translation() = twist.template head<3>();
    return T;
  }
};

}  // namespace modalkin::detail
