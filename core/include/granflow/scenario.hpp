// Scenario files: YAML with `extends:` (one base scene this one modifies) and
// `include:` (fragments merged in), resolved into one tree. Maps merge key by
// key, deeper files win; lists and values are replaced whole.
//
//   extends: ../paper/base.yaml
//   include: [species.yaml]
//   plugins:    {paths: [...], load: [...]}
//   simulation: {time_step: 2.08e-6 s, end_time: 2 s, seed: 7, output: runs/x}
//   species:    {glass: {density: 2525 kg/m^3}, ...}
//   components: {<instance>: {type: <registered name>, <its parameters>}, ...}
#pragma once
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "granflow/component.hpp"
#include "granflow/parameters.hpp"
#include "granflow/plugin_loader.hpp"
#include "granflow/registry.hpp"
#include "granflow/yaml_tree.hpp"

namespace granflow {

struct Scenario {
  std::filesystem::path file;                // the file named on the command line
  YNode root;                                // after extends/include
  std::vector<std::filesystem::path> files;  // every file read, in order
};

// Reads a scenario and everything it extends or includes. Throws InputError
// (unreadable file, malformed YAML, include cycle, bad include entry).
Scenario load_scenario(const std::filesystem::path& file);
// The same for text already in memory; includes resolve against `base_dir`.
Scenario load_scenario_text(const std::string& text, const std::string& name, const std::filesystem::path& base_dir);

// A value set from outside the files (`granflow run --set`, a sweep's
// --vary): `assignment` is KEY=VALUE, KEY a dotted path into the resolved
// tree (`components.box.frequency`; a list item by its index,
// `components.contact.walls.0.friction`), VALUE YAML (`55 Hz`, `[0, 0, -1]`).
// Missing map keys are added (the validation that follows names an unknown
// one, with its place `origin`, e.g. "--set components.box.frequency").
// Throws InputError for a malformed assignment or a path through a value.
void set_scenario_value(Scenario& scenario, const std::string& assignment, const std::string& origin);

// The schema of the scenario's own sections (simulation, plugins, species and
// the keys every component block accepts), for validation and the reference.
const ParamSchema& simulation_schema();
const ParamSchema& plugins_schema();
const ParamSchema& species_schema();
const ParamSchema& component_common_schema();

struct ComponentSpec {
  std::string instance;
  const ComponentInfo* info = nullptr;
  Parameters params;
  long long every = 1;  // the type's default_every unless the scene sets every/interval
  bool enabled = true;
  SourceLocation location;
};

// Everything a run needs, validated; nothing is created on disk.
struct ResolvedScenario {
  RunSettings settings;
  SpeciesTable species;
  std::vector<ComponentSpec> components;  // in scenario order
  bool overwrite = false;
  bool output_given = false;  // the scene named `simulation: output:` (else runs/<name>)
  SourceLocation output_location;
  SourceLocation time_step_location;
  std::vector<PluginRecord> plugins;  // loaded for this scene, in load order (provenance)
};

// Loads the plugins the scenario asks for and validates every section and
// every component block. Throws InputError / PluginError.
ResolvedScenario resolve_scenario(const Scenario& scenario, Registry& registry, PluginLoader& loader);

}  // namespace granflow
