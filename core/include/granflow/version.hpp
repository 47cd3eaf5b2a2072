#pragma once
// The plugin API version. Bump it whenever a public header changes in a way
// that breaks binary compatibility with built plugins; the loader refuses a
// plugin built against another value.
#ifdef GRANFLOW_PLUGIN_API_VERSION_OVERRIDE  // only for the mismatch test plugin
#define GRANFLOW_PLUGIN_API_VERSION GRANFLOW_PLUGIN_API_VERSION_OVERRIDE
#else
#define GRANFLOW_PLUGIN_API_VERSION 3
#endif

namespace granflow {
inline constexpr int kPluginApiVersion = 3;  // what this core accepts; 2: Component::save/load (checkpoints); 3: the gas contract (State::gas, BuildContext::every)
const char* version_string();                // "0.1.0"
const char* build_id();                      // git revision at build time, "-dirty" if tracked files differ
}  // namespace granflow
