#pragma once
// The typed chain of an arm description (arm_description.hpp's make_arm), with what it checks.

#include <cstddef>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "modalkin/models/model_name.hpp"

namespace modalkin::io {

namespace detail {
[[noreturn]] inline void mismatch(const std::string& what) {
  throw std::invalid_argument("modalkin: the arm description " + what);
}

// The chain a description (io::ArmDescription) describes, its kind, model and section count checked.
template <class Chain, class Description>
Chain make_chain(const Description& d) {
  static_assert(std::is_same_v<typename Chain::Scalar, double>, "make_arm: an arm of doubles (cast() it after)");
  using Section = typename Chain::Section;
  const auto* sections = std::get_if<std::vector<Section>>(&d.sections);
  if (sections == nullptr) {
    mismatch(std::string("has ") + d.kind() + " sections, the arm type " + Chain::Kind::name());
  }
  if (d.model != model_name<typename Chain::Model>()) {
    mismatch("names the model '" + d.model + "', the arm type '" + model_name<typename Chain::Model>() + "'");
  }
  const std::size_t n = sections->size();
  if constexpr (Chain::kSections != Eigen::Dynamic) {
    if (n != static_cast<std::size_t>(Chain::kSections)) {
      mismatch("has " + std::to_string(n) + " sections, the arm type " + std::to_string(Chain::kSections));
    }
  }
  if (d.joint_offsets.size() != n) {
    mismatch("has " + std::to_string(d.joint_offsets.size()) + " joint offsets for " + std::to_string(n) + " sections");
  }
  typename Chain::SectionList s{};
  typename Chain::OffsetList o{};
  if constexpr (Chain::kSections == Eigen::Dynamic) {
    s.resize(n);
    o.resize(n);
  }
  for (std::size_t k = 0; k < n; ++k) {
    s[k] = (*sections)[k];
    o[k] = d.joint_offsets[k];
  }
  return Chain(s, o, d.base);
}
}  // namespace detail

}  // namespace modalkin::io
