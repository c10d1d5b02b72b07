// The kind tests' small fixed-size arms (modalkin_instances.hpp), compiled once.
#include "modalkin_instances.hpp"

namespace modalkin {
MODALKIN_INSTANCES_SMALL_ARMS(template)
}  // namespace modalkin
