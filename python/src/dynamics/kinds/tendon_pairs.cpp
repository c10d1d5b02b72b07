// The dynamics of tendon_pairs arms, for the models with compiled dynamics (typed_dynamics.hpp).
#include "modalkin/kinds/tendon_pairs.hpp"
#include "dynamics/typed_dynamics.hpp"

namespace modalkin::python {

template AnyDynamics* new_dynamics(const Arm<double, Eigen::Dynamic, Exact, TendonPairs>&, const char*,
                                   const DynamicsSpec&);
template AnyDynamics* new_dynamics(const Arm<double, Eigen::Dynamic, Modal<11>, TendonPairs>&, const char*,
                                   const DynamicsSpec&);

}  // namespace modalkin::python
