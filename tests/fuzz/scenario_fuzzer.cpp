// Fuzzes everything between a scenario's bytes and a built simulation: YAML
// parsing, the source-located tree, extends/include (relative to the example
// scenes), section and component validation against the real plugins'
// schemas, and the components' constructors. Input errors are the expected
// outcome; any other exception, crash, leak or sanitizer report is a bug.
#include <cstdint>
#include <string>

#include "fuzz_support.hpp"

using namespace granflow;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::keep_plugins();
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
