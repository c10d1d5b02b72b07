#pragma once
// The section-model contract. A model turns a section's configuration (core/configuration.hpp) at a
// local xi in [0, 1] into the nine distinct elements of the section's transform (eq. 6), and their
// derivatives along given directions of the configuration. A model writes:
//
//   static constexpr const char* name();            "exact", "msf", "cp", ...
//   static constexpr bool singularity_free;          finite for every finite configuration
//   static constexpr bool evaluates_on_lanes;        evaluate() takes SIMD lanes for scalars (batch/)
//   static void evaluate(const Configuration<S>& c, const S& xi, ElementVector<S>& e) noexcept;
//   static void evaluate(const Configuration<S>& c, const S& xi, ElementVector<S>& e,
//                        const ConfigurationJacobian<S, Dof>& dc, ElementPartials<S, Dof>& de) noexcept;
//                                                    de = (d e / d configuration) dc, 9 x Dof
//
// Models know nothing of joint variables: the section kind (kinds/kind.hpp) maps those to the
// configuration and supplies dc. `IsModel` checks the contract at compile time.

#include <type_traits>
#include <utility>

#include "modalkin/core/configuration.hpp"
#include "modalkin/core/section_elements.hpp"

namespace modalkin {

namespace detail {
template <class Model, class = void>
struct HasModelContract : std::false_type {};
template <class Model>
struct HasModelContract<
    Model,
    std::void_t<decltype(Model::name()), decltype(bool{Model::singularity_free}),
                decltype(bool{Model::evaluates_on_lanes}),
                decltype(Model::evaluate(std::declval<const Configuration<double>&>(), std::declval<const double&>(),
                                         std::declval<ElementVector<double>&>())),
                decltype(Model::evaluate(std::declval<const Configuration<double>&>(), std::declval<const double&>(),
                                         std::declval<ElementVector<double>&>(),
                                         std::declval<const ConfigurationJacobian<double, 3>&>(),
                                         std::declval<ElementPartials<double, 3>&>()))>> : std::true_type {};
}  // namespace detail

// True when Model writes the whole contract above (for double).
template <class Model>
inline constexpr bool IsModel = detail::HasModelContract<Model>::value;

}  // namespace modalkin
