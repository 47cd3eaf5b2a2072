#include "granflow/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace granflow {

namespace fs = std::filesystem;

// ---- loading: extends / include -------------------------------------------------

namespace {

constexpr std::size_t kMaxScenarioFiles = 256;

// Maps merge key by key (src wins); anything else is replaced whole.
void merge_into(YNode& dst, const YNode& src) {
  if (dst.is_map() && src.is_map()) {
    for (const auto& e : src.entries) {
      if (YNode* d = dst.find(e.key); d && d->is_map() && e.node.is_map()) {
        merge_into(*d, e.node);
      } else if (d) {
        *d = e.node;
        for (auto& de : dst.entries)
          if (de.key == e.key) de.key_location = e.key_location;
      } else {
        dst.entries.push_back(e);
      }
    }
    return;
  }
  dst = src;
}

struct Loader {
  std::vector<fs::path> stack;
  std::vector<fs::path> files;

  YNode load_file(const fs::path& path, const SourceLocation& from) {
    std::error_code ec;
    fs::path canon = fs::weakly_canonical(path, ec);
    if (ec) canon = path;
    for (std::size_t i = 0; i < stack.size(); ++i) {
      if (stack[i] == canon) {
        std::string chain;
        for (std::size_t j = i; j < stack.size(); ++j) chain += stack[j].filename().string() + " -> ";
        throw InputError(from, "include cycle: " + chain + canon.filename().string() +
                                   " (a file may not extend or include itself, directly or indirectly)");
      }
    }
    if (files.size() >= kMaxScenarioFiles)
      throw InputError(from, "more than " + std::to_string(kMaxScenarioFiles) + " files in one scenario");
    if (!from.known()) {
      return load_node(parse_yaml_file(path), canon);
    }
    YNode root;
    try {
      root = parse_yaml_file(path);
    } catch (const InputError& e) {
      // Report the problem at the line that asked for the file.
      throw InputError(from, "cannot use '" + path.string() + "': " + e.message());
    }
    return load_node(std::move(root), canon);
  }

  YNode load_node(YNode root, const fs::path& canon) {
    files.push_back(canon);
    if (root.is_null()) root.kind = YNode::Kind::Map;
    if (!root.is_map())
      throw InputError(
          root.location,
          "a scenario must be a map of sections (simulation, species, components, ...), got " + root.kind_name());
    stack.push_back(canon);
    const fs::path dir = canon.parent_path();
    YNode merged;
    merged.kind = YNode::Kind::Map;
    merged.location = root.location;
    for (const char* key : {"extends", "include"}) {
      const YNode::Entry* e = root.find_entry(key);
      if (!e) continue;
      std::vector<const YNode*> names;
      if (e->node.is_scalar()) {
        names.push_back(&e->node);
      } else if (std::string(key) == "include" && e->node.is_sequence()) {
        for (const auto& item : e->node.items) names.push_back(&item);
      } else {
        throw InputError(e->key_location, std::string(key) + ": expected a file name" +
                                              (std::string(key) == "include" ? " or a list of file names" : "") +
                                              ", got " + e->node.kind_name());
      }
      for (const YNode* n : names) {
        if (!n->is_scalar() || n->scalar.empty())
          throw InputError(n->location, std::string(key) + ": expected a file name, got " + n->kind_name());
        fs::path p = n->scalar;
        if (p.is_relative()) p = (dir / p).lexically_normal();
        merge_into(merged, load_file(p, n->location));
      }
    }
    YNode own = std::move(root);
    std::erase_if(own.entries, [](const YNode::Entry& e) { return e.key == "extends" || e.key == "include"; });
    merge_into(merged, own);
    stack.pop_back();
    return merged;
  }
};

}  // namespace

Scenario load_scenario(const fs::path& file) {
  Loader l;
  Scenario s;
  s.file = file;
  s.root = l.load_file(file, SourceLocation{});
  s.files = l.files;
  return s;
}

Scenario load_scenario_text(const std::string& text, const std::string& name, const fs::path& base_dir) {
  Loader l;
  Scenario s;
  s.file = base_dir / name;
  // Locations name base_dir/name, so that paths in the scene resolve against base_dir.
  s.root = l.load_node(parse_yaml_text(text, (base_dir / name).string()), base_dir / name);
  s.files = l.files;
  return s;
}

namespace {
void relocate(YNode& n, const SourceLocation& at) {
  n.location = at;
  for (auto& item : n.items) relocate(item, at);
  for (auto& e : n.entries) e.key_location = at, relocate(e.node, at);
}
}  // namespace

void set_scenario_value(Scenario& scenario, const std::string& assignment, const std::string& origin) {
  const SourceLocation at{origin, 0, 0};
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(at, "'" + assignment + "' is not KEY=VALUE (e.g. components.box.frequency=55 Hz)");
  const std::string key = assignment.substr(0, eq), value = assignment.substr(eq + 1);
  std::vector<std::string> path;
  for (std::size_t start = 0;;) {
    const auto dot = key.find('.', start);
    path.push_back(key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (path.back().empty())
      throw InputError(at, "'" + key + "' has an empty part; a key is dotted names, e.g. components.box.frequency");
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  YNode parsed = parse_yaml_text(value, origin);
  relocate(parsed, at);
  YNode* node = &scenario.root;
  std::string walked;
  for (const auto& part : path) {
    const std::string here = walked.empty() ? std::string("the scene") : "'" + walked + "'";
    walked += (walked.empty() ? "" : ".") + part;
    if (node->is_sequence()) {
      char* end = nullptr;
      const unsigned long k = std::strtoul(part.c_str(), &end, 10);
      if (*end != '\0' || part[0] == '-' || k >= node->items.size())
        throw InputError(at,
                         here + " is a list of " + std::to_string(node->items.size()) + " item" +
                             (node->items.size() == 1 ? "" : "s") + ": '" + part + "' is not " +
                             (node->items.empty() ? std::string("an index into it")
                                                  : "an index from 0 to " + std::to_string(node->items.size() - 1)));
      node = &node->items[k];
      continue;
    }
    if (node->is_null()) node->kind = YNode::Kind::Map, node->location = at;
    if (!node->is_map())
      throw InputError(at, here + " is " + node->kind_name() + " (" + node->location.str() + "), not a map with '" +
                               part + "' in it");
    YNode* next = node->find(part);
    if (!next) {
      node->entries.push_back({part, at, YNode{}});
      next = &node->entries.back().node;
      next->location = at;
    }
    node = next;
  }
  *node = std::move(parsed);
}

// ---- the scenario's own sections ---------------------------------------------------

const ParamSchema& simulation_schema() {
  static const ParamSchema s = [] {
    ParamSchema p("Run control: time step, duration, seed and where results go.");
    p.number("time_step", "s").make_required().above(0).describe("particle time step (the base step of the scheduler)");
    p.number("end_time", "s").make_required().at_least(0).describe("simulated time at which the run stops");
    p.number("start_time", "s").default_number(0).at_least(0).describe("simulated time at the start");
    p.integer("seed")
        .default_integer(static_cast<long long>(run_defaults::kSeed))
        .at_least(0)
        .at_most(9.0e15)
        .describe("seed of the run's random generator (recorded in outputs)");
    p.string("output").default_string("").describe(
        "output folder (default: runs/<scenario name>), relative to the working directory");
    p.boolean("overwrite").default_bool(false).describe("allow writing into an output folder that already holds a run");
    p.number("step_fraction")
        .default_number(run_defaults::kStepFraction)
        .above(0)
        .at_most(1)
        .describe(
            "time-step guard: time_step may be at most this fraction of the shortest contact time of the lightest "
            "pair");
    p.boolean("allow_large_time_step")
        .default_bool(run_defaults::kAllowLargeTimeStep)
        .describe("run even when the time-step guard refuses (prints a warning)");
    p.integer("threads")
        .default_integer(run_defaults::kThreads)
        .at_least(0)
        .at_most(1024)
        .describe(
            "threads for the particle loops (0: all cores); results are identical run to run for a given count, "
            "and differ in the last digits between counts (the order of summation)");
    ParamSchema settle(
        "Settle the inserted particles to a resting bed before the run: the scene runs with its "
        "boundaries held still at their start position (no output) until every particle is slower "
        "than `speed`; then all particles are put at rest and the run starts at start_time, with "
        "the boundaries moving from their start position and velocity.");
    settle.number("max_time", "s")
        .default_number(0)
        .at_least(0)
        .describe(
            "settling time allowed (0: no settling); a bed still moving after it is a run error that gives the speed "
            "reached");
    settle.number("speed", "m/s")
        .default_number(run_defaults::kSettleSpeed)
        .above(0)
        .describe("at rest when every particle is slower than this");
    settle.number("check_interval", "s")
        .default_number(run_defaults::kSettleCheckInterval)
        .above(0)
        .describe(
            "simulated time between checks of the speed; the first check comes after one interval, so that particles "
            "inserted at rest are not taken for a resting bed (free fall reaches g t = 0.05 m/s in 5 ms)");
    p.block("settle", settle).describe("settle the bed before the run (default: no settling)");
    ParamSchema cp(
        "Checkpoints: HDF5 files checkpoint_<step>.h5 in the output folder holding everything the run "
        "needs to continue bit for bit (`granflow run SCENE --restart FILE`). Written atomically "
        "(temporary file, fsync, rename) after every stage of a step has run. None unless `every`, "
        "`interval` or `wall_interval` is set.");
    cp.integer("every").at_least(1).describe("a checkpoint every this many steps");
    cp.number("interval", "s")
        .above(0)
        .describe(
            "a checkpoint every this much simulated time; must be a whole number of time steps (or give `every`)");
    cp.number("wall_interval", "s")
        .above(0)
        .describe(
            "a checkpoint whenever this much wall-clock time has passed since the last one (with or without `every`)");
    cp.integer("keep")
        .default_integer(run_defaults::kCheckpointKeep)
        .at_least(1)
        .at_most(1000)
        .describe("how many of the latest checkpoints to keep; older ones are removed once a newer one is on disk");
    cp.boolean("at_end")
        .default_bool(run_defaults::kCheckpointAtEnd)
        .describe("also write one at the end of the run, before `finish`");
    p.block("checkpoint", cp).describe("checkpoints for restarts (default: none)");
    p.boolean("sort_particles")
        .default_bool(run_defaults::kSortParticles)
        .describe("reorder particles by cell at each neighbour rebuild, for speed; array order changes, ids do not");
    return p;
  }();
  return s;
}

const ParamSchema& plugins_schema() {
  static const ParamSchema s = [] {
    ParamSchema p(
        "Where to find plugins beyond the built-in folder and GRANFLOW_PLUGIN_PATH. Plugins are code: a scene "
        "may name only folders the user trusts (docs/security.md).");
    p.list("paths", ParamType::String)
        .describe(
            "extra plugin folders, relative to the scenario file that names them; accepted only inside a trusted "
            "plugin "
            "folder, or with --allow-scene-plugins (docs/security.md)");
    p.list("load", ParamType::String)
        .describe(
            "plugins to load by name or file, for plugins whose components are not named after the plugin; a file must "
            "lie "
            "in a trusted plugin folder (or --allow-scene-plugins)");
    return p;
  }();
  return s;
}

const ParamSchema& species_schema() {
  static const ParamSchema s = [] {
    ParamSchema p(
        "One particle species. The three masses of SPEC §6 come from three densities; each defaults to `density`.");
    p.number("density", "kg/m^3").make_required().above(0).describe("material density");
    p.number("density_gravity", "kg/m^3").above(0).describe("density of the mass gravity acts on (default: density)");
    p.number("density_collision", "kg/m^3").above(0).describe("density of the mass collisions see (default: density)");
    p.number("density_gas", "kg/m^3").above(0).describe("density of the mass gas forces accelerate (default: density)");
    return p;
  }();
  return s;
}

const ParamSchema& component_common_schema() {
  static const ParamSchema s = [] {
    ParamSchema p("Keys every component block accepts besides its own parameters.");
    p.string("type").make_required().describe("registered component name (see `granflow plugins`)");
    p.integer("every").at_least(1).describe(
        "run every N particle steps (default: the component's own rate, usually 1)");
    p.number("interval", "s")
        .above(0)
        .describe("run every this much simulated time; must be a whole number of time steps");
    p.boolean("enabled").default_bool(true).describe("false leaves the component out of the run");
    return p;
  }();
  return s;
}

// ---- resolving ---------------------------------------------------------------------

namespace {

const std::vector<std::string> kSections{"plugins", "simulation", "species", "components"};

fs::path dir_of(const SourceLocation& l, const Scenario& s) {
  if (!l.file.empty()) return fs::path(l.file).parent_path();
  return s.file.parent_path();
}

}  // namespace

ResolvedScenario resolve_scenario(const Scenario& sc, Registry& registry, PluginLoader& loader) {
  const YNode& root = sc.root;
  ResolvedScenario r;
  for (const auto& e : root.entries) {
    if (std::find(kSections.begin(), kSections.end(), e.key) == kSections.end()) {
      std::vector<std::string> all = kSections;
      all.push_back("extends");
      all.push_back("include");
      std::string hint = did_you_mean(e.key, all);
      throw InputError(e.key_location,
                       "unknown section '" + e.key + "': " + (hint.empty() ? "valid sections are " + join(all) : hint));
    }
  }
  static const YNode kEmpty;
  auto section = [&](const char* name) -> const YNode& {
    const YNode* n = root.find(name);
    return n ? *n : kEmpty;
  };

  // Plugins first: component blocks can only be checked once their schemas are known.
  Parameters plugins = validate_parameters(plugins_schema(), section("plugins"), {"section 'plugins'", ""});
  // A scene's plugin folders and files are refused unless they are trusted
  // (granflow/plugin_loader.hpp): before anything is loaded.
  if (plugins.has("paths")) {
    const SourceLocation at = plugins.location("paths");
    for (const auto& p : plugins.strings("paths")) {
      fs::path dir = p;
      if (dir.is_relative()) dir = dir_of(at, sc) / dir;
      try {
        loader.add_scene_dir(dir, at.file.empty() ? sc.file.string() : at.file);
      } catch (const PluginError& e) {
        throw InputError(at, e.what(), "", "paths");
      }
    }
  }
  if (plugins.has("load")) {
    const SourceLocation at = plugins.location("load");
    for (const auto& name : plugins.strings("load")) {
      try {
        fs::path f = name;
        const bool is_file = name.find('/') != std::string::npos || name.ends_with(".so");
        if (is_file && f.is_relative()) f = dir_of(at, sc) / f;
        if (is_file)
          loader.load_scene_file(f, at.file.empty() ? sc.file.string() : at.file);
        else
          loader.load(name);
      } catch (const PluginError& e) {
        throw InputError(at, e.what(), "", "load");
      }
    }
  }

  // Run control.
  Parameters sim = validate_parameters(simulation_schema(), section("simulation"), {"section 'simulation'", ""});
  RunSettings& st = r.settings;
  st.time_step = sim.number("time_step");
  st.start_time = sim.number("start_time");
  st.end_time = sim.number("end_time");
  st.seed = static_cast<std::uint64_t>(sim.integer("seed"));
  if (!(st.end_time > st.start_time))
    throw sim.error("end_time", "end_time (" + number_text(st.end_time) + " s) must be after start_time (" +
                                    number_text(st.start_time) + " s)");
  const double n = (st.end_time - st.start_time) / st.time_step;
  if (n > 1e13) throw sim.error("time_step", "the run would take " + number_text(n) + " steps (limit 1e13)");
  st.steps = std::fabs(n - std::round(n)) <= 1e-9 * std::max(1.0, n) ? std::llround(n)
                                                                     : static_cast<std::int64_t>(std::ceil(n));
  st.steps = std::max<std::int64_t>(st.steps, 1);
  std::string out = sim.string("output");
  st.output_dir = out.empty() ? fs::path("runs") / sc.file.stem() : fs::path(out);
  r.output_given = !out.empty();
  r.overwrite = sim.flag("overwrite");
  st.step_fraction = sim.number("step_fraction");
  st.allow_large_time_step = sim.flag("allow_large_time_step");
  st.sort_particles = sim.flag("sort_particles");
  st.threads = static_cast<int>(sim.integer("threads"));
  if (const Parameters& s = sim.block("settle"); s.number("max_time") > 0) {
    st.settle.enabled = true;
    st.settle.max_time = s.number("max_time");
    st.settle.speed = s.number("speed");
    st.settle.check_every = std::max<std::int64_t>(1, std::llround(s.number("check_interval") / st.time_step));
  }
  {
    const Parameters& c = sim.block("checkpoint");
    if (c.has("every") && c.has("interval"))
      throw c.error("interval", "give either `every` (steps) or `interval` (time), not both");
    if (c.has("every")) st.checkpoint.every = c.integer("every");
    if (c.has("interval")) {
      const double ratio = c.number("interval") / st.time_step, k = std::round(ratio);
      if (ratio > 1e15 || k < 1 || std::fabs(ratio - k) > 1e-6 * k)
        throw c.error("interval",
                      "interval " + number_text(c.number("interval")) + " s is not a whole number of time steps (" +
                          number_text(st.time_step) + " s): the ratio is " + number_text(ratio) +
                          "; use `every: " + std::to_string(static_cast<long long>(std::clamp(k, 1.0, 1e15))) +
                          "` or adjust the interval");
      st.checkpoint.every = static_cast<std::int64_t>(k);
    }
    if (c.has("wall_interval")) st.checkpoint.wall_interval = c.number("wall_interval");
    st.checkpoint.keep = static_cast<int>(c.integer("keep"));
    st.checkpoint.at_end = c.flag("at_end");
  }
  r.time_step_location = sim.location("time_step");
  r.output_location = sim.location("output");

  // Species.
  const YNode& species = section("species");
  if (!species.is_map() && !species.is_null())
    throw InputError(species.location,
                     "section 'species' must map species names to their properties, got " + species.kind_name());
  for (const auto& e : species.entries) {
    if (e.key.empty()) throw InputError(e.key_location, "a species needs a name");
    Parameters p = validate_parameters(species_schema(), e.node, {"species '" + e.key + "'", ""});
    Species s;
    s.name = e.key;
    s.density = p.number("density");
    s.density_gravity = p.has("density_gravity") ? p.number("density_gravity") : s.density;
    s.density_collision = p.has("density_collision") ? p.number("density_collision") : s.density;
    s.density_gas = p.has("density_gas") ? p.number("density_gas") : s.density;
    r.species.add(s);
  }

  // Components.
  const YNode& comps = section("components");
  if (!comps.is_map() && !comps.is_null())
    throw InputError(comps.location,
                     "section 'components' must map instance names to component blocks, got " + comps.kind_name());
  const std::vector<std::string> common = component_common_schema().names();
  for (const auto& e : comps.entries) {
    const std::string what = "component '" + e.key + "'";
    if (!e.node.is_map())
      throw InputError(e.node.location.known() ? e.node.location : e.key_location,
                       what + ": expected a block with at least `type:`, got " + e.node.kind_name(), e.key);
    const YNode::Entry* t = e.node.find_entry("type");
    if (!t || !t->node.is_scalar() || t->node.scalar.empty())
      throw InputError(t ? t->node.location : e.key_location,
                       what + ": missing `type:` (the registered component name, see `granflow plugins`)", e.key,
                       "type");
    const std::string& type = t->node.scalar;
    const ComponentInfo* info = registry.find(type);
    if (!info) {
      try {
        if (loader.load_for_component(type)) info = registry.find(type);
      } catch (const PluginError& pe) {
        throw InputError(t->node.location, what + ": " + pe.what(), e.key, "type");
      }
    }
    if (!info) {
      std::vector<std::string> known = registry.names();
      for (const auto& a : loader.available())
        if (std::find(known.begin(), known.end(), a) == known.end()) known.push_back(a);
      std::string hint = did_you_mean(type, known);
      throw InputError(
          t->node.location,
          what + ": unknown component type '" + type + "'" + (hint.empty() ? "" : "; " + hint) +
              " (available: " + (known.empty() ? std::string("none") : join(known)) + "; plugins are searched in " +
              [&] {
                std::vector<std::string> d;
                for (const auto& p : loader.search_dirs()) d.push_back(p.string());
                return join(d);
              }() +
              ")",
          e.key, "type");
    }
    ParamContext ctx{"component '" + e.key + "' (" + type + ")", e.key};
    Parameters own = validate_parameters(info->schema, e.node, ctx, common);
    // The common keys, checked with their own schema (unknown keys were already reported).
    YNode common_node;
    common_node.kind = YNode::Kind::Map;
    common_node.location = e.node.location;
    for (const auto& ce : e.node.entries)
      if (std::find(common.begin(), common.end(), ce.key) != common.end()) common_node.entries.push_back(ce);
    Parameters cp = validate_parameters(component_common_schema(), common_node, ctx);
    ComponentSpec spec;
    spec.instance = e.key;
    spec.info = info;
    spec.params = std::move(own);
    spec.enabled = cp.flag("enabled");
    spec.every = info->default_every;
    spec.location = e.key_location;
    if (cp.has("every") && cp.has("interval"))
      throw cp.error("interval", "give either `every` (steps) or `interval` (time), not both");
    if (cp.has("every")) spec.every = cp.integer("every");
    if (cp.has("interval")) {
      const double ratio = cp.number("interval") / st.time_step;
      if (ratio > 1e15)  // (found by the fuzzer: the step count must fit an integer)
        throw cp.error("interval", "interval " + number_text(cp.number("interval")) + " s is " + number_text(ratio) +
                                       " time steps; at most 1e15 are allowed");
      const double k = std::round(ratio);
      if (k < 1 || std::fabs(ratio - k) > 1e-6 * k)
        throw cp.error("interval",
                       "interval " + number_text(cp.number("interval")) + " s is not a whole number of time steps (" +
                           number_text(st.time_step) + " s): the ratio is " + number_text(ratio) + "; use `every: " +
                           std::to_string(static_cast<long long>(std::max(1.0, k))) + "` or adjust the time step");
      spec.every = static_cast<long long>(k);
    }
    if (spec.enabled) r.components.push_back(std::move(spec));
  }

  // Scene rules.
  const ComponentSpec* integrator = nullptr;
  bool has_insertion = false;
  for (const auto& c : r.components) {
    if (c.info->family == Family::insertion) has_insertion = true;
    if (c.info->family != Family::integrator) continue;
    if (integrator)
      throw InputError(c.location, "components '" + integrator->instance + "' and '" + c.instance +
                                       "' are both integrators; a scene has exactly one");
    integrator = &c;
  }
  if (has_insertion && !integrator)
    throw InputError(comps.location.known() ? comps.location : root.location,
                     "the scene inserts particles but has no integrator: add one, e.g. "
                     "`integrator: {type: symplectic_euler}` under components");
  // The gas: at most one solver and one drag closure, and no closure without a solver.
  const ComponentSpec *gas = nullptr, *drag = nullptr;
  for (const auto& c : r.components) {
    const ComponentSpec*& slot = c.info->family == Family::gas ? gas : drag;
    if (c.info->family != Family::gas && c.info->family != Family::drag) continue;
    if (slot)
      throw InputError(c.location,
                       "components '" + slot->instance + "' and '" + c.instance + "' are both " +
                           (c.info->family == Family::gas ? "gas solvers" : "drag closures") +
                           "; a scene has at most one (set enabled: false on the other)",
                       c.instance);
    slot = &c;
  }
  if (drag && !gas)
    throw InputError(drag->location,
                     "component '" + drag->instance + "' (" + drag->info->name +
                         "): a drag closure needs a gas solver: add a `gas` component (e.g. `gas: {type: "
                         "compressible_gas, ...}`) or remove it",
                     drag->instance);
  r.plugins.assign(loader.loaded().begin(), loader.loaded().end());
  return r;
}

}  // namespace granflow
