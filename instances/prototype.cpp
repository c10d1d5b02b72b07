// The paper's arm on every model the tests use (modalkin_instances.hpp), compiled once.
#include "modalkin_instances.hpp"

namespace modalkin {
MODALKIN_INSTANCES_PROTOTYPE(template)
}  // namespace modalkin
