// Tendon-pair sections routed through the proximal sections, motors as joints, every model (typed_arm.hpp).
#include "arm/typed_arm.hpp"

namespace modalkin::python {

std::unique_ptr<AnyArm> make_routed_tendon_pairs_arm(const std::string& model,
                                                     const std::vector<TendonPairsParameters<double>>& s,
                                                     const ArmSpec& spec) {
  return make_arm<TendonPairs, /*Routed=*/true>("tendon_pairs", model, s, spec);
}

}  // namespace modalkin::python
