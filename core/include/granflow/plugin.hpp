// What a plugin's source includes to export itself. One entry per plugin:
//
//   static void register_components(granflow::Registrar& r) {
//     r.add<Gravity>("gravity", "force", "Uniform gravity with per-species factors");
//   }
//   GRANFLOW_PLUGIN("gravity", "1.0.0", "Gravity body force", register_components)
//
// The macro exports one entry function (via BOOST_DLL_ALIAS) that returns a
// plain descriptor: the plugin API version it was built against comes first,
// so the loader can refuse a mismatched plugin before calling any of its C++.
#pragma once
#include <boost/dll/alias.hpp>

#include "granflow/registry.hpp"
#include "granflow/version.hpp"

extern "C" {
// (a C struct across the library boundary: named like the C symbol, not a C++ type)
struct granflow_plugin_descriptor {  // NOLINT(readability-identifier-naming)
  int api_version;
  const char* name;
  const char* version;
  const char* description;
  void (*register_components)(granflow::Registrar&);
};
}

#define GRANFLOW_PLUGIN_ENTRY_SYMBOL "granflow_plugin_entry"

#define GRANFLOW_PLUGIN(NAME, VERSION, DESCRIPTION, REGISTER_FN)                                             \
  namespace {                                                                                                \
  const granflow_plugin_descriptor* granflow_plugin_entry_impl() {                                           \
    static const granflow_plugin_descriptor d{GRANFLOW_PLUGIN_API_VERSION, (NAME), (VERSION), (DESCRIPTION), \
                                              &(REGISTER_FN)};                                               \
    return &d;                                                                                               \
  }                                                                                                          \
  }                                                                                                          \
  BOOST_DLL_ALIAS(granflow_plugin_entry_impl, granflow_plugin_entry)
