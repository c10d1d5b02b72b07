#include "arm/arm_interface.hpp"
#include "core/model_list.hpp"

namespace modalkin::python {

std::vector<std::string> model_names() {
  std::vector<std::string> names{model_name<ModalPaper>(), "exact", "cp"};
  for (int order = generated::msf_lowest_order; order <= generated::msf_highest_paper_order; ++order) {
    if (order != ModalPaper::order) names.push_back("msf" + std::to_string(order));
  }
  names.push_back(model_name<ModalFull>());
  return names;
}

}  // namespace modalkin::python
