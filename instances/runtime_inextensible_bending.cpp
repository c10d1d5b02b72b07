// The runtime-sized InextensibleBending arms (modalkin_instances.hpp), compiled once.
#include "modalkin_instances.hpp"

namespace modalkin {
MODALKIN_INSTANCES_RUNTIME_KIND(template, InextensibleBending)
}  // namespace modalkin
