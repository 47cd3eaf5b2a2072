#pragma once
// The plugin API version. Bump it whenever a public header changes in a way
// that breaks binary compatibility with built plugins; the loader refuses a
// plugin built against another value.
// 2: Component::save/load (checkpoints); 3: the gas contract (State::gas,
// BuildContext::every); 4: RunSettings::output_file, Component::plan; 5: the
// plugin descriptor without a description, Family an enum; 6: the descriptor
// carries the layout table (plugin_layout.hpp).
#define GRANFLOW_CORE_PLUGIN_API_VERSION 6
#ifdef GRANFLOW_PLUGIN_API_VERSION_OVERRIDE  // only for the mismatch test plugin
#define GRANFLOW_PLUGIN_API_VERSION GRANFLOW_PLUGIN_API_VERSION_OVERRIDE
#else
#define GRANFLOW_PLUGIN_API_VERSION GRANFLOW_CORE_PLUGIN_API_VERSION
#endif

namespace granflow {
inline constexpr int kPluginApiVersion = GRANFLOW_CORE_PLUGIN_API_VERSION;  // what this core accepts
const char* version_string();                                               // "0.1.0"
const char* build_id();  // git revision at build time, "-dirty" if tracked files differ
}  // namespace granflow
