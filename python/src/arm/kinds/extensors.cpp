// The paper's extensor sections, every model (typed_arm.hpp).
#include "arm/typed_arm.hpp"

namespace modalkin::python {

std::unique_ptr<AnyArm> make_extensors_arm(const std::string& model, const std::vector<SectionParameters<double>>& s,
                                           const ArmSpec& spec) {
  return make_arm<Extensors>("extensors", model, s, spec);
}

}  // namespace modalkin::python
