// Test plugin built with GRANFLOW_PLUGIN_API_VERSION_OVERRIDE=999: it reports
// an API version this core does not provide, so the loader must refuse it
// before calling its register function.
#include <cstdlib>

#include <granflow/plugin.hpp>

GRANFLOW_PLUGIN("0.0.1", (void)r; std::abort())  // registration must never run
