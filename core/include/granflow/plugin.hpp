// What a plugin's source includes to export itself: one line per plugin,
// after its components,
//
//   GRANFLOW_PLUGIN("1.0.0", r.add<Gravity>(Family::force))
//
// (several components: GRANFLOW_PLUGIN("1.0.0", r.add<A>(Family::force); r.add<B>("b", Family::analysis))).
// The plugin's name is its folder's, which granflow_add_plugin(NAME ...)
// passes as GRANFLOW_PLUGIN_NAME: typed once. Its components' descriptions
// are their schemas' (registry.hpp).
//
// The macro exports one entry function (via BOOST_DLL_ALIAS) that returns a
// plain descriptor: the plugin API version it was built against comes first,
// so the loader can refuse a mismatched plugin before calling any of its C++;
// then the layout table of the shared types as this plugin was compiled
// (plugin_layout.hpp), which the loader compares with the core's.
#pragma once
#include <boost/dll/alias.hpp>

#include "granflow/plugin_layout.hpp"
#include "granflow/registry.hpp"
#include "granflow/version.hpp"

extern "C" {
// (a C struct across the library boundary: named like the C symbol, not a C++ type)
struct granflow_plugin_descriptor {  // NOLINT(readability-identifier-naming)
  int api_version;
  const granflow::plugin_layout::Entry* layout;
  unsigned layout_count;
  const char* name;
  const char* version;
  void (*register_components)(granflow::Registrar&);
};
}

#define GRANFLOW_PLUGIN_ENTRY_SYMBOL "granflow_plugin_entry"

// Set by granflow_add_plugin (cmake/GranflowPlugin.cmake); a plugin built
// any other way fails to compile, naming this identifier.
#ifndef GRANFLOW_PLUGIN_NAME
#define GRANFLOW_PLUGIN_NAME granflow_plugin_name_is_set_by_granflow_add_plugin_in_cmake
#endif

#ifndef GRANFLOW_PLUGIN_LAYOUT_TABLE  // overridden only by the layout mismatch test plugin
#define GRANFLOW_PLUGIN_LAYOUT_TABLE granflow::plugin_layout::kTable
#endif

#define GRANFLOW_PLUGIN(VERSION, ...)                                                         \
  namespace {                                                                                 \
  void granflow_register_components(granflow::Registrar& r) {                                 \
    using granflow::Family;                                                                   \
    __VA_ARGS__;                                                                              \
  }                                                                                           \
  const granflow_plugin_descriptor* granflow_plugin_entry_impl() {                            \
    static constexpr auto layout = GRANFLOW_PLUGIN_LAYOUT_TABLE; /* this module's own copy */ \
    static const granflow_plugin_descriptor d{                                                \
        GRANFLOW_PLUGIN_API_VERSION, layout.data(), static_cast<unsigned>(layout.size()),     \
        GRANFLOW_PLUGIN_NAME,        (VERSION),     &granflow_register_components};           \
    return &d;                                                                                \
  }                                                                                           \
  }                                                                                           \
  BOOST_DLL_ALIAS(granflow_plugin_entry_impl, granflow_plugin_entry)
