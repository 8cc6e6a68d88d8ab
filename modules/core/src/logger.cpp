// The shared do-nothing logger.
#include "anatomesh/core/logger.h"

namespace anatomesh {

const Logger& null_logger() {
  static const NullLogger logger;
  return logger;
}

}  // namespace anatomesh
