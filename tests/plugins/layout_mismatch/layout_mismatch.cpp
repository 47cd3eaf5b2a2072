// Test plugin whose descriptor claims a State 8 bytes larger than the core's,
// as a plugin compiled against an older or newer state.hpp would (the same
// API version): the loader must refuse it before calling its register
// function, naming State.
#include <cstdlib>

#include <granflow/plugin_layout.hpp>

namespace {
constexpr auto grown_state_table() {
  auto t = granflow::plugin_layout::kTable;
  t[0].size += 8;  // kTable[0] is State
  return t;
}
constexpr auto kGrownStateTable = grown_state_table();
}  // namespace

#define GRANFLOW_PLUGIN_LAYOUT_TABLE kGrownStateTable
#include <granflow/plugin.hpp>

GRANFLOW_PLUGIN("0.0.1", (void)r; std::abort())  // registration must never run
