#include "granflow/version.hpp"

namespace granflow {
const char* version_string() { return GRANFLOW_VERSION; }
const char* build_id() { return GRANFLOW_BUILD_ID; }
}  // namespace granflow
