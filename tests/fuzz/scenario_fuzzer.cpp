// Fuzzes everything between a scenario's bytes and a built simulation: YAML
// parsing, the source-located tree, extends/include (relative to the example
// scenes), section and component validation against the real plugins'
// schemas, and the components' constructors. Input errors are the expected
// outcome; any other exception, crash, leak or sanitizer report is a bug.
#include <cstdint>
#include <string>

#include "granflow/plugin_loader.hpp"
#include "granflow/scenario.hpp"
#include "granflow/simulation.hpp"

using namespace granflow;

namespace {
// Holds every built-in plugin open for the whole session, so that each input's
// fresh loader only bumps a reference count instead of mapping the files again.
struct Keeper {
  Registry registry;
  PluginLoader loader{registry};
  Keeper() { loader.load_all(); }
};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static Keeper keeper;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    Registry registry;
    PluginLoader loader(registry);
    Scenario sc = load_scenario_text(text, "fuzz.yaml", GRANFLOW_SCENARIO_DIR);
    ResolvedScenario r = resolve_scenario(sc, registry, loader);
    Simulation sim(sc, std::move(r));
  } catch (const InputError&) {
  } catch (const PluginError&) {}
  return 0;
}
