// The paper's segmented sections (eq. A.12-A.13), every model (typed_arm.hpp).
#include "arm/typed_arm.hpp"

namespace modalkin::python {

std::unique_ptr<AnyArm> make_segmented_extensors_arm(const std::string& model,
                                                     const std::vector<SegmentedSectionParameters<double>>& s,
                                                     const ArmSpec& spec) {
  return make_arm<SegmentedExtensors>("segmented_extensors", model, s, spec);
}

}  // namespace modalkin::python
