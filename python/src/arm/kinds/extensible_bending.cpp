// Configuration-space sections, extensible (q = bx, by, s), every model (typed_arm.hpp).
#include "arm/typed_arm.hpp"

namespace modalkin::python {

std::unique_ptr<AnyArm> make_extensible_bending_arm(const std::string& model,
                                                    const std::vector<ExtensibleBendingParameters<double>>& s,
                                                    const ArmSpec& spec) {
  return make_arm<ExtensibleBending>("extensible_bending", model, s, spec);
}

}  // namespace modalkin::python
