// Test plugin built with GRANFLOW_PLUGIN_API_VERSION_OVERRIDE=999: it reports
// an API version this core does not provide, so the loader must refuse it
// before calling its register function.
#include <cstdlib>

#include <granflow/plugin.hpp>

namespace {
void register_components(granflow::Registrar&) { std::abort(); }  // must never run
}  // namespace

GRANFLOW_PLUGIN("api_mismatch", "0.0.1", "Built against another plugin API (test)", register_components)
