#pragma once
// What every section model shares. A model maps a section's configuration (configuration.hpp) at xi to
// the nine elements of its transform, and their derivatives along the columns of dc = dconfiguration/dq:
//
//   Model::evaluate(configuration, xi, e)
//   Model::evaluate(configuration, xi, e, dc, de)      de = d e/d configuration * dc, 9 x dof
//
// ExtensorShorthand adds the paper's call on an extensor section's actuator lengths, (s, q, xi, e, de*).

#include "modalkin/configuration.hpp"
#include "modalkin/kinds/extensors.hpp"
#include "modalkin/section_elements.hpp"
#include "modalkin/section_parameters.hpp"

namespace modalkin {

template <class Model>
struct ExtensorShorthand {
  template <class Scalar>
  static void evaluate(const SectionParameters<Scalar>& s, const Vector3<Scalar>& q, const Scalar& xi,
                       ElementVector<Scalar>& e, ElementPartials<Scalar>* de = nullptr) noexcept {
    const Configuration<Scalar> c = Extensors::configuration(s, q);
    if (de == nullptr) {
      Model::evaluate(c, xi, e);
    } else {
      Model::evaluate(c, xi, e, Extensors::configuration_jacobian(s, q), *de);
    }
  }
};

}  // namespace modalkin
