// The runtime-sized ExtensibleBending arms (modalkin_instances.hpp), compiled once.
#include "modalkin_instances.hpp"

namespace modalkin {
MODALKIN_INSTANCES_RUNTIME_KIND(template, ExtensibleBending)
}  // namespace modalkin
