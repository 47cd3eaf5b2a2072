// granflow command line: run, validate, sweep, study, describe, plugins, reference.
// Every user error ends in one line "granflow: error: ..." and a non-zero exit.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "granflow/plugin_loader.hpp"
#include "granflow/scenario.hpp"
#include "granflow/simulation.hpp"
#include "granflow/user_config.hpp"
#include "granflow/version.hpp"
#include "cli_numbers.hpp"
#include "study.hpp"
#include "sweep.hpp"

namespace fs = std::filesystem;
using namespace granflow;

namespace {

const char* kUsage = R"(usage: granflow <command> [options]

commands:
  run FILE [--set KEY=VALUE ...] [--output DIR] [--overwrite] [--threads N] [--quiet]
           [--restart CHECKPOINT] [--allow-scene-plugins]
                     run a scenario; prints where its output went. --set changes one
                     value of the scene (KEY dotted: components.box.frequency=75 Hz;
                     a list item by index: components.contact.walls.0.friction=0).
                     --restart continues the run that wrote CHECKPOINT (same scene and
                     --set values, build and thread count; end_time may be later) to
                     end_time, in the checkpoint's folder unless --output is given
  validate FILE [--set KEY=VALUE ...] [--allow-scene-plugins]
                     check a scenario (files, plugins, every parameter, the memory and
                     disk it plans against this machine) without running it
  sweep FILE --vary KEY=V1,V2,... [--vary ...] [--output DIR] [--keep KEEP] [--jobs N]
           [--threads N] [--allow-scene-plugins]
                     run the scene at every point of the grid of the --vary values
                     (keys that move together: --vary KEY1,KEY2=A1:B1,A2:B2, e.g.
                     a stiffness and the time step scaled to it;
                     each point a `run --set ...` in DIR/<point>/, default
                     runs/sweep-<scene>), --jobs at once (default: one per core, with
                     the cores' threads split between them); validates every point
                     first; run again to resume (finished runs are kept, unfinished
                     ones continue from their last checkpoint). Writes DIR/sweep.csv
                     (outcome, time to form, mixing index, wall time, particle-steps/s
                     per run) and, for shaken scenes that classify segregation,
                     DIR/phase_diagram.svg (Gamma against frequency). --keep KEEP:
                     each finished point's small files (scene, timing, outcome,
                     series.csv, log) also in KEEP/<point>/, fit to commit; a
                     point finished in KEEP is copied back, not run again
  study FILE --vary KEY=V1,V2,... [--vary ...] [sweep's options]
                     a sweep of numerical settings (default DIR runs/study-<scene>),
                     each point's cost and its error against point 0 (every --vary
                     at its FIRST value: list each axis from most to least
                     accurate): largest overlap, kinetic energy, mixing index and
                     mean heights over time (RMS differences), the final outcome,
                     a probe collision's restitution. Writes DIR/study.csv, DIR/study.md and DIR/study.svg (error
                     against wall time, Pareto front marked)
  describe NAME      parameters of a component type, or of a section
                     (simulation, species, plugins, components)
  plugins            list the plugins found, their versions and components
  reference [--output FILE]
                     write the scenario reference (markdown) for all found plugins
  version            print the version and build id

options of every command:
  --plugin-path DIR  a trusted plugin folder (repeatable)

Plugins are code: they load only from trusted folders, which are --plugin-path,
`plugin_paths:` in the user config file ($GRANFLOW_CONFIG, else
~/.config/granflow/config.yaml), GRANFLOW_PLUGIN_PATH, then the built-in folder
(below). A folder a scene names (`plugins: paths:`) is used only inside those, or
with --allow-scene-plugins (docs/security.md). The built-in folder:
)";

// The user's plugin folders (command line first, then the config file),
// gathered once before the command runs.
std::vector<fs::path> g_plugin_paths;
UserConfig g_config;

void add_user_dirs(PluginLoader& loader) {
  for (const auto& d : g_plugin_paths) loader.add_search_dir(d);
  for (const auto& d : g_config.plugin_paths) loader.add_search_dir(d);
}

struct Usage : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string section_reference(const std::string& name, const std::string& intro, const ParamSchema& s) {
  std::ostringstream out;
  out << "### `" << name << "`\n\n" << intro << "\n\n" << schema_markdown(s) << "\n";
  return out.str();
}

std::string component_reference(const ComponentInfo& c) {
  std::ostringstream out;
  out << "### `" << c.name << "`\n\n" << c.schema.doc() << "\n\n";
  out << "Family: " << family_name(c.family) << ". Plugin: `" << c.plugin << "`. Stages: " << stage_mask_text(c.stages)
      << ".\n\n";
  out << schema_markdown(c.schema) << "\n";
  return out.str();
}

std::string reference(Registry& reg) {
  std::ostringstream out;
  out << "# Scenario reference\n\n"
         "Generated by `granflow reference` from the parameters each component declares; do not edit by hand\n"
         "(a test fails when this file is stale: regenerate with `build/bin/granflow reference --output "
         "docs/scenario-reference.md`).\n\n"
         "Values may be plain SI numbers or carry a unit: `55 um`, `130 Hz`, `1 bar`, `2.5e-5 s`, `9.81 m/s^2`.\n"
         "Units: m g s K Hz N Pa J W bar atm min h rad deg % L, prefixes p n u m c k M G, products with a space or\n"
         "`*`, quotients with `/`, powers with `^` (`kg/m^3`, `m s^-2`). A 3-vector is `[x, y, z]`, each entry may "
         "carry a unit.\n\n"
         "## Sections\n\n"
         "A scenario is a map of these sections, plus `extends: FILE` (one base scene this one modifies) and\n"
         "`include: [FILES]` (fragments merged in). Maps merge key by key, the including file wins; lists and\n"
         "values are replaced whole.\n\n";
  out << section_reference("simulation", simulation_schema().doc(), simulation_schema());
  out << section_reference("plugins", plugins_schema().doc(), plugins_schema());
  out << section_reference("species.<name>", species_schema().doc(), species_schema());
  out << section_reference("components.<instance>", component_common_schema().doc(), component_common_schema());
  out << "## Components\n\n";
  for (const auto* c : reg.all()) out << component_reference(*c);
  return out.str();
}

int cmd_run(const std::vector<std::string>& args, bool validate_only) {
  std::string file;
  RunOptions opt;
  opt.memory_limit = g_config.memory_limit;
  opt.disk_reserve = g_config.disk_reserve;
  bool allow_scene_plugins = false;
  std::vector<std::string> sets;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--output" && !validate_only) {
      if (i + 1 >= args.size()) throw Usage("--output needs a folder");
      opt.output_override = args[++i];
    } else if (a == "--threads" && !validate_only) {
      if (i + 1 >= args.size()) throw Usage("--threads needs a count (0: all cores)");
      const std::string& v = args[++i];
      const auto t = whole_number(v, 0, 1024);
      if (!t) throw Usage("--threads needs a whole number from 0 (all cores) to 1024, got '" + v + "'");
      opt.threads = static_cast<int>(*t);
    } else if (a == "--restart" && !validate_only) {
      if (i + 1 >= args.size()) throw Usage("--restart needs a checkpoint file (a checkpoint_*.h5 a run wrote)");
      opt.restart = args[++i];
    } else if (a == "--overwrite" && !validate_only) {
      opt.overwrite = true;
    } else if (a == "--set") {
      if (i + 1 >= args.size()) throw Usage("--set needs KEY=VALUE (e.g. --set components.box.frequency=75Hz)");
      sets.push_back(args[++i]);
    } else if (a == "--allow-scene-plugins") {
      allow_scene_plugins = true;
    } else if (a == "--quiet" || a == "-q") {
      opt.quiet = true;
    } else if (!a.empty() && a[0] == '-') {
      throw Usage("unknown option '" + a + "'");
    } else if (file.empty()) {
      file = a;
    } else {
      throw Usage("only one scenario file, got '" + file + "' and '" + a + "'");
    }
  }
  if (file.empty()) throw Usage(std::string(validate_only ? "validate" : "run") + " needs a scenario FILE");
  Registry reg;
  PluginLoader loader(reg);
  add_user_dirs(loader);
  loader.allow_scene_plugins(allow_scene_plugins);
  Scenario sc = load_scenario(file);
  for (const auto& s : sets) {
    const auto eq = s.find('=');
    set_scenario_value(sc, s, "--set " + s.substr(0, eq == std::string::npos ? s.size() : eq));
  }
  ResolvedScenario r = resolve_scenario(sc, reg, loader);
  const std::size_t ncomp = r.components.size();
  Simulation sim(sc, r, opt);  // constructors check cross-parameter rules
  if (validate_only) {
    std::cout << file << ": valid (" << ncomp << " components, " << sim.settings().steps << " steps of "
              << sim.settings().time_step << " s, " << sc.files.size() << " file" << (sc.files.size() > 1 ? "s" : "")
              << "; plans " << sim.plan().particles << " particles, about "
              << std::round(sim.plan().memory_bytes / 1e5) / 10 << " MB of memory and "
              << std::round(sim.plan().disk_bytes / 1e5) / 10 << " MB of output)\n";
    return 0;
  }
  fs::path out = sim.run();
  std::cout << "output: " << fs::absolute(out).lexically_normal().string() << "\n";
  return 0;
}

int cmd_describe(const std::vector<std::string>& args) {
  if (args.size() != 1) throw Usage("describe needs one NAME");
  const std::string& name = args[0];
  if (name == "simulation") {
    std::cout << simulation_schema().doc() << "\n" << schema_text(simulation_schema());
    return 0;
  }
  if (name == "species") {
    std::cout << species_schema().doc() << "\n" << schema_text(species_schema());
    return 0;
  }
  if (name == "plugins") {
    std::cout << plugins_schema().doc() << "\n" << schema_text(plugins_schema());
    return 0;
  }
  if (name == "components") {
    std::cout << component_common_schema().doc() << "\n" << schema_text(component_common_schema());
    return 0;
  }
  Registry reg;
  PluginLoader loader(reg);
  add_user_dirs(loader);
  if (!loader.load_for_component(name)) loader.load_all();
  const ComponentInfo* c = reg.find(name);
  if (!c) {
    std::string hint = did_you_mean(name, reg.names());
    throw InputError({}, "no component or section named '" + name + "'" + (hint.empty() ? "" : "; " + hint) +
                             " (components: " + join(reg.names()) +
                             "; sections: simulation, species, plugins, components)");
  }
  std::cout << c->name << " (" << family_name(c->family) << ", plugin " << c->plugin << ")\n  " << c->schema.doc()
            << "\n";
  std::cout << "  stages: " << stage_mask_text(c->stages) << "\n\nparameters:\n" << schema_text(c->schema);
  return 0;
}

int cmd_plugins(const std::vector<std::string>& args) {
  if (!args.empty()) throw Usage("plugins takes no arguments besides --plugin-path DIR");
  Registry reg;
  PluginLoader loader(reg);
  add_user_dirs(loader);
  auto failures = loader.load_all();
  std::cout << "plugin folders: ";
  bool first = true;
  for (const auto& d : loader.search_dirs()) std::cout << (first ? "" : ", ") << d.string(), first = false;
  std::cout << "\n\n";
  for (const auto& p : loader.loaded()) {
    std::cout << p.name << " " << p.version << "  (API " << p.api_version << ", " << p.path.string() << ")\n";
    for (const auto& c : p.components) {
      const ComponentInfo* info = reg.find(c);
      std::cout << "    " << c << "  [" << family_name(info->family) << "]  " << info->doc << "\n";
    }
  }
  for (const auto& f : failures) std::cout << "not loaded: " << f << "\n";
  return failures.empty() ? 0 : 1;
}

int cmd_reference(const std::vector<std::string>& args) {
  Registry reg;
  PluginLoader loader(reg);
  add_user_dirs(loader);
  auto failures = loader.load_all();
  if (!failures.empty()) throw PluginError(failures.front());
  std::string text = reference(reg);
  if (args.size() == 2 && args[0] == "--output") {
    std::ofstream f(args[1]);
    f << text;
    if (!f) throw InputError({}, "cannot write '" + args[1] + "'");
    return 0;
  }
  if (!args.empty()) throw Usage("reference takes only --output FILE");
  std::cout << text;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  try {
    if (args.empty() || args[0] == "-h" || args[0] == "--help" || args[0] == "help") {
      std::cout << kUsage << "  " << PluginLoader::builtin_plugin_dir().string() << "\n";
      return args.empty() ? 2 : 0;
    }
    const std::string cmd = args[0];
    std::vector<std::string> rest;
    for (std::size_t i = 1; i < args.size(); ++i) {
      if (args[i] != "--plugin-path") {
        rest.push_back(args[i]);
        continue;
      }
      if (i + 1 >= args.size()) throw Usage("--plugin-path needs a folder");
      g_plugin_paths.emplace_back(args[++i]);
    }
    g_config = load_user_config();
    if (cmd == "run") return cmd_run(rest, false);
    if (cmd == "validate") return cmd_run(rest, true);
    if (cmd == "sweep") return cmd_sweep(rest, SweepContext{g_plugin_paths, g_config});
    if (cmd == "study") return cmd_study(rest, SweepContext{g_plugin_paths, g_config});
    if (cmd == "describe") return cmd_describe(rest);
    if (cmd == "plugins") return cmd_plugins(rest);
    if (cmd == "reference") return cmd_reference(rest);
    if (cmd == "version" || cmd == "--version") {
      std::cout << "granflow " << version_string() << " (build " << build_id() << ", plugin API " << kPluginApiVersion
                << ")\n";
      return 0;
    }
    std::string hint =
        did_you_mean(cmd, {"run", "validate", "sweep", "study", "describe", "plugins", "reference", "version"});
    throw Usage("unknown command '" + cmd + "'" + (hint.empty() ? "" : "; " + hint));
  } catch (const Usage& e) {
    std::cerr << "granflow: " << e.what() << "\n"
              << kUsage << "  " << PluginLoader::builtin_plugin_dir().string() << "\n";
    return 2;
  } catch (const InputError& e) {
    std::cerr << "granflow: error: " << e.what() << "\n";
    return 1;
  } catch (const PluginError& e) {
    std::cerr << "granflow: plugin error: " << e.what() << "\n";
    return 1;
  } catch (const RunError& e) {
    std::cerr << "granflow: run failed: " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "granflow: internal error: " << e.what() << "\n";
    return 4;
  }
}
