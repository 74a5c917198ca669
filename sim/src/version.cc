#include "fabric/sim/version.h"

#include "fabric/config.h"

namespace fabric {
const char* Version() { return FABRIC_VERSION; }
}  // namespace fabric
