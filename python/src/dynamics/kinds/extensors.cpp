// The dynamics of extensors arms, for the models with compiled dynamics (typed_dynamics.hpp).
#include "modalkin/kinds/extensors.hpp"
#include "dynamics/typed_dynamics.hpp"

namespace modalkin::python {

template AnyDynamics* new_dynamics(const Arm<double, Eigen::Dynamic, Exact, Extensors>&, const char*,
                                   const DynamicsSpec&);
template AnyDynamics* new_dynamics(const Arm<double, Eigen::Dynamic, Modal<11>, Extensors>&, const char*,
                                   const DynamicsSpec&);

}  // namespace modalkin::python
