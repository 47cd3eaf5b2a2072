#include "granflow/version.hpp"

namespace granflow {
const char* version_string() { return GRANFLOW_VERSION; }
// build_id(): generated at build time (cmake/BuildId.cmake)
}  // namespace granflow
