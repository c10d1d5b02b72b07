// Configuration-space sections of fixed length (q = bx, by), every model (typed_arm.hpp).
#include "arm/typed_arm.hpp"

namespace modalkin::python {

std::unique_ptr<AnyArm> make_inextensible_bending_arm(const std::string& model,
                                                      const std::vector<InextensibleBendingParameters<double>>& s,
                                                      const ArmSpec& spec) {
  return make_arm<InextensibleBending>("inextensible_bending", model, s, spec);
}

}  // namespace modalkin::python
