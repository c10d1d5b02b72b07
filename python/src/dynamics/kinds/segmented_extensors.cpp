// The dynamics of segmented_extensors arms, for the models with compiled dynamics (typed_dynamics.hpp).
#include "modalkin/kinds/segmented_extensors.hpp"
#include "dynamics/typed_dynamics.hpp"

namespace modalkin::python {

template AnyDynamics* new_dynamics(const Arm<double, Eigen::Dynamic, Exact, SegmentedExtensors>&, const char*,
                                   const DynamicsSpec&);
template AnyDynamics* new_dynamics(const Arm<double, Eigen::Dynamic, Modal<11>, SegmentedExtensors>&, const char*,
                                   const DynamicsSpec&);

}  // namespace modalkin::python
