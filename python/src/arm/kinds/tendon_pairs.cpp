// Tendon-pair sections, every model, the pairs' pulls as joints (typed_arm.hpp).
#include "arm/typed_arm.hpp"

namespace modalkin::python {

std::unique_ptr<AnyArm> make_tendon_pairs_arm(const std::string& model,
                                              const std::vector<TendonPairsParameters<double>>& s,
                                              const ArmSpec& spec) {
  return make_arm<TendonPairs>("tendon_pairs", model, s, spec);
}

}  // namespace modalkin::python
