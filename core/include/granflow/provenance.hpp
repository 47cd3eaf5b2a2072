// Provenance: what a run's outputs record about how they were made, so that
// a file found on a disk a year later says which scene, plugins, seed and
// build produced it. Filled by the Simulation; components read it through
// RunSettings::run_info (BuildContext::settings and RunContext::settings).
#pragma once
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace granflow {

struct PluginProvenance {
  std::string name;
  std::string version;
  std::string file;  // the shared library that was loaded
};

struct RunInfo {
  std::string scenario_file;              // the file the scene was read from
  std::string scenario_text;              // the resolved scene (after extends/include), as in scenario.resolved.yaml
  std::vector<PluginProvenance> plugins;  // the plugins loaded for the scene, in load order
  std::uint64_t seed = 0;
  std::string version;     // granflow version
  std::string build_id;    // git revision of the build
  std::string start_time;  // ISO 8601 UTC ("2025-01-31T12:00:00Z"); empty until the run starts
};

// "YYYY-MM-DDTHH:MM:SSZ" for a point in time (UTC).
std::string iso8601_utc(std::chrono::system_clock::time_point t);

}  // namespace granflow
