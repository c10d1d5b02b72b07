// The runtime-sized Extensors arms (modalkin_instances.hpp), compiled once.
#include "modalkin_instances.hpp"

namespace modalkin {
MODALKIN_INSTANCES_RUNTIME_KIND(template, Extensors)
}  // namespace modalkin
