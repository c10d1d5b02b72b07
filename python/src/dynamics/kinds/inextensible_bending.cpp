// The dynamics of inextensible_bending arms, for the models with compiled dynamics (typed_dynamics.hpp).
#include "modalkin/kinds/inextensible_bending.hpp"
#include "dynamics/typed_dynamics.hpp"

namespace modalkin::python {

template AnyDynamics* new_dynamics(const Arm<double, Eigen::Dynamic, Exact, InextensibleBending>&, const char*,
                                   const DynamicsSpec&);
template AnyDynamics* new_dynamics(const Arm<double, Eigen::Dynamic, Modal<11>, InextensibleBending>&, const char*,
                                   const DynamicsSpec&);

}  // namespace modalkin::python
